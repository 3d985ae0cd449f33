#pragma once
// Sphere-index ranges, one per thread, shared by every loop of a step (the skin check, the pair
// loop, the walls, the integration): a sphere is handled by the same thread throughout, so its
// state stays in that core's cache instead of crossing between cores between the loops.
#include <omp.h>
#include <vector>

namespace interlock::solver {

struct ThreadRanges {
  std::vector<int> cut{0, 0}; // thread q takes spheres [cut[q], cut[q + 1])
  int threads() const { return static_cast<int>(cut.size()) - 1; }
  int size() const { return cut.back(); }
};

// f(q, lo, hi) on each thread's range of spheres [0, n); on the calling thread alone, over all
// of them, when there is one range or the ranges are not (yet) those of n spheres.
template <class F> void on_ranges(const ThreadRanges& r, int n, F&& f) {
  const int nt = r.threads();
  if (nt <= 1 || r.size() != n) {
    f(0, 0, n);
    return;
  }
#pragma omp parallel num_threads(nt)
  {
    const int q = omp_get_thread_num();
    f(q, r.cut[q], r.cut[q + 1]);
  }
}

} // namespace interlock::solver
