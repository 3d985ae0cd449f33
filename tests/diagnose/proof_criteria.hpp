#pragma once
// The proof criteria of `postproc diagnose`, shared by the rib-tension proof in CI
// (tests/diagnose) and the granular proof in bench/ (bench_diagnose_shear): verdict.csv read
// back, the flagged window against the truth's footprint, shuffled residuals rescanned, two
// diagnoses at a time. No test framework here: the bench uses it too.
#include "interlock/postproc/diagnose/stats.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <future>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace proof {

inline std::map<std::string, std::string> read_kv(const std::string& path) {
  std::map<std::string, std::string> m;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma != std::string::npos)
      m[line.substr(0, comma)] = line.substr(comma + 1);
  }
  return m;
}

inline double num(const std::map<std::string, std::string>& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? NAN : std::stod(it->second);
}

// Does the flagged window [flag_x0, flag_x1] hold a point the truth moved by > 2 sigma?
inline bool flag_overlaps(const std::map<std::string, std::string>& v, const std::string& footprint) {
  if (num(v, "flagged") != 1)
    return false;
  std::ifstream in(footprint);
  std::string line;
  std::getline(in, line);
  const double a = num(v, "flag_x0"), b = num(v, "flag_x1");
  while (std::getline(in, line)) {
    const double x = std::stod(line.substr(0, line.find(',')));
    if (line.back() == '1' && x >= a - 1e-12 && x <= b + 1e-12)
      return true;
  }
  return false;
}

// Shuffled standardised residuals of the baseline (from the curves table): flagged?
inline bool shuffled_flagged(const std::string& curves, int seed) {
  std::ifstream in(curves);
  std::string line;
  std::vector<double> z;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || !std::isdigit(static_cast<unsigned char>(line[0])))
      continue;
    std::vector<double> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ','))
      c.push_back(std::stod(cell));
    z.push_back((c[3] - c[1]) / c[2]);
  }
  std::mt19937_64 rng(77 + seed);
  std::shuffle(z.begin(), z.end(), rng);
  return interlock::postproc::diagnose::scan(z, 999, 5 + seed).p < 0.01;
}

// `f(k)` for k = 0..n-1, two at a time; results in order.
template <class F> auto in_pairs(int n, F f) {
  std::vector<decltype(f(0))> out(static_cast<size_t>(n));
  for (int k = 0; k < n; k += 2) {
    auto second = std::async(std::launch::async, [&, k] { if (k + 1 < n) out[static_cast<size_t>(k + 1)] = f(k + 1); });
    out[static_cast<size_t>(k)] = f(k);
    second.get();
  }
  return out;
}

} // namespace proof
