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

// The tag and element tables under a prefix ("/spheres" + "/elements" in grid.h5,
// "/grids/NAME/tags" + "/grids/NAME/elements" in run.h5): one layout, written and read here.
void write_tag_table(H5File& f, const std::string& prefix, const std::vector<SphereTags>& tags);
std::vector<SphereTags> read_tag_table(const H5File& f, const std::string& prefix);
void write_element_tables(H5File& f, const std::string& prefix, const std::vector<Junction>& j,
                          const std::vector<Rib>& ribs);
void read_element_tables(const H5File& f, const std::string& prefix, std::vector<Junction>& j,
                         std::vector<Rib>& ribs);

// The grid block of a run file (/grids/NAME): the specimen's tags and elements, so that a run
// file alone can be post-processed. Appends NAME to /grids@names.
void write_grid_tags(H5File& f, const std::string& name, int first_id,
                     const std::vector<SphereTags>& tags, const std::vector<Junction>& junctions,
                     const std::vector<Rib>& ribs);

// Atomic: writes to a temporary name and renames. Throws Error on failure.
void write_specimen(const std::string& path, const Specimen& s);
// Validates the layout (sizes agree, indices in range, radii > 0, finite values).
Specimen read_specimen(const std::string& path);

} // namespace interlock
