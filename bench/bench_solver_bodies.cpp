// Benchmark (not a test): the solver on what our users run. (1) 10,000 ten-sphere clumps
// settled under gravity in a 0.15 m x 0.15 m column (the clump library written here, the scene
// through the same path as `solver`) until at rest (untimed), then timed at rest in contact; (2) a 1 m x 1 m one-layer 65 mm biaxial grid from gridgen dropped on a
// floor (bond loop). Prints sphere-steps/s, body- or bond-steps/s and memory per sphere.
// Usage: bench_solver_bodies [threads] [clumps|grid]   (default: 1 thread, both cases)
#include "rss.hpp"
#include "interlock/core/clumps.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/gridgen/generate.hpp"
#include "interlock/solver/checkpoint.hpp"
#include "interlock/solver/setup.hpp"

#include <algorithm>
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
  const std::string only = argc > 2 ? argv[2] : ""; // "clumps" or "grid": that case alone
  std::setvbuf(stdout, nullptr, _IOLBF, 0); // each figure as soon as it is measured
  const fs::path dir = fs::temp_directory_path() / "interlock_bench_bodies";
  fs::create_directories(dir);
  if (only != "grid") {
    // (1) Clumps: a compact 10-sphere template (2 mm spheres on a bent chain).
    ClumpLibrary lib;
    ClumpTemplate t;
    t.name = "ten";
    for (int k = 0; k < 10; ++k)
      t.spheres.push_back({0.0015 * (k - 4.5), 0.0012 * std::sin(k), 0.0008 * std::cos(1.7 * k), 0.002});
    t.volume = 10 * 4.0 / 3.0 * M_PI * 8e-9 * 0.6;
    t.principal_moments = {t.volume * 2.5e-6, t.volume * 2.0e-5, t.volume * 2.1e-5}; // m (0.4 r^2 + offsets^2)
    lib.templates = {t};
    lib.provenance = Provenance{"bench", "0", "bench", ""};
    write_clumps((dir / "ten.h5").string(), lib);
    // A 0.15 m x 0.15 m column (the clumps are ~17 mm long: a bed ~0.15 m deep); clumps placed
    // interlocked in its bottom 0.8 m.
    const std::string scene = "[run]\nduration = \"1 s\"\nlocal_damping = 0.7\n[material.agg]\ndensity = 2650\n"
                              "[contact.default]\nemod = \"50 MPa\"\nmu = 0.5\n"
                              "[clumps.bed]\nfile = \"" + (dir / "ten.h5").string() + "\"\ncount = 10000\n"
                              "region_lo = [0, 0, 0]\nregion_hi = [0.15, 0.15, 0.8]\nseed = 2\n"
                              "[wall.floor]\nmaterial = \"agg\"\n[wall.x0]\nnormal = [1, 0, 0]\nmaterial = \"agg\"\n"
                              "[wall.x1]\npoint = [0.15, 0, 0]\nnormal = [-1, 0, 0]\nmaterial = \"agg\"\n"
                              "[wall.y0]\nnormal = [0, 1, 0]\nmaterial = \"agg\"\n"
                              "[wall.y1]\npoint = [0, 0.15, 0]\nnormal = [0, -1, 0]\nmaterial = \"agg\"\n";
    const long rss0 = rss_kb();
    Setup st = build_setup(parse_scene(scene, "bench clumps"));
    Engine& e = st.engine;
    e.threads = threads;
    const auto walls_touching = [&] {
      size_t c = 0;
      for (const auto& w : e.walls)
        for (const auto& h : w.fs)
          c += h.w != 0;
      return c;
    };
    const auto top = [&] {
      double z = 0;
      for (size_t i = 0; i < e.p.size(); ++i)
        z = std::max(z, e.p.pos[i].z + e.p.pos[i].w);
      return z;
    };
    // Settle (untimed for the figure) until the unbalanced force ratio is below the specimen
    // preparation's 0.05 after the fall (0.4 s), at most 3 s, with progress every 2,000 steps;
    // the settled state is kept next to this program (settled_clumps.ckpt) and reused.
    const double ubf_rest = 0.05, t_fall = 0.4, t_max = 3;
    const std::string cache = (fs::path(argv[0]).parent_path() / "settled_clumps.ckpt").string();
    RunProgress rp;
    if (fs::exists(cache)) {
      load_checkpoint(cache, e, rp, scene);
      e.after_load();
      e.threads = threads; // the checkpoint carries the settling run's
      std::printf("bench_solver_bodies: settled clumps read from %s (t = %.3f s)\n", cache.c_str(), e.time);
    } else {
      std::printf("bench_solver_bodies: settling %zu clumps (%zu spheres) in a 0.15 x 0.15 m column, dt %.3g s, "
                  "until ubf < %g (after %.1f s, at most %.0f s)\n",
                  e.clumps.size(), e.p.size(), e.dt, ubf_rest, t_fall, t_max);
      const auto s0 = std::chrono::steady_clock::now();
      while (e.time < t_max) {
        const int b = e.nl.builds;
        const double sec = run_steps(e, 2000);
        const double ubf = e.unbalanced_force_ratio();
        std::printf("  t %.3f s: %.0f steps/s, %d rebuilds, ubf %.3g, %.2f contacts per clump, top %.3f m\n",
                    e.time, 2000 / sec, e.nl.builds - b, ubf,
                    static_cast<double>(e.sphere_contacts()) * 2 / e.clumps.size(), top());
        if (e.time > t_fall && ubf < ubf_rest)
          break;
      }
      std::printf("bench_solver_bodies: settled in %ld steps (%d rebuilds, %.0f s)\n", e.steps, e.nl.builds,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count());
      save_checkpoint(cache, e, rp, scene);
    }
    std::printf("bench_solver_bodies: at t = %.3f s: ubf %.3g, %.2f sphere-sphere contacts per clump, "
                "%zu wall contacts, bed top %.3f m (%.0f kg/m3 over the footprint)\n",
                e.time, e.unbalanced_force_ratio(), static_cast<double>(e.sphere_contacts()) * 2 / e.clumps.size(),
                walls_touching(), top(), e.clumps.size() * e.clumps[0].mass / (0.15 * 0.15 * top()));
    const long steps = 2000;
    const int b = e.nl.builds;
    const double sec = run_steps(e, steps);
    std::printf("bench_solver_bodies: 10,000 ten-sphere clumps at rest, threads %d: %.2f M sphere-steps/s, "
                "%.2f M clump-steps/s, %zu contacts, %d rebuilds (dt %.3g s), memory %.0f B/sphere\n",
                threads, e.p.size() * steps / sec / 1e6, e.clumps.size() * steps / sec / 1e6,
                e.sphere_contacts(), e.nl.builds - b, e.dt, (rss_kb() - rss0) * 1024.0 / e.p.size());
  }
  if (only == "clumps")
    return 0;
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
  const long grss0 = rss_kb();
  Setup gs = build_setup(parse_scene(gscene, "bench grid"));
  gs.engine.threads = threads;
  run_steps(gs.engine, 200);
  const long gsteps = 1000;
  const double gsec = run_steps(gs.engine, gsteps);
  std::printf("bench_solver_bodies: 1 m x 1 m 65 mm biaxial grid (%zu spheres, %zu bonds), threads %d: "
              "%.2f M sphere-steps/s, %.2f M bond-steps/s (dt %.3g s), memory %.0f B/sphere\n",
              gs.engine.p.size(), gs.engine.bond_count(), threads,
              gs.engine.p.size() * gsteps / gsec / 1e6, gs.engine.bond_count() * gsteps / gsec / 1e6, gs.engine.dt,
              (rss_kb() - grss0) * 1024.0 / gs.engine.p.size());
  fs::remove_all(dir);
  return 0;
}
