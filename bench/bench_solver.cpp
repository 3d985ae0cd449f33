// Benchmark (not a test): the common solver case of ../shared/bench/README.md. Monodisperse
// 10 mm spheres settled in a square column, linear spring-dashpot (kn = kt = 1e5 N/m, gamma_n =
// 5170 1/s x m_eff, mu = 0.5, tangential history), no local damping, dt = 1.3e-5 s, skin 1 mm;
// 500 untimed steps, then the timed steps. Prints particle-steps per second, the mean contacts
// per particle (2 x sphere-sphere contacts / N) and the memory per sphere.
// Usage: bench_solver [--threads T] [--repeat R] N [N ...]   (default 2000 10000 50000)
#include "interlock/solver/engine.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace interlock::solver;
namespace fs = std::filesystem;

namespace {

std::string find_start(int n) {
  for (const char* up : {"../shared/bench", "../../shared/bench", "../../../shared/bench"}) {
    const auto p = fs::path(up) / ("start_" + std::to_string(n) + ".txt");
    if (fs::exists(p))
      return p.string();
  }
  return "";
}

long rss_kb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0)
      return std::atol(line.c_str() + 6);
  return 0;
}

Engine setup(const std::string& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  double L = 0, H = 0;
  std::sscanf(first.c_str(), "# L=%lf H=%lf", &L, &H);
  Engine e;
  double x, y, z, r;
  while (in >> x >> y >> z >> r) {
    const double m = 2650.0 * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
    e.p.add({x, y, z, 0}, r, m, 0, -1);
  }
  contact::LinearParams c;
  c.kn = c.ks = 1e5;
  c.gamma_n = 5170;
  c.mu = 0.5;
  e.table.set(0, 0, c);
  e.dt = 1.3e-5;
  e.nl.skin = 1e-3;
  auto wall = [&](const char* name, V4 point, V4 normal) {
    Wall w;
    w.name = name;
    w.point = point;
    w.normal = normal;
    e.walls.push_back(w);
  };
  wall("floor", {0, 0, 0, 0}, {0, 0, 1, 0});
  wall("x0", {0, 0, 0, 0}, {1, 0, 0, 0});
  wall("x1", {L, 0, 0, 0}, {-1, 0, 0, 0});
  wall("y0", {0, 0, 0, 0}, {0, 1, 0, 0});
  wall("y1", {0, L, 0, 0}, {0, -1, 0, 0});
  return e;
}

} // namespace

int main(int argc, char** argv) {
  int threads = 1, repeat = 3;
  std::vector<int> ns;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--threads" && a + 1 < argc)
      threads = std::atoi(argv[++a]);
    else if (s == "--repeat" && a + 1 < argc)
      repeat = std::atoi(argv[++a]);
    else
      ns.push_back(std::atoi(argv[a]));
  }
  if (ns.empty())
    ns = {2000, 10000, 50000};
  for (int n : ns) {
    const std::string path = find_start(n);
    if (path.empty()) {
      std::printf("bench_solver: N=%d: ../shared/bench/start_%d.txt absent: skipped\n", n, n);
      continue;
    }
    const long steps = std::getenv("BENCH_STEPS") ? std::atol(std::getenv("BENCH_STEPS")) : n <= 2000 ? 50000 : n <= 10000 ? 10000 : 3000;
    std::vector<double> rates;
    double cpp = 0, kb = 0;
    long builds = 0;
    for (int r = 0; r < repeat; ++r) {
      const long before = rss_kb();
      Engine e = setup(path);
      e.threads = threads;
      for (int s = 0; s < 500; ++s)
        e.step();
      kb = static_cast<double>(rss_kb() - before) * 1024.0 / e.p.size();
      const int b0 = e.nl.builds;
      const auto t0 = std::chrono::steady_clock::now();
      for (long s = 0; s < steps; ++s)
        e.step();
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rates.push_back(static_cast<double>(e.p.size()) * steps / sec);
      cpp = 2.0 * e.sphere_contacts() / e.p.size();
      builds = e.nl.builds - b0;
    }
    std::sort(rates.begin(), rates.end());
    std::printf("bench_solver: N=%d threads=%d steps=%ld: %.2f M particle-steps/s (median of %d; "
                "min %.2f max %.2f), contacts/particle %.3f, rebuilds %ld, memory %.0f B/sphere\n",
                n, threads, steps, rates[rates.size() / 2] / 1e6, repeat, rates.front() / 1e6,
                rates.back() / 1e6, cpp, builds, kb);
  }
  return 0;
}
