#pragma once
// Force loops: sphere-sphere contacts over the neighbour list, sphere-wall contacts over the
// walls' candidate lists. Contact parameters come per material pair.
#include "interlock/solver/contact/linear.hpp"
#include "interlock/solver/contact/parallel_bond.hpp"
#include "interlock/solver/neighbors.hpp"
#include "interlock/solver/particles.hpp"
#include "interlock/solver/ranges.hpp"
#include "interlock/solver/walls.hpp"

#include <vector>

namespace interlock::solver {

struct ContactTable {
  int n = 1;
  std::vector<contact::LinearParams> p{contact::LinearParams{}};
  const contact::LinearParams& get(int a, int b) const { return p[a * n + b]; }
  void resize(int materials) {
    n = materials;
    p.assign(static_cast<size_t>(n) * n, contact::LinearParams{});
  }
  void set(int a, int b, const contact::LinearParams& v) {
    p[a * n + b] = v;
    p[b * n + a] = v;
  }
};

// Scratch of the threaded loops, kept between steps: the bond loop's per-thread force buffers,
// the wall loop's candidate loads.
struct ThreadBuffers {
  std::vector<std::vector<V4>> force, torque; // per thread
  std::vector<std::vector<V4>> wall_load;     // per wall, per candidate
};

// Sets p.force / p.torque to the spheres' contact loads (pair_forces.cpp; the other loops then
// add theirs). Threads own the ranges' blocks of rows and spheres; every sphere's loads are
// summed in the one-thread order, so the result is the same for any thread count and ranges.
// Records each thread's time and entries in the ranges (ThreadRanges::busy, work).
void pair_forces(Particles& p, NeighborList& nl, const ContactTable& t, double dt, ThreadRanges& ranges);

// Parallel bonds, and the linear contact acting beside each intact bond, measured from the
// distance at formation (PFC's reference gap: an assembly is stress-free when bonded).
// Returns how many bonds broke in this step.
int bond_forces(Particles& p, std::vector<contact::Bond>& bonds, const ContactTable& t, double dt,
                int threads, ThreadBuffers& buffers);

// Every contact as it stands (for frames): ids (sphere ids, or sphere id and wall index),
// kind 0 sphere-sphere / 1 sphere-wall, contact point, normal (from the first to the second),
// normal force (compression positive) and shear force on the second body.
struct ContactSnapshot {
  std::vector<std::int32_t> ids;
  std::vector<std::int8_t> kind;
  std::vector<double> point, normal, fn, fs;
};
ContactSnapshot contact_snapshot(const Particles& p, const NeighborList& nl,
                                 const std::vector<Wall>& walls, const ContactTable& t);

void build_wall_candidates(const Particles& p, std::vector<Wall>& walls, double skin);
// Adds the walls' contact forces to the spheres, and their reactions to Wall::force (summed in
// candidate order: the same for any ranges).
void wall_forces(Particles& p, std::vector<Wall>& walls, const ContactTable& t, double dt,
                 const ThreadRanges& ranges, ThreadBuffers& buffers);

} // namespace interlock::solver
