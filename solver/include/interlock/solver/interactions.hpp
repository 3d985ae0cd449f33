#pragma once
// Force loops: sphere-sphere contacts over the neighbour list, sphere-wall contacts over the
// walls' candidate lists. Contact parameters come per material pair.
#include "interlock/solver/contact/linear.hpp"
#include "interlock/solver/contact/parallel_bond.hpp"
#include "interlock/solver/neighbors.hpp"
#include "interlock/solver/particles.hpp"
#include "interlock/solver/ranges.hpp"
#include "interlock/solver/walls.hpp"

#include <atomic>
#include <cstddef>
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
  bool operator==(const ContactTable&) const = default;
};

// Scratch of the threaded loops, kept between steps: the bond loop's bond loads, the wall
// loop's candidate loads.
struct ThreadBuffers {
  std::vector<V4> bond_load;               // per bond position: force on b (w: 1 intact), torque on a, on b
  std::vector<std::vector<V4>> wall_load; // per wall, per candidate
  std::vector<V4> wall_sum;               // per thread, per wall: the sums carried (wall_loads_carry)
};

// Sets p.force / p.torque to the spheres' contact loads (pair_forces.cpp; the other loops then
// add theirs). Threads own the ranges' blocks of rows and spheres; every sphere's loads are
// summed in the one-thread order, so the result is the same for any thread count and ranges.
// Records each thread's time and entries in the ranges (ThreadRanges::busy, work).
void pair_forces(Particles& p, NeighborList& nl, const ContactTable& t, double dt, ThreadRanges& ranges);
// Positions of more than this many bytes (4 MB: 131,072 spheres) count as beyond the caches:
// the pair loop then prefetches further ahead and clears the loads with streaming stores. The
// same numbers either way; a variable so that tests can take both paths.
inline std::size_t far_state_bytes = std::size_t{4} << 20;

// The same loop for a team run by the caller (Engine::step runs the pairs, walls and integration
// in one team): made before the team; then block(q) on each thread q of a team of
// ranges.threads() threads, or all() on one thread when the team is smaller.
class PairTeam {
public:
  PairTeam(Particles& p, NeighborList& nl, const ContactTable& t, double dt, const ThreadRanges& ranges);
  void block(int q);
  void all();
  // Thread q may move its spheres once this returns: every boundary pass (they read earlier
  // blocks' spheres) and the rows of every earlier block (they read later blocks' spheres) done.
  void wait_to_move(int q) const;
  // The spheres of block q that other threads read in this step: [cut[q], below) by the rows of
  // earlier blocks (they may move after wait_to_move), [above, cut[q + 1]) by the boundary passes
  // of later ones (done by the time block q's rows are: its rows wait for them). The others may
  // move as soon as their own loads are in.
  void shared(int q, int& below, int& above) const;

private:
  int first_reaching(int c) const;
  void open(int q);
  Particles& P_;
  NeighborList& nl_;
  const ContactTable& t_;
  double dt_;
  const std::vector<int>& cut_;
  std::atomic<int> passes_{0};
  std::vector<std::atomic<int>> rows_done_; // per block
};

// The intact bonds in blocks (contact::BondBlock), in bond order, while the engine steps: the
// blocks hold the bonds' state between steps, the records (contact::Bond) are written from them
// when read (Engine::bonds). Made from the records (build); the spheres' places after a re-sort
// (place); the contact constants and the viscous factor again when the contact table or the step
// change (bond_forces does). start/entry: each sphere's bonds in bond order (entry 2g: the sphere is
// a of the bond at position g = block * kBondBatch + slot, 2g + 1: its b), for the threaded loop.
struct BondBlocks {
  std::vector<contact::BondBlock> block;
  contact::BondRows rows;
  std::vector<std::int32_t> rec, id_a, id_b; // per position: the record, the spheres' stable ids
  ContactTable table; // the contact constants' table and step
  double dt = 0;
  std::vector<std::int32_t> start, entry;
  void build(const Particles& p, const std::vector<contact::Bond>& bonds, const ContactTable& t, double dt);
  void place(const Particles& p);
  void constants(const Particles& p, const ContactTable& t, double dt);
  void store(std::vector<contact::Bond>& bonds) const; // the state into the (intact) records
};

// Parallel bonds, and the linear contact acting beside each intact bond, measured from the
// distance at formation (PFC's reference gap: an assembly is stress-free when bonded).
// A bond that breaks is marked in its record (`bonds`), its state cleared there; returns how
// many broke in this step (the blocks are then to be made again). With threads (the ranges),
// the same loads bit for bit as on one thread.
int bond_forces(Particles& p, BondBlocks& blocks, std::vector<contact::Bond>& bonds, const ContactTable& t,
                double dt, const ThreadRanges& ranges, ThreadBuffers& buffers);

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

void build_wall_candidates(const Particles& p, std::vector<Wall>& walls, double skin, int threads = 1);
// Adds the walls' contact forces to the spheres, and their reactions to Wall::force (summed in
// candidate order: the same for any ranges).
void wall_forces(Particles& p, std::vector<Wall>& walls, const ContactTable& t, double dt,
                 const ThreadRanges& ranges, ThreadBuffers& buffers);
// The same in parts, for a team run by the caller: wall_loads_open before the team, wall_loads
// on each thread's sphere range [lo, hi); then, so that no thread reads another's candidate
// loads, each thread's sums carried on from the previous thread's, in range order
// (wall_loads_carry: `from` the previous range's sums or null for the first, into `to`; x, y, z
// the reaction, w the stiffness, per wall), and wall_loads_apply with the last one's.
void wall_loads_open(const std::vector<Wall>& walls, ThreadBuffers& buffers);
void wall_loads(Particles& p, std::vector<Wall>& walls, const ContactTable& t, double dt, int lo, int hi,
                ThreadBuffers& buffers);
void wall_loads_carry(const std::vector<Wall>& walls, const ThreadBuffers& buffers, int lo, int hi, const V4* from,
                      V4* to);
void wall_loads_apply(std::vector<Wall>& walls, const V4* sums);

} // namespace interlock::solver
