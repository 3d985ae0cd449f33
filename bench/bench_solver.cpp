// Benchmark (not a test): the common solver case of ../shared/bench/README.md. Monodisperse
// 10 mm spheres settled in a square column, linear spring-dashpot (kn = kt = 1e5 N/m, gamma_n =
// 5170 1/s x m_eff, mu = 0.5, tangential history), no local damping, dt = 1.3e-5 s, skin 1 mm;
// 500 untimed steps, then the timed steps. Prints particle-steps per second, the mean contacts
// per particle (2 x sphere-sphere contacts / N) and the memory per sphere.
// N beyond the shared states, a multiple of 50,000 (the linear-cost check at 10^6), is the
// 50,000 state laid side by side (20 copies, 4 x 5, for 10^6) and then settled by this solver
// (the copies lose the inner walls' friction, so the bed first sinks a little): local damping
// 0.7 until the unbalanced force ratio is below 0.1 (the shared 50,000 state shows 0.15 to 0.06
// over its first 2,000 steps here; the 10^6 bed got there after 15,000 steps) or for at most
// 20,000 steps (0.26 s), then the case's own physics (no local damping) for 2,000 steps. The
// settled state is kept next to this program (settled_N.txt, the shared states' format, about an
// hour to make at 10^6 on two threads here) and reused; 300 timed steps.
// Usage: bench_solver [--threads T] [--repeat R] N [N ...]   (default 2000 10000 50000)
#include "rss.hpp"
#include "interlock/solver/engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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

// The start state, laid tx x ty times side by side (the columns' walls between the copies
// removed: spheres that touched them now touch their neighbours' at zero overlap).
Engine setup(const std::string& path, int tx = 1, int ty = 1) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  double L0 = 0, H = 0, Ly0 = 0;
  if (std::sscanf(first.c_str(), "# L=%lf H=%lf Ly=%lf", &L0, &H, &Ly0) < 3)
    Ly0 = L0; // the shared states' square column
  Engine e;
  double x, y, z, r;
  std::vector<V4> one;
  while (in >> x >> y >> z >> r)
    one.push_back({x, y, z, r});
  for (int a = 0; a < tx; ++a)
    for (int b = 0; b < ty; ++b)
      for (const auto& q : one) {
        const double m = 2650.0 * 4.0 / 3.0 * 3.14159265358979323846 * q.w * q.w * q.w;
        e.p.add({q.x + a * L0, q.y + b * Ly0, q.z, 0}, q.w, m, 0, -1);
      }
  const double Lx = tx * L0, Ly = ty * Ly0;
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
  wall("x1", {Lx, 0, 0, 0}, {-1, 0, 0, 0});
  wall("y0", {0, 0, 0, 0}, {0, 1, 0, 0});
  wall("y1", {0, Ly, 0, 0}, {0, -1, 0, 0});
  return e;
}

void write_state(const Engine& e, double L0x, double L0y, const std::string& path) {
  double H = 0;
  for (size_t i = 0; i < e.p.size(); ++i)
    H = std::max(H, e.p.pos[i].z + e.p.pos[i].w);
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp);
    char line[128];
    std::snprintf(line, sizeof line, "# L=%.9g H=%.9g Ly=%.9g\n", L0x, H, L0y);
    out << line;
    for (size_t i = 0; i < e.p.size(); ++i) {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g %.9g\n", e.p.pos[i].x, e.p.pos[i].y, e.p.pos[i].z, e.p.pos[i].w);
      out << line;
    }
  }
  fs::rename(tmp, path);
}

