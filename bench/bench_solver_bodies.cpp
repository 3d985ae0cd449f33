// Benchmark (not a test): the solver on what our users run. (1) 10,000 ten-sphere clumps
// settled under gravity in a box (the clump library written here, the scene through the same
// path as `solver`): an 0.8 m x 0.8 m box, placed in its bottom 0.2 m, settled for 0.5 s (untimed), then timed at rest
// in contact; (2) a 1 m x 1 m one-layer 65 mm biaxial grid from gridgen dropped on a
// floor (bond loop). Prints sphere-steps/s, body- or bond-steps/s and memory per sphere.
#include "interlock/core/clumps.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/gridgen/generate.hpp"
#include "interlock/solver/setup.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace interlock;
using namespace interlock::solver;
namespace fs = std::filesystem;

namespace {
double run_steps(Engine& e, long steps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s)
    e.step();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 1;
  std::setvbuf(stdout, nullptr, _IOLBF, 0); // each figure as soon as it is measured
  const fs::path dir = fs::temp_directory_path() / "interlock_bench_bodies";
  fs::create_directories(dir);
  // (1) Clumps: a compact 10-sphere template (2 mm spheres on a bent chain).
  ClumpLibrary lib;
  ClumpTemplate t;
  t.name = "ten";
  for (int k = 0; k < 10; ++k)
    t.spheres.push_back({0.0015 * (k - 4.5), 0.0012 * std::sin(k), 0.0008 * std::cos(1.7 * k), 0.002});
  t.volume = 10 * 4.0 / 3.0 * M_PI * 8e-9 * 0.6;
  t.principal_moments = {t.volume * 2e-6, t.volume * 6e-6, t.volume * 7e-6};
  lib.templates = {t};
  lib.provenance = Provenance{"bench", "0", "bench", ""};
  write_clumps((dir / "ten.h5").string(), lib);
  const std::string scene = "[run]\nduration = \"1 s\"\nlocal_damping = 0.7\n[material.agg]\ndensity = 2650\n"
                            "[contact.default]\nemod = \"50 MPa\"\nmu = 0.5\n"
                            "[clumps.bed]\nfile = \"" + (dir / "ten.h5").string() + "\"\ncount = 10000\n"
                            "region_lo = [0, 0, 0]\nregion_hi = [0.8, 0.8, 0.2]\nseed = 2\n"
                            "[wall.floor]\nmaterial = \"agg\"\n[wall.x0]\nnormal = [1, 0, 0]\nmaterial = \"agg\"\n"
                            "[wall.x1]\npoint = [0.8, 0, 0]\nnormal = [-1, 0, 0]\nmaterial = \"agg\"\n"
                            "[wall.y0]\nnormal = [0, 1, 0]\nmaterial = \"agg\"\n"
                            "[wall.y1]\npoint = [0, 0.8, 0]\nnormal = [0, -1, 0]\nmaterial = \"agg\"\n";
  Setup st = build_setup(parse_scene(scene, "bench clumps"));
  st.engine.threads = threads;
  const long settle = static_cast<long>(0.5 / st.engine.dt);
  std::printf("bench_solver_bodies: settling %zu clumps (%zu spheres) for 0.5 s: %ld steps of %.3g s\n",
              st.engine.clumps.size(), st.engine.p.size(), settle, st.engine.dt);
  const double settle_sec = run_steps(st.engine, settle); // fall into contact and come to rest
  const auto walls_touching = [&] {
    size_t c = 0;
    for (const auto& w : st.engine.walls)
      for (const auto& h : w.fs)
        c += h.w != 0;
    return c;
  };
  std::printf("bench_solver_bodies: clumps settled for 0.5 s (%ld steps, %.0f s): unbalanced force ratio %.3g, "
              "%.2f sphere-sphere contacts per clump, %zu wall contacts\n",
              settle, settle_sec, st.engine.unbalanced_force_ratio(),
              static_cast<double>(st.engine.sphere_contacts()) * 2 / st.engine.clumps.size(), walls_touching());
  const long steps = 2000;
  const double sec = run_steps(st.engine, steps);
  std::printf("bench_solver_bodies: 10,000 ten-sphere clumps at rest, threads %d: %.2f M sphere-steps/s, "
              "%.2f M clump-steps/s, %zu contacts (dt %.3g s)\n",
              threads, st.engine.p.size() * steps / sec / 1e6, st.engine.clumps.size() * steps / sec / 1e6,
              st.engine.sphere_contacts(), st.engine.dt);
  // (2) A bonded grid on a floor.
  ParamSet p;
  gridgen::declare_grid_params(p);
  p.set("length", "1000", "bench");
  p.set("width", "1000", "bench");
  const Specimen grid = gridgen::generate(gridgen::grid_spec(p));
  write_specimen((dir / "grid.h5").string(), grid);
  const std::string gscene = "[run]\nduration = \"1 s\"\nlocal_damping = 0.7\n[material.grid]\ndensity = 972\n"
                             "[contact.default]\nemod = \"3.52e4 MPa\"\nmu = 0.44\n"
                             "[grid.g]\nfile = \"" + (dir / "grid.h5").string() + "\"\noffset = [0, 0, 0.01]\n"
                             "[wall.floor]\nmaterial = \"grid\"\n";
  Setup gs = build_setup(parse_scene(gscene, "bench grid"));
  gs.engine.threads = threads;
  run_steps(gs.engine, 200);
  const long gsteps = 1000;
  const double gsec = run_steps(gs.engine, gsteps);
  std::printf("bench_solver_bodies: 1 m x 1 m 65 mm biaxial grid (%zu spheres, %zu bonds), threads %d: "
              "%.2f M sphere-steps/s, %.2f M bond-steps/s (dt %.3g s)\n",
              gs.engine.p.size(), gs.engine.bonds.size(), threads,
              gs.engine.p.size() * gsteps / gsec / 1e6, gs.engine.bonds.size() * gsteps / gsec / 1e6, gs.engine.dt);
  fs::remove_all(dir);
  return 0;
}
