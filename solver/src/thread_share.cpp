#include "interlock/solver/thread_share.hpp"

#include <algorithm>
#include <fstream>
#include <omp.h>
#include <sstream>
#include <string>
#include <unistd.h>

namespace interlock::solver {
namespace {

// Busy and total jiffies of the whole machine (first line of /proc/stat).
bool machine(long long& busy, long long& total) {
  std::ifstream f("/proc/stat");
  std::string cpu;
  long long v[8] = {};
  if (!(f >> cpu) || cpu != "cpu")
    return false;
  for (auto& x : v)
    f >> x;
  if (!f)
    return false;
  total = v[0] + v[1] + v[2] + v[3] + v[4] + v[5] + v[6] + v[7];
  busy = total - v[3] - v[4]; // less idle and iowait
  return true;
}

// This process's user + system jiffies (fields 14 and 15 of /proc/self/stat).
bool self(long long& jiffies) {
  std::ifstream f("/proc/self/stat");
  std::string line;
  if (!std::getline(f, line))
    return false;
  const auto close = line.rfind(')'); // the command name may hold spaces
  if (close == std::string::npos)
    return false;
  std::istringstream in(line.substr(close + 2));
  std::string field;
  long long utime = 0, stime = 0;
  for (int k = 3; k <= 15 && in >> field; ++k) {
    if (k == 14)
      utime = std::stoll(field);
    if (k == 15)
      stime = std::stoll(field);
  }
  jiffies = utime + stime;
  return static_cast<bool>(in);
}

} // namespace

int next_threads(int current, int cores, double free) {
  if (free >= current + 0.7)
    return std::min(cores, static_cast<int>(free + 0.3));
  if (free < current - 0.4)
    return std::max(1, static_cast<int>(free + 0.6));
  return current;
}

ThreadShare::ThreadShare(double interval_s) : interval_(interval_s) {
  cores_ = std::max(1, omp_get_num_procs());
  proc_ = machine(busy0_, total0_) && self(self0_);
  threads_ = proc_ ? 1 : cores_; // start alone on one core; take more once they are seen free
  t0_ = std::chrono::steady_clock::now();
}

int ThreadShare::update(std::chrono::steady_clock::time_point now) {
  if (!proc_ || std::chrono::duration<double>(now - t0_).count() < interval_)
    return threads_;
  long long busy = 0, total = 0, mine = 0;
  if (!machine(busy, total) || !self(mine) || total <= total0_)
    return threads_;
  // Cores in use over the interval, by everyone and by this run; the rest is free.
  const double used = static_cast<double>(busy - busy0_) / static_cast<double>(total - total0_) * cores_;
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  const double ours = static_cast<double>(mine - self0_) / ticks / std::chrono::duration<double>(now - t0_).count();
  threads_ = next_threads(threads_, cores_, cores_ - std::max(0.0, used - ours));
  busy0_ = busy, total0_ = total, self0_ = mine, t0_ = now;
  return threads_;
}

} // namespace interlock::solver
