#pragma once
// Threads for a run that shares the machine (`--threads auto`): as many as the cores that other
// processes leave free, measured again every few seconds from /proc/stat and /proc/self/stat.
// A run's results do not depend on its thread count (docs/performance.md), so the count may
// change between any two steps; only the time does. Without /proc: all the machine's cores.
#include <chrono>

namespace interlock::solver {

// The next count from the current one and the cores free of other processes' work: a thread
// more only for most of a free core, one less once the others need this run's.
int next_threads(int current, int cores, double free);

class ThreadShare {
public:
  explicit ThreadShare(double interval_s = 2.0);
  int threads() const { return threads_; }
  // The count for the next steps (measured again once `interval_s` has passed since the last).
  int update(std::chrono::steady_clock::time_point now);

private:
  int cores_ = 1, threads_ = 1;
  double interval_ = 2;
  bool proc_ = false;
  long long busy0_ = 0, total0_ = 0, self0_ = 0;
  std::chrono::steady_clock::time_point t0_;
};

} // namespace interlock::solver
