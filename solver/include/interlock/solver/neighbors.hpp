#pragma once
// Verlet neighbour list (half list, CSR) built on a cell grid, with the shear history of each
// pair stored beside it and carried over rebuilds by the spheres' stable ids.
#include "interlock/solver/particles.hpp"
#include "interlock/solver/ranges.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace interlock::solver {

class NeighborList {
public:
  StateArray<std::int32_t> start; // size n + 1
  StateArray<std::int32_t> j;     // partner of entry k (> i)
  StateArray<V4> fs;              // shear force on j at entry k (w: 1 while in contact)
  StateArray<V4> mr;              // rolling moment on j at entry k (rolling resistance)
  StateArray<std::int32_t> row;   // row of entry k (derived, filled by the pair loop)
  StateArray<std::int32_t> reach; // last partner of rows 0..i (derived, filled by the pair loop)
  double skin = 1e-3;
  int builds = 0;

  // Rebuild when any sphere moved more than half the skin since the last build (each thread
  // checks its range; one range when `r` does not cover the spheres).
  bool stale(const Particles& p, const ThreadRanges& r) const;
  // Ranges of rows, one per thread, with numbers of entries in proportion to the threads'
  // measured speeds (equal at first).
  void balance(int threads, ThreadRanges& r) const;
  // `excluded(i, j)`: pairs never in contact here (same clump, bonded); called from `threads`
  // threads at once, so it must only read; the threads take the rows of `ranges` when given
  // (the step's), else equal shares. The list is the same for any thread count and ranges.
  void build(const Particles& p, const std::function<bool(int, int)>& excluded, int threads = 1,
             const ThreadRanges* ranges = nullptr);
  size_t entries() const { return j.size(); }
  // The derived arrays (row, reach) made again by the next pair loop: after the list changed.
  void forget_derived() {
    row.clear();
    reach.clear();
  }

  // Positions and ids at the last build (entries refer to those indices); kept for checkpoints.
  StateArray<V4> pos0_;
  StateArray<std::int32_t> old_id_;

private:
  // Each build thread's new rows, kept between builds: growing fresh arrays at every build
  // cost page faults, which threads take one at a time (the build did not get faster on two).
  struct RowBlock {
    StateArray<std::int32_t> j, count;
    StateArray<V4> fs, mr;
  };
  std::vector<RowBlock> blocks_;
};

} // namespace interlock::solver
