#pragma once
// Sphere clumps for a closed mesh at a target volume error.
//  - "greedy" (default): maximal inscribed spheres tangent at dense surface samples (the
//    shrinking-ball construction against the AABB tree) and the same balls refined uphill on
//    the distance function (refine_ball), chosen greedily by the interior volume
//    they add until E_V is met, then pruned of spheres that no longer add enough, and checked
//    with measure_fidelity (more are added if the check misses the target).
//  - "fm": Ferellec & McDowell (2010) as seed 001 describes it: spheres grown inward from
//    random surface points (not yet inside a sphere) to the largest size that does not cross
//    the surface, in random order, until E_V is met; points within (1 + fm_tolerance) r of an
//    existing sphere's centre are passed over, as the method's distance tolerance (dropped to
//    0 when every remaining point is near a sphere and the target is not met yet).
#include "interlock/clumpgen/fidelity.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace interlock::clumpgen {

struct ClumpOptions {
  double ev_target = 0.087;
  std::string method = "greedy";
  std::uint64_t seed = 1;
  int max_spheres = 1000;
  double min_radius = 0;   // m; 0: 1 % of the equivalent-sphere radius
  int candidates = 2000;   // surface samples for greedy candidates
  int interior_points = 60000;
  double symdiff_factor = 2; // fail unless symdiff <= factor x ev_target x V_S
  double fm_tolerance = 0.1; // fm: surface points within (1 + tol) r of a sphere centre are taken
};

struct ClumpResult {
  std::vector<Sphere> spheres; // mesh frame, in the order chosen
  Fidelity fidelity;
};

// The largest sphere tangent to the surface at p (outward normal n) that does not cross it.
Sphere shrinking_ball(const MeshQuery& q, const Vec3& p, const Vec3& n, double r0);

// Moves a ball's centre uphill on the distance-to-surface function (towards the medial axis)
// and returns the largest ball found there: a locally maximal inscribed sphere.
Sphere refine_ball(const MeshQuery& q, const Sphere& s);

// Throws Error (naming `source`) when the target cannot be met within the limits.
ClumpResult make_clump(const Mesh& m, const MeshQuery& q, double mesh_volume,
                       const ClumpOptions& o, const std::string& source);

} // namespace interlock::clumpgen
