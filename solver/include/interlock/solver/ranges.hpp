#pragma once
// Sphere-index ranges, one per thread, shared by every loop of a step (the skin check, the pair
// loop, the walls, the integration): a sphere is handled by the same thread throughout, so its
// state stays in that core's cache instead of crossing between cores between the loops.
#include <atomic>
#include <omp.h>
#include <vector>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace interlock::solver {

struct ThreadRanges {
  std::vector<int> cut{0, 0}; // thread q takes spheres [cut[q], cut[q + 1])
  // Each thread's seconds and neighbour entries in the last pair loop, and its entries per
  // second smoothed over the steps: the cuts follow the threads' speeds (the cores of a machine
  // need not be equally fast). Results do not depend on the cuts, only the time does.
  std::vector<double> busy, work, rate;
  int threads() const { return static_cast<int>(cut.size()) - 1; }
  void record(int q, double seconds, double entries) {
    busy[q] = seconds;
    work[q] = entries;
  }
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
  { // a smaller team than asked for (nested, limited) takes the ranges in turn
    for (int q = omp_get_thread_num(); q < nt; q += omp_get_num_threads())
      f(q, r.cut[q], r.cut[q + 1]);
  }
}

// Waits until `flag` is at least `value` (set with release by another thread of the team).
inline void wait_for(const std::atomic<int>& flag, int value) {
  while (flag.load(std::memory_order_acquire) < value) {
#if defined(__x86_64__)
    _mm_pause();
#endif
  }
}

} // namespace interlock::solver
