#pragma once
// The HDF5 schema of specimen files (grid.h5), documented in docs/formats.md. clumps.h5 and
// run.h5 share the root attributes and the /provenance group written here.
#include "interlock/core/specimen.hpp"

#include <string>

namespace interlock {

class H5File;

constexpr int kSpecimenFormatVersion = 1;

void write_provenance(H5File& f, const std::string& format, const Provenance& p);
Provenance read_provenance(const H5File& f, const std::string& expected_format);

// Atomic: writes to a temporary name and renames. Throws Error on failure.
void write_specimen(const std::string& path, const Specimen& s);
// Validates the layout (sizes agree, indices in range, radii > 0, finite values).
Specimen read_specimen(const std::string& path);

} // namespace interlock
