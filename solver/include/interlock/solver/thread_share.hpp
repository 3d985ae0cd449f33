#pragma once
// Threads for a run that shares the machine (`--threads auto`): as many as the cores that other
// processes leave free, measured again every few seconds from /proc/stat and /proc/self/stat.
// Under a CPU quota (a container's cgroup, v2 `cpu.max` or v1 `cpu.cfs_quota_us`) the cores are
// the quota's and the others' work is the cgroup's usage less this run's: /proc/stat is the
// host's there. A run's results do not depend on its thread count (docs/performance.md), so the
// count may change between any two steps; only the time does. Without /proc: all the cores.
#include <chrono>
#include <string>

namespace interlock::solver {

// The next count from the current one and the cores free of other processes' work: a thread
// more only for most of a free core, one less once the others need this run's.
int next_threads(int current, int cores, double free);

// The whole cores a CPU quota under the cgroup mount `root` allows (at least 1), or 0 if no
// quota is set or none can be read. The process's own cgroup (/proc/self/cgroup) first, then
// the mount's top (a container's namespace).
int quota_cores(const std::string& root = "/sys/fs/cgroup");
// CPU seconds used by that cgroup (v2 `cpu.stat` usage_usec, v1 `cpuacct.usage`), or < 0.
double cgroup_usage(const std::string& root = "/sys/fs/cgroup");

class ThreadShare {
public:
  explicit ThreadShare(double interval_s = 2.0, const std::string& cgroup_root = "/sys/fs/cgroup");
  int threads() const { return threads_; }
  int cores() const { return cores_; }
  // The count for the next steps (measured again once `interval_s` has passed since the last).
  int update(std::chrono::steady_clock::time_point now);

private:
  int cores_ = 1, threads_ = 1;
  double interval_ = 2;
  bool proc_ = false;
  std::string quota_root_; // set when the cores are a quota's: the others' work from its usage
  long long busy0_ = 0, total0_ = 0, self0_ = 0;
  double usage0_ = 0;
  std::chrono::steady_clock::time_point t0_;
};

} // namespace interlock::solver
