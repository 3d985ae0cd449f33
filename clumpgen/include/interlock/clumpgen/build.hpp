#pragma once
// One scan -> one clump template: load, check and repair, scale, mass properties, spheres,
// principal frame.
#include "interlock/clumpgen/mesh.hpp"
#include "interlock/clumpgen/spheres.hpp"
#include "interlock/core/clumps.hpp"

namespace interlock::clumpgen {

struct BuildOptions {
  ClumpOptions clump;
  double scale = 1;   // applied to the mesh coordinates first
  double size = 0;    // m; > 0: scale to this equivalent-sphere diameter instead
  bool repair = false;
};

struct Built {
  ClumpTemplate tmpl;
  Mesh mesh_principal; // the cleaned, scaled mesh in the template's principal frame
  MeshReport report;
  double seconds = 0;
};

Built build_template(const std::string& path, const BuildOptions& o);
// Template name from a path: the file stem, with characters HDF5 paths cannot hold replaced.
std::string template_name(const std::string& path);

} // namespace interlock::clumpgen