// Settles the tiled state (see the header) and keeps it; returns its path.
std::string settled_state(const std::string& tile, int tx, int ty, int n, int threads, const fs::path& dir) {
  const auto path = (dir / ("settled_" + std::to_string(n) + ".txt")).string();
  if (fs::exists(path))
    return path;
  Engine e = setup(tile, tx, ty);
  e.threads = threads;
  e.alpha = 0.7;
  const auto t0 = std::chrono::steady_clock::now();
  long s = 0;
  double ubf = 1;
  for (; s < 20000 && ubf > 0.1; ++s) {
    e.step();
    if ((s + 1) % 1000 == 0) {
      ubf = e.unbalanced_force_ratio();
      std::fprintf(stderr, "bench_solver: settling N=%d: step %ld, t=%.3f s, unbalanced force ratio %.2e, KE %.3e J, contacts/particle %.3f, %.0f s\n",
                   n, s + 1, e.time, ubf, e.kinetic_energy(), 2.0 * e.sphere_contacts() / e.p.size(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  e.alpha = 0;
  for (int k = 0; k < 2000; ++k)
    e.step();
  std::printf("bench_solver: N=%d settled by %ld damped + 2000 undamped steps: unbalanced force ratio %.2e, KE %.3e J, contacts/particle %.3f -> %s\n",
              n, s, e.unbalanced_force_ratio(), e.kinetic_energy(), 2.0 * e.sphere_contacts() / e.p.size(), path.c_str());
  std::ifstream in(tile);
  std::string first;
  std::getline(in, first);
  double L0 = 0;
  std::sscanf(first.c_str(), "# L=%lf", &L0);
  write_state(e, tx * L0, ty * L0, path);
  return path;
}

// A hash of every sphere's position and velocity bits in id order: equal hashes mean the same
// numbers (a change of the kernels must not change them at the same thread count).
unsigned long long state_hash(const Engine& e) {
  std::vector<int> by_id(e.p.size());
  for (size_t i = 0; i < e.p.size(); ++i)
    by_id[e.p.id[i]] = static_cast<int>(i);
  unsigned long long h = 1469598103934665603ull;
  for (int i : by_id)
    for (const double* v : {&e.p.pos[i].x, &e.p.vel[i].x})
      for (int c = 0; c < 3; ++c) {
        unsigned long long b;
        std::memcpy(&b, v + c, sizeof b);
        h = (h ^ b) * 1099511628211ull;
      }
  return h;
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
    // N beyond the shared states (the linear-cost check at 10^6): copies of the 50,000 one.
    int tx = 1, ty = 1;
    std::string path = find_start(n);
    if (path.empty() && n > 50000 && n % 50000 == 0) {
      const int c = n / 50000;
      tx = static_cast<int>(std::sqrt(static_cast<double>(c)));
      while (c % tx != 0)
        --tx;
      ty = c / tx;
      const std::string tile = find_start(50000);
      if (!tile.empty())
        path = settled_state(tile, tx, ty, n, threads, fs::path(argv[0]).parent_path());
      tx = ty = 1;
    }
    if (path.empty()) {
      std::printf("bench_solver: N=%d: ../shared/bench/start_%d.txt absent: skipped\n", n, n);
      continue;
    }
    const long steps = std::getenv("BENCH_STEPS") ? std::atol(std::getenv("BENCH_STEPS")) : n <= 2000 ? 50000 : n <= 10000 ? 10000 : n <= 50000 ? 3000 : 300;
    std::vector<double> rates;
    double cpp = 0, kb = 0, epp = 0;
    long builds = 0;
    unsigned long long hash = 0;
    for (int r = 0; r < repeat; ++r) {
      const long before = rss_kb();
      Engine e = setup(path, tx, ty);
      e.threads = threads;
      for (int s = 0; s < 500; ++s)
        e.step();
      // (the first run's growth: later runs reuse the memory the earlier ones freed)
      kb = std::max(kb, static_cast<double>(rss_kb() - before) * 1024.0 / e.p.size());
      const int b0 = e.nl.builds;
      const auto t0 = std::chrono::steady_clock::now();
      for (long s = 0; s < steps; ++s)
        e.step();
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rates.push_back(static_cast<double>(e.p.size()) * steps / sec);
      cpp = 2.0 * e.sphere_contacts() / e.p.size();
      epp = static_cast<double>(e.nl.entries()) / e.p.size();
      builds = e.nl.builds - b0;
      hash = state_hash(e);
    }
    std::sort(rates.begin(), rates.end());
    if (path.find("settled_") != std::string::npos)
      std::printf("bench_solver: N=%d is start_50000 laid side by side and settled (%s)\n", n, path.c_str());
    std::printf("bench_solver: N=%d threads=%d steps=%ld: %.2f M particle-steps/s (median of %d; "
                "min %.2f max %.2f), contacts/particle %.3f, neighbour entries/particle %.2f, rebuilds %ld, memory %.0f B/sphere, state %016llx\n",
                n, threads, steps, rates[rates.size() / 2] / 1e6, repeat, rates.front() / 1e6,
                rates.back() / 1e6, cpp, epp, builds, kb, hash);
  }
  return 0;
}
