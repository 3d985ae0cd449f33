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

// Sums member forces, integrates the bodies (gravity, local damping alpha) and moves members,
// visiting the clumps in `order` (each clump is independent of the others, so any order gives
// the same result; memory order, clump_memory_order, reads and writes the members in a row).
void integrate_clumps(Particles& p, std::vector<Clump>& clumps, const std::vector<std::int32_t>& order,
                      const V4& gravity, double dt, double alpha, int threads = 1);
// The clumps in the order of their first members in the sphere arrays.
std::vector<std::int32_t> clump_memory_order(const Particles& p, const std::vector<Clump>& clumps);

// Places the members from the body state (positions, velocities, spins).
void place_members(Particles& p, const Clump& c);

} // namespace interlock::solver
