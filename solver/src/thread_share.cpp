#include "interlock/solver/thread_share.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <omp.h>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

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

// This process's cgroup for a controller (v1: "cpu", "cpuacct") or the unified hierarchy (v2:
// ""), from /proc/self/cgroup; "/" when not listed.
std::string own_cgroup(const std::string& controller) {
  std::ifstream f("/proc/self/cgroup");
  std::string line;
  while (std::getline(f, line)) {
    const auto a = line.find(':'), b = a == std::string::npos ? a : line.find(':', a + 1);
    if (b == std::string::npos)
      continue;
    std::stringstream list(line.substr(a + 1, b - a - 1));
    std::string c;
    bool match = controller.empty() && list.str().empty();
    while (!match && std::getline(list, c, ','))
      match = c == controller;
    if (match)
      return line.substr(b + 1);
  }
  return "/";
}

// The folders where a controller's files may be: the process's own cgroup, then the top of the
// mount (`subs`: the v1 mount names of the controller, "" for v2).
std::vector<std::string> folders(const std::string& root, const std::string& controller,
                                 const std::vector<std::string>& subs) {
  std::vector<std::string> d;
  const std::string own = own_cgroup(controller);
  for (const auto& s : subs) {
    d.push_back(root + s + own);
    d.push_back(root + s);
  }
  return d;
}

} // namespace

int quota_cores(const std::string& root) {
  auto whole = [](double q, double period) { return period > 0 ? std::max(1, static_cast<int>(q / period + 1e-9)) : 0; };
  for (const auto& d : folders(root, "", {""})) { // v2: "max 100000" or "200000 100000"
    std::ifstream f(d + "/cpu.max");
    std::string q;
    double period = 0;
    if (f >> q >> period)
      return q == "max" ? 0 : whole(std::atof(q.c_str()), period);
  }
  for (const auto& d : folders(root, "cpu", {"/cpu", "/cpu,cpuacct"})) { // v1: -1 for none
    std::ifstream fq(d + "/cpu.cfs_quota_us"), fp(d + "/cpu.cfs_period_us");
    double q = 0, period = 0;
    if (fq >> q && fp >> period)
      return q <= 0 ? 0 : whole(q, period);
  }
  return 0;
}

double cgroup_usage(const std::string& root) {
  for (const auto& d : folders(root, "", {""})) {
    std::ifstream f(d + "/cpu.stat");
    std::string key;
    double v = 0;
    while (f >> key >> v)
      if (key == "usage_usec")
        return v * 1e-6;
  }
  for (const auto& d : folders(root, "cpuacct", {"/cpuacct", "/cpu,cpuacct"})) {
    std::ifstream f(d + "/cpuacct.usage");
    double ns = 0;
    if (f >> ns)
      return ns * 1e-9;
  }
  return -1;
}

int next_threads(int current, int cores, double free) {
  if (free >= current + 0.7)
    return std::min(cores, static_cast<int>(free + 0.3));
  if (free < current - 0.4)
    return std::max(1, static_cast<int>(free + 0.6));
  return current;
}

ThreadShare::ThreadShare(double interval_s, const std::string& cgroup_root) : interval_(interval_s) {
  cores_ = std::max(1, omp_get_num_procs());
  const int quota = quota_cores(cgroup_root);
  if (quota > 0) {
    cores_ = std::min(cores_, quota);
    usage0_ = cgroup_usage(cgroup_root);
    if (usage0_ >= 0)
      quota_root_ = cgroup_root;
  }
  // Under a quota whose usage cannot be read, /proc/stat (the host's) would mislead: all its cores.
  const bool others = quota > 0 ? !quota_root_.empty() : machine(busy0_, total0_);
  proc_ = others && self(self0_);
  threads_ = proc_ ? 1 : cores_; // start alone on one core; take more once they are seen free
  t0_ = std::chrono::steady_clock::now();
}

int ThreadShare::update(std::chrono::steady_clock::time_point now) {
  if (!proc_ || std::chrono::duration<double>(now - t0_).count() < interval_)
    return threads_;
  const double wall = std::chrono::duration<double>(now - t0_).count();
  long long busy = 0, total = 0, mine = 0;
  double usage = 0, used = 0; // cores in use over the interval, by everyone (the machine or the cgroup)
  if (quota_root_.empty()) {
    if (!machine(busy, total) || total <= total0_)
      return threads_;
    used = static_cast<double>(busy - busy0_) / static_cast<double>(total - total0_) * cores_;
  } else {
    if ((usage = cgroup_usage(quota_root_)) < 0)
      return threads_;
    used = (usage - usage0_) / wall;
  }
  if (!self(mine))
    return threads_;
  // ... and by this run; the rest is free.
  const double ours = static_cast<double>(mine - self0_) / static_cast<double>(sysconf(_SC_CLK_TCK)) / wall;
  threads_ = next_threads(threads_, cores_, cores_ - std::max(0.0, used - ours));
  busy0_ = busy, total0_ = total, usage0_ = usage, self0_ = mine, t0_ = now;
  return threads_;
}

} // namespace interlock::solver
