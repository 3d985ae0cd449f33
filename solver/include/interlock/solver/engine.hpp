#pragma once
// One DEM time step, in order: (re-sort and) rebuild neighbours when stale, clear forces,
// sphere-sphere contacts, walls, integration, wall motion. The parts are free functions on the
// state; the engine only holds the state and calls them in this order.
#include "interlock/solver/bodies/clump.hpp"
#include "interlock/solver/interactions.hpp"

#include <unordered_set>

namespace interlock::solver {

struct Engine {
  Particles p;
  NeighborList nl;
  std::vector<Wall> walls;
  std::vector<Clump> clumps;
  ContactTable table;
  V4 gravity{0, 0, -9.81, 0};
  double dt = 1e-6;
  double alpha = 0;   // local damping
  double time = 0;
  long steps = 0;
  int threads = 1;
  bool sort = true;   // re-sort spheres by position at each rebuild
  int bonds_broken = 0;
  ThreadBuffers buffers; // scratch of the threaded pair loop (not state)


  // The bonds' records (spheres, class, constants, law, state). While the engine steps, the
  // intact bonds' state lives in its bond blocks; bonds() writes it into the records first.
  // edit_bonds() is for changing or adding records: the blocks are made again at the next step.
  // The records' ids, constants and broken flags are always current.
  const std::vector<contact::Bond>& bonds() const;
  std::vector<contact::Bond>& edit_bonds();
  size_t bond_count() const { return bonds_.size(); }

  void step();
  void rebuild();
  // After a protocol changed spheres' radii (pos.w) between steps: the contact beside each bond
  // takes its stiffness from the radii, so the bond blocks' copies are made again from them (the
  // neighbour lists are the caller's to rebuild once the radii grew by a part of the skin).
  void radii_changed();
  // Critical time step estimate (PHYSICS.md): min over spheres of sqrt(m/k_tran) and
  // sqrt(I/k_rot), with the bonds' stiffnesses and, for contacts, max(current contacts, 1)
  // contacts of a sphere's own size; a clump member's rotation is its clump's, about each
  // principal axis with the member's lever; times `safety`.
  double critical_dt(double safety = 0.5) const;
  size_t sphere_contacts() const; // pairs in contact at the last force evaluation
  double kinetic_energy() const;
  // Mean |net force| over mean |contact force| of the free spheres and clumps (1 when nothing
  // touches but something is pushed, as in free fall; 0 when nothing is pushed at all).
  double unbalanced_force_ratio() const;
  // Derived state after a checkpoint is read.
  void after_load() {
    moved_at_ = -1;
    refresh_bonded();
    clump_members_ = clump_members(p, clumps, clump_memory_order(p, clumps));
    blocks_valid_ = false;
    records_stale_ = false;
  }

private:
  mutable std::vector<contact::Bond> bonds_;
  BondBlocks blocks_;          // the intact bonds' state while stepping (made at the first step after an edit)
  bool blocks_valid_ = false;
  mutable bool records_stale_ = false; // the blocks hold newer state than the records
  std::unordered_set<std::uint64_t> bonded_; // intact bonds, by stable ids
  size_t bonds_seen_ = ~size_t{0};
  ClumpMembers clump_members_; // clumps by their members' place in memory (any order is correct)
  ThreadRanges ranges_; // the step's sphere ranges, one per thread (rows balanced by entries)
  // The skin check of the last step's integration, for the step after it: valid while `steps`
  // is moved_at_ (nothing but the engine moves spheres between steps; a load resets it) and
  // there are no clumps (their members move after it).
  bool moved_ = true;
  long moved_at_ = -1;
  void refresh_bonded();
  void team_step(); // pairs, walls and integration in one team (no bonds)
  void move_dead_weight(Wall& w) const; // its velocity from its load and the spheres' push
};

} // namespace interlock::solver
