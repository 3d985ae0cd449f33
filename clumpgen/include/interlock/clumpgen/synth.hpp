#pragma once
// Angular gravel-like test particles: convex hulls of points scattered about an ellipsoid with
// Zingg-style ratios (intermediate/long = elongation, short/intermediate = flatness; seed 004's
// flat-and-elongated ratio long/short = 1/(elongation x flatness) = 2.3 e.g. 0.7 and 0.62).
#include "interlock/clumpgen/mesh.hpp"

#include <cstdint>

namespace interlock::clumpgen {

struct SynthOptions {
  int vertices = 30;        // points before the hull (fewer: more angular)
  double elongation = 0.7;  // intermediate / long axis
  double flatness = 0.62;   // short / intermediate axis
  double roughness = 0.15;  // radial scatter of the points, fraction
  double size = 0.0168;     // equivalent-sphere diameter, m
  std::uint64_t seed = 1;
};

Mesh synth_particle(const SynthOptions& o);

// A closed sphere tessellated by subdividing an icosahedron `levels` times (20 * 4^levels faces).
Mesh icosphere(double radius, int levels);
// Loop-free midpoint subdivision: each triangle into four, new vertices on the edges (shape
// kept exactly); for making large meshes in benchmarks.
Mesh subdivide(const Mesh& m);

} // namespace interlock::clumpgen
