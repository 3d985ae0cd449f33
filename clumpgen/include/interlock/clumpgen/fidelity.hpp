#pragma once
// How well a union of spheres fills a mesh: V_C, E_V, volume outside, mesh volume not covered,
// their sum, the largest protrusion, with an error estimate kept below a stated tolerance.
#include "interlock/clumpgen/mesh_query.hpp"
#include "interlock/core/clumps.hpp"

namespace interlock::clumpgen {

using Sphere = std::array<double, 4>; // x y z r

// Lines parallel to x on a (y, z) grid: along each line the mesh's inside intervals (ray
// against the AABB tree) and the union of the spheres' chords are exact; the volumes are a
// midpoint quadrature over (y, z). Its error is estimated on the same lines from the two
// volumes known exactly — the polyhedron's (mass_properties) and the sum of the sphere
// volumes — and the lines are refined until 2 x that estimate is below `tolerance` (as a
// fraction of V_S), or the line budget is spent.
Fidelity measure_fidelity(const MeshQuery& q, double mesh_volume, const std::vector<Sphere>& s,
                          double tolerance = 0.002);

// Volume of a union of spheres alone, same scheme (tests and reports).
double union_volume(const std::vector<Sphere>& s, int lines_per_axis);

} // namespace interlock::clumpgen
