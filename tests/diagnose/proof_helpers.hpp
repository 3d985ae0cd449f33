#pragma once
// The proof of `postproc diagnose` on the rib tension test: the model grid, hidden truths drawn
// at random, "measured" curves from the generator (synth_measured, a different time resolution
// and output sampling than the workflow's model), one diagnosis each, and its verdict read back.
// Only these helpers and the tests' assertions see the truth.
#include "../unit/cli_helpers.hpp"
#include "proof_criteria.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/gridgen/generate.hpp"
#include "interlock/gridgen/grid_spec.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <future>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace proof {

// Seed 000's 65 mm grid, one aperture, one sphere across, every bond class linear; `extra`
// gridgen parameters on top (a hidden effect outside the library).
inline std::string rib_grid(const std::string& name, const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  interlock::ParamSet p;
  interlock::gridgen::declare_grid_params(p);
  interlock::gridgen::apply_preset(p, "seed000-biaxial65");
  p.set("apertures-md", "1", "t");
  p.set("apertures-cmd", "1", "t");
  p.set("across", "1", "t");
  for (const char* c : {"md", "cmd", "diag", "cross", "vertical", "junction"})
    for (const char* k : {"soft-l2", "soft-l3"})
      p.set(fmt::format("bond.{}.{}", c, k), "1", "t");
  for (const auto& [k, v] : extra)
    p.set(k, v, "t");
  const auto path = (cli_dir() / name).string();
  interlock::write_specimen(path, interlock::gridgen::generate(interlock::gridgen::grid_spec(p)));
  return path;
}

struct Truth {
  std::string effect;                       // "" : none
  std::vector<std::pair<std::string, double>> values; // effects.KEY = value (the switch first)
  double scale = 1;
};

// The generator's run settings: another time resolution and output sampling than the scene's.
inline const std::vector<std::string>& generator_run() {
  static const std::vector<std::string> r = {"run.density_scaling=3000", "run.dt_safety=0.35", "run.series_interval=0.2ms"};
  return r;
}

struct Case {
  std::string dir, measured, holdout, footprint;
  std::string error; // non-empty: the generator failed (checked on the test's thread)
};

// Measured (rate 1/s) and held-out (rate 2/s) curves of `truth` on `grid`, noise seed `seed`.
inline Case make_case(const std::string& tag, const Truth& t, const std::string& grid, unsigned long seed, bool holdout = true) {
  Case c;
  c.dir = (cli_dir() / tag).string();
  std::filesystem::create_directories(c.dir);
  c.measured = c.dir + "/rib_md.csv";
  c.holdout = holdout ? c.dir + "/rib_md_fast.csv" : "";
  c.footprint = c.dir + "/footprint.csv";
  std::string sets = fmt::format(" --set grid.g.file={} --set grid.g.bond_emod_scale={:.6g}", grid, t.scale);
  std::string ref = fmt::format(" --reference-set grid.g.file={} --reference-set grid.g.bond_emod_scale={:.6g}", grid, t.scale);
  for (const auto& r : generator_run())
    sets += " --set " + r, ref += " --reference-set " + r;
  for (const auto& [k, v] : t.values)
    sets += fmt::format(" --set effects.{}={:.6g}", k, v);
  const std::string base = std::string(SYNTH_EXE) + " --solver " + SOLVER_EXE + " --scene " + RIB_SCENE + sets;
  auto run = [&](const std::string& cmd) {
    if (c.error.empty() && std::system((cmd + " >/dev/null 2>&1").c_str()) != 0)
      c.error = "generator failed: " + cmd;
  };
  run(base + ref + fmt::format(" --noise-seed {} -o {} --footprint {}", seed, c.measured, c.footprint));
  if (holdout)
    run(base + fmt::format(" --condition protocol.strain_rate=2 --noise-seed {} -o {}", seed + 7919, c.holdout));
  return c;
}

// One diagnosis of a case with the model grid (one solver run at a time: the tests run two
// diagnoses side by side); returns verdict.csv as key -> value, with "error" set on failure.
// Thread-safe: no Catch2 assertions here.
inline std::map<std::string, std::string> diagnose(const Case& c, const std::string& model_grid, const std::string& out,
                                                   const std::string& extra = "") {
  if (!c.error.empty())
    return {{"error", c.error}};
  const std::string cmd = std::string(POSTPROC_EXE) + " diagnose --scene " + RIB_SCENE + " --set grid.g.file=" +
                          model_grid + " --measured " + c.measured + (c.holdout.empty() ? "" : " --holdout " + c.holdout) +
                          " --fit grid.g.bond_emod_scale=0.3:3:1 --solver " + SOLVER_EXE + " --jobs 1 --no-plots -q " + extra + " -o " +
                          out + " >" + out + ".log 2>&1";
  if (std::system(cmd.c_str()) != 0)
    return {{"error", "diagnose failed: " + cmd}};
  return read_kv(out + "/verdict.csv");
}

} // namespace proof
