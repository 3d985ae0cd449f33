#pragma once
// Inputs of the protocol tests, made in the test's folder: a preset grid at a size, a library of
// one ball template.
#include "../unit/cli_helpers.hpp"
#include "interlock/core/clumps.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/gridgen/generate.hpp"
#include "interlock/gridgen/grid_spec.hpp"
#include "run_helpers.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

// The [run], [material] and [contact] sections the granular protocol tests share: aggregate,
// grid (mass-scaled), walls and membrane; rigid frictionless walls; `agg_grid_emod` between
// aggregate and grid.
inline std::string granular_head(const std::string& agg_grid_emod) {
  return "[run]\nlocal_damping = 0.7\ndensity_scaling = 100\nseries_interval = \"5 ms\"\nthreads = 1\n"
         "[material.agg]\ndensity = 2650\n[material.grid]\ndensity = 972\nmass_scaling = 2e4\n"
         "[material.wall]\ndensity = 7800\n[material.membrane]\ndensity = 7800\n"
         "[contact.agg]\nbetween = \"agg agg\"\nemod = \"2e3 MPa\"\nmu = 0.55\n"
         "[contact.agg-grid]\nbetween = \"agg grid\"\nemod = \"" + agg_grid_emod + "\"\nmu = 0.44\n"
         "[contact.grid]\nbetween = \"grid grid\"\nemod = \"3.52e4 MPa\"\nmu = 0.44\n"
         "[contact.default]\nemod = \"2e3 MPa\"\nmu = 0\n";
}

inline Run solver(const std::string& args) { return run_tool(SOLVER_EXE, args); }

// `args` (a scene and options) run to `out` killed as by a signal after `steps` steps, then
// resumed from its checkpoint: the resumed run's result, its stderr in the INFO.
inline Run killed_and_resumed(const std::string& args, const std::string& out, long steps) {
  CHECK(solver(args + " -o " + out + " --stop-after " + std::to_string(steps)).code == 3);
  REQUIRE(std::filesystem::exists(out + ".checkpoint"));
  return solver(args + " -o " + out + " --resume");
}

// gridgen's `preset` with apertures MD x CMD and further parameters, written to `name`.
inline std::string preset_grid(const std::string& preset, const std::string& name, const std::string& apertures_md, const std::string& apertures_cmd,
                         const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  interlock::ParamSet p;
  interlock::gridgen::declare_grid_params(p);
  interlock::gridgen::apply_preset(p, preset);
  p.set("apertures-md", apertures_md, "t");
  p.set("apertures-cmd", apertures_cmd, "t");
  for (const auto& [k, v] : extra)
    p.set(k, v, "t");
  const auto path = (cli_dir() / name).string();
  interlock::write_specimen(path, interlock::gridgen::generate(interlock::gridgen::grid_spec(p)));
  return path;
}

// A library of one template: a ball of 10 mm radius (V_S and the principal moments of the ball).
// With `clump_ratio` > 0 its fidelity record says the clump fills that fraction of the body
// (as a clump of inscribed spheres fills less than its polyhedron).
inline std::string ball_library(double clump_ratio = 0) {
  interlock::ClumpLibrary lib;
  interlock::ClumpTemplate t;
  t.name = "ball";
  const double r = 0.01, V = 4.0 / 3.0 * M_PI * r * r * r;
  t.spheres = {{0, 0, 0, r}};
  t.volume = V;
  t.principal_moments = {0.4 * r * r * V, 0.4 * r * r * V, 0.4 * r * r * V};
  t.principal_axes = {interlock::Vec3{1, 0, 0}, interlock::Vec3{0, 1, 0}, interlock::Vec3{0, 0, 1}};
  t.method = "greedy";
  if (clump_ratio > 0) {
    t.fidelity.mesh_volume = V;
    t.fidelity.clump_volume = clump_ratio * V;
    t.fidelity.ev = 1 - clump_ratio;
  }
  lib.templates.push_back(t);
  lib.provenance.tool = "test";
  const auto path = (cli_dir() / (clump_ratio > 0 ? "balls_ratio.h5" : "balls.h5")).string();
  interlock::write_clumps(path, lib);
  return path;
}


// Mass kept: every clump the run placed (its report's lower/upper.clumps) is still there, each
// member sphere inside x in (x0, x1), |y| < hy, z in (0, z1) in the last frame.
inline void check_clumps_inside(const std::string& out, double x0, double x1, double hy, double z1) {
  const double clumps = report_value(out, "lower.clumps [-]") + report_value(out, "upper.clumps [-]");
  const auto pos = last_positions(out);
  const auto f5 = interlock::H5File::open(out);
  const auto body = f5.read_i32(last_frame(f5) + "/spheres/body");
  int inside = 0, members = 0;
  for (size_t i = 0; i < body.size(); ++i) {
    if (body[i] < 0)
      continue;
    ++members;
    inside += pos[3 * i] > x0 && pos[3 * i] < x1 && std::abs(pos[3 * i + 1]) < hy && pos[3 * i + 2] > 0 &&
              pos[3 * i + 2] < z1;
  }
  CHECK(members == static_cast<int>(clumps)); // the ball library: one member per clump
  CHECK(inside == members);
}

// The reduced direct shear of the protocol tests: a 100 mm box of balls at 25 kPa, 2 mm of shear.
// At 1300 kg/m3 the plate reaches the normal stress within its stage (23-24.5 kPa in three
// packings); at 1250 the loose specimen was still creeping towards it (22.2-22.4 kPa, 10 %
// tolerance), so rounding-level changes tipped the check.
inline std::string shear_scene(const std::string& name, const std::string& grid, const std::string& lib,
                        const std::string& extra = "") {
  const auto path = cli_dir() / name;
  std::ofstream(path) << granular_head("6e2 MPa") << R"([grid.g]
file = ")" << grid << R"("
[protocol]
test = "direct-shear"
library = ")" << lib << R"("
upper_length = "100 mm"
lower_length = "120 mm"
width = "100 mm"
upper_height = "50 mm"
lower_height = "50 mm"
d50 = "20 mm"
cu = 1.3
dry_density = 1250
porosity0 = 0.5
deposit_time = "0.12 s"
settle_time = "0.2 s"
ubf = 0.3
servo_gain = 4e-6
compact_speed = 0.5
prep_mu_factor = 0.1
normal_stress = "25 kPa"
stress_tolerance = 0.1
shear_rate = "10 mm/s"
ramp = "0.3 mm"
shear_distance = "2 mm"
)" << extra;
  return path.string();
}
