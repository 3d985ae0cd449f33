#pragma once
// Clump templates (clumps.h5): spheres in the body's principal frame, and the mass properties
// of the source polyhedron per unit density (volume V_S, not the spheres' V_C), with the
// fidelity figures of the sphere approximation. Schema in docs/formats.md.
#include "interlock/core/specimen.hpp"

#include <array>
#include <string>
#include <vector>

namespace interlock {

struct Fidelity {
  double mesh_volume = 0;   // V_S, exact (polyhedron), m3
  double clump_volume = 0;  // V_C, union of spheres, m3
  double ev = 0;            // |V_S - V_C| / V_S
  double outside = 0;       // clump volume outside the mesh, m3
  double uncovered = 0;     // mesh volume not covered by the clump, m3
  double symdiff = 0;       // outside + uncovered, m3
  double max_protrusion = 0; // largest distance of a sphere surface beyond the mesh (bound), m
  double error_estimate = 0; // estimated relative error of the volumes above (fraction of V_S)
};

struct ClumpTemplate {
  std::string name;
  std::vector<std::array<double, 4>> spheres; // x y z r in the principal frame, m
  double volume = 0;                          // V_S, m3
  Vec3 centroid{};                            // polyhedron centroid in the mesh frame, m
  Vec3 principal_moments{};                   // per unit density, m5 (I / rho), ascending
  std::array<Vec3, 3> principal_axes{};       // rows: unit axes in the mesh frame (right-handed)
  Fidelity fidelity;
  std::string method;                         // "greedy" | "fm"
  std::string source;                         // mesh path
  std::string source_hash;                    // fnv1a64 of the mesh file bytes
  std::string mesh_report;                    // what the mesh checks found and fixed
};

struct ClumpLibrary {
  std::vector<ClumpTemplate> templates;
  Provenance provenance;
};

void write_clumps(const std::string& path, const ClumpLibrary& lib); // atomic
ClumpLibrary read_clumps(const std::string& path);

} // namespace interlock
