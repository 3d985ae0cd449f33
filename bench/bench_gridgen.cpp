// Benchmark (not a test): generate and check a 1 m x 1 m two-layer 65 mm biaxial grid.
// Prints spheres, bonds and the median wall time of three runs. Target: under 2 s.
#include "interlock/gridgen/generate.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

using namespace interlock;
using namespace interlock::gridgen;

int main() {
  ParamSet p;
  declare_grid_params(p);
  p.set("type", "biaxial", "bench");
  p.set("aperture", "65", "bench");
  p.set("length", "1000", "bench");
  p.set("width", "1000", "bench");
  p.set("layers", "2", "bench");
  const GridSpec g = grid_spec(p);
  double times[3];
  size_t spheres = 0, bonds = 0;
  for (double& t : times) {
    const auto t0 = std::chrono::steady_clock::now();
    const Specimen s = generate(g);
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    spheres = s.spheres.size();
    bonds = s.bonds.size();
  }
  std::sort(times, times + 3);
  std::printf("bench_gridgen: 1 m x 1 m two-layer 65 mm biaxial (%d x %d apertures): %zu spheres, "
              "%zu bonds\n",
              g.n_md, g.n_cmd, spheres, bonds);
  std::printf("bench_gridgen: generate + checks, median of 3: %.3f s (min %.3f, max %.3f); "
              "target < 2 s: %s\n",
              times[1], times[0], times[2], times[1] < 2.0 ? "met" : "MISSED");
  return 0;
}
