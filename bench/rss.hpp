#pragma once
// The process's resident memory, for the benchmarks' bytes-per-sphere figures.
#include <cstdlib>
#include <fstream>
#include <string>

inline long rss_kb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0)
      return std::atol(line.c_str() + 6);
  return 0;
}
