#pragma once
// Rigid clumps: a body with the polyhedron's mass and principal inertia (clumps.h5), member
// spheres fixed in its principal frame, no contacts among them. Forces on the members sum to
// the body, torques about its centroid. Translation: leapfrog as for spheres. Rotation: the
// world angular momentum L is kicked by the torque, then the free rotation over the step is a
// symplectic splitting into exact rotations about the principal axes 1, 2, 3, 2, 1 (Dullweber,
// Leimkuhler & McLachlan 1997; the idea of LAMMPS' NO_SQUISH): |L| is conserved exactly and the
// energy error stays bounded, O((omega dt)^2).
#include "interlock/core/clumps.hpp"
#include "interlock/solver/particles.hpp"

#include <array>
#include <vector>

namespace interlock::solver {

struct Clump {
  V4 x;                                 // centroid, m
  std::array<double, 4> q{1, 0, 0, 0};  // unit quaternion (w, x, y, z), body -> world
  V4 v;                                 // m/s
  V4 L;                                 // world angular momentum, kg m2/s
  V4 inertia;                           // principal moments, kg m2
  double mass = 0;
  std::vector<V4> member_body;          // body-frame centres (w: radius)
  std::vector<std::int32_t> member_id;  // stable ids of the member spheres
  V4 omega() const;                     // world angular velocity
  V4 to_world(const V4& b) const;       // rotate a body-frame vector
  double kinetic_energy() const;
};

// Adds a clump of template `t` at `x` with orientation `q` (density gives mass and inertia).
int add_clump(Particles& p, std::vector<Clump>& clumps, const ClumpTemplate& t, double density,
              const V4& x, const std::array<double, 4>& q, int material);

// The clumps' members laid out for the integration, clump after clump in `order`: each member's
// sphere index and body-frame centre in one array each, so that a step reads them in a row
// instead of through each clump's own lists and the id-to-index map. Made again whenever the
// spheres are re-sorted (their indices change).
struct ClumpMembers {
  std::vector<std::int32_t> order; // the clumps, in the order they are integrated
  std::vector<std::int32_t> start; // order[k]'s members are entries [start[k], start[k + 1])
  std::vector<std::int32_t> index; // each member's sphere index
  // The members' body-frame centres (w: radius), once per distinct clump shape (clumps of one
  // template share theirs, so a library's few shapes stay in cache): order[k]'s are
  // body[shape[k] ...], in member order.
  std::vector<std::int32_t> shape;
  std::vector<V4> body;
};
ClumpMembers clump_members(const Particles& p, const std::vector<Clump>& clumps, std::vector<std::int32_t> order);

// Sums member forces, integrates the bodies (gravity, local damping alpha) and moves members,
// visiting the clumps in `members.order` (each clump is independent of the others, so any
// order gives the same result; memory order, clump_memory_order, reads and writes the members
// in a row).
void integrate_clumps(Particles& p, std::vector<Clump>& clumps, const ClumpMembers& members, const V4& gravity,
                      double dt, double alpha, int threads = 1);
// The clumps in the order of their first members in the sphere arrays.
std::vector<std::int32_t> clump_memory_order(const Particles& p, const std::vector<Clump>& clumps);

// Places the members from the body state (positions, velocities, spins).
void place_members(Particles& p, const Clump& c);

} // namespace interlock::solver
