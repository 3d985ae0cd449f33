// The laboratory protocols from the solver's command line, reduced to seconds: rib tension
// against the softening table and the rate check, a small pullout with every stage, and the
// protocol keys' validation.
#include "../unit/cli_helpers.hpp"
#include "protocol_helpers.hpp"
#include "run_helpers.hpp"
#include "interlock/solver/setup.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string rib_scene(const std::string& name, const std::string& grid, const std::string& protocol_extra) {
  const auto path = cli_dir() / name;
  std::ofstream(path) << "[run]\nlocal_damping = 0.7\ndensity_scaling = 1e3\nseries_interval = \"0.2 ms\"\n"
                      << "[material.grid]\ndensity = 972\n[contact.default]\nemod = \"3.52e4 MPa\"\nmu = 0.44\n"
                      << "[grid.g]\nfile = \"" << grid << "\"\n"
                      << "[protocol]\ntest = \"rib-tension\"\ndirection = \"MD\"\ncut_width = \"20 mm\"\n"
                      << "strain_rate = 2\nmax_strain = 0.08\n"
                      << protocol_extra;
  return path.string();
}

// Force per rib at `strain`, interpolated on the logged curve.
double force_at(const std::string& run, double strain) {
  const auto e = column(run, "tension.strain [-]"), f = column(run, "tension.force_per_rib [N]");
  for (size_t k = 1; k < e.size(); ++k)
    if (e[k - 1] <= strain && e[k] >= strain && e[k] > e[k - 1])
      return f[k - 1] + (f[k] - f[k - 1]) * (strain - e[k - 1]) / (e[k] - e[k - 1]);
  FAIL("strain " << strain << " not reached");
  return 0;
}

} // namespace

TEST_CASE("rib tension: the softening table shows in the rib curve, and the rate does not", "[verification][protocol]") {
  const auto soft = preset_grid("seed000-biaxial65", "rib_soft.h5", "3", "1");
  const auto lin = preset_grid("seed000-biaxial65", "rib_lin.h5", "3", "1",
                                {{"bond.md.soft-l2", "1"}, {"bond.md.soft-l3", "1"}, {"bond.junction.soft-l2", "1"},
                                 {"bond.junction.soft-l3", "1"}, {"bond.cross.soft-l2", "1"}, {"bond.cross.soft-l3", "1"}});
  const auto a = (cli_dir() / "rib_soft_run.h5").string(), b = (cli_dir() / "rib_lin_run.h5").string(),
             c = (cli_dir() / "rib_half_run.h5").string();
  Run r = solver(rib_scene("rib_soft.toml", soft, "") + " -q -o " + a);
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(solver(rib_scene("rib_lin.toml", lin, "") + " -q -o " + b).code == 0);
  REQUIRE(solver(rib_scene("rib_half.toml", soft, "") + " -q -o " + c + " --set protocol.strain_rate=1").code == 0);

  CHECK(report_value(a, "tension.ribs [-]") == 1);
  // Gauge: a 3-aperture specimen (195 mm of junction pitch plus the junction width) minus the grips.
  CHECK(report_value(a, "tension.gauge_length [m]") == Approx(0.2 - 0.02).margin(0.01));
  // Tangent stiffness beyond 5 % against below 2 %: the table's lambda3/lambda1 = 0.7 lowers it;
  // with lambda = 1 throughout the curve stays straight.
  auto ratio = [](const std::string& run) {
    const double k1 = (force_at(run, 0.015) - force_at(run, 0.005)) / 0.01;
    const double k3 = (force_at(run, 0.075) - force_at(run, 0.060)) / 0.015;
    return k3 / k1;
  };
  const double rs = ratio(a), rl = ratio(b);
  INFO("stiffness ratio softened " << rs << ", linear " << rl);
  CHECK(rs > 0.6);
  CHECK(rs < 0.9);
  CHECK(rl == Approx(1).epsilon(0.05));
  CHECK(force_at(a, 0.07) < force_at(b, 0.07));
  // Quasi-static: half the strain rate moves the force at 7 % strain by less than 3 %.
  CHECK(force_at(c, 0.07) == Approx(force_at(a, 0.07)).epsilon(0.03));
  // J2% is the secant at 2 %, per metre of width (one rib per 65 mm pitch).
  CHECK(report_value(a, "tension.J2% [N/m]") == Approx(force_at(a, 0.02) / 0.065 / 0.02).epsilon(0.03));
  CHECK(report_value(a, "tension.peak_force_per_rib [N]") > 0);
}

TEST_CASE("a protocol run killed mid-stage resumes bit-identical", "[verification][protocol]") {
  const auto grid = preset_grid("seed000-biaxial65", "rib_resume.h5", "3", "1");
  const std::string extra = "";
  const auto sc = rib_scene("rib_resume.toml", grid, extra);
  const std::string opts = " -q --set protocol.max_strain=0.02 --set run.checkpoint_interval=2ms";
  const auto full = (cli_dir() / "rib_full.h5").string(), cut = (cli_dir() / "rib_cut.h5").string();
  REQUIRE(solver(sc + opts + " -o " + full).code == 0);
  const Run r = killed_and_resumed(sc + opts, cut, 6000);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(last_positions(cut) == last_positions(full));
  CHECK(column(cut, "tension.force [N]") == column(full, "tension.force [N]"));
  CHECK(report_value(cut, "tension.peak_force_per_rib [N]") == report_value(full, "tension.peak_force_per_rib [N]"));
}

TEST_CASE("protocol keys are validated: one line naming the key", "[protocol][errors]") {
  const auto grid = preset_grid("seed000-biaxial65", "rib_bad.h5", "2", "1");
  const auto out = (cli_dir() / "bad_protocol.h5").string();
  struct Case {
    std::string extra, set, expect;
  };
  const Case cases[] = {
      {"direction = \"XMD\"\n", "", "direction"},
      {"cut_width = \"-3 mm\"\n", "", "cut_width"},
      {"grip_length = \"200 mm\"\n", "", "grip_length"},
      {"colour = 3\n", "", "colour"},
      {"", " --set protocol.nokey=1", "nokey"},
      {"", " --set protocol.strain_rate=NaN", "strain_rate"},
      {"", " --set protocol.strain_rate=2mm/s", "velocity"}, // a rate, not a speed
  };
  for (const auto& c : cases) {
    INFO(c.expect);
    const Run r = solver(rib_scene("bad_" + c.expect + ".toml", grid, c.extra) + " -q -o " + out + c.set);
    CHECK(r.code != 0);
    CHECK_THAT(r.err, Contains(c.expect));
    CHECK_FALSE(fs::exists(out));
  }
  const auto unknown = cli_dir() / "unknown_test.toml";
  std::ofstream(unknown) << "[material.grid]\n[contact.default]\n[protocol]\ntest = \"bend\"\n";
  const Run u = solver(unknown.string() + " -q -o " + out);
  CHECK(u.code != 0);
  CHECK_THAT(u.err, Contains("bend"));
  CHECK_THAT(u.err, Contains("rib-tension"));
}

namespace {

std::string pullout_scene(const std::string& name, const std::string& grid, const std::string& lib,
                          const std::string& extra = "") {
  const auto path = cli_dir() / name;
  std::ofstream(path) << granular_head("1.5e3 MPa") << R"([grid.g]
file = ")" << grid << R"("
[protocol]
test = "pullout"
library = ")" << lib << R"("
length = "120 mm"
width = "150 mm"
height = "100 mm"
d50 = "20 mm"
cu = 1.3
dry_density = 1250
porosity0 = 0.5
deposit_time = "0.25 s"
settle_time = "0.1 s"
compact_speed = 0.5
prep_mu_factor = 0.1
normal_stress = "25 kPa"
stress_tolerance = 0.03
pull_rate = "20 mm/s"
ramp = "0.3 mm"
pull_distance = "1 mm"
pull_mass_scaling = 2e3
)" << extra;
  return path.string();
}

// The times of the first and the last logged row of stage `index`.
std::pair<double, double> stage_span(const std::string& run, int index) {
  const auto stage = column(run, "stage [-]"), t = column(run, "time [s]");
  double t0 = -1, t1 = -1;
  for (size_t k = 0; k < stage.size(); ++k)
    if (stage[k] == index) {
      t0 = t0 < 0 ? t[k] : t0;
      t1 = t[k];
    }
  return {t0, t1};
}

// A reduced pullout under a dead-weight plate, its files named after `name`: one aperture by two
// of the seed 000 grid, a 0.3 mm pull, `extra` [protocol] lines and `sets` on the command line.
std::pair<Run, std::string> dead_weight_pullout(const std::string& name, const std::string& extra, const std::string& sets) {
  const auto grid = preset_grid("seed000-biaxial65", name + "_grid.h5", "1", "2", {{"clamp-length", "30"}, {"trim-transverse", "back"}});
  const auto out = (cli_dir() / (name + ".h5")).string();
  const Run r = solver(pullout_scene(name + ".toml", grid, ball_library(), "plate = \"weight\"\n" + extra) + " -q -o " + out +
                       " --set protocol.pull_distance=0.3mm " + sets);
  return {r, out};
}

} // namespace

TEST_CASE("a preparation that cannot reach its density ends in one line and leaves no partial file", "[protocol][errors]") {
  const auto grid = preset_grid("seed000-biaxial65", "pull_grid_dense.h5", "1", "2", {{"clamp-length", "30"}, {"trim-transverse", "back"}});
  const auto lib = ball_library();
  const auto out = (cli_dir() / "pull_dense.h5").string();
  const auto vtk = cli_dir() / "pull_dense_vtk";
  fs::remove_all(vtk);
  const Run r = solver(pullout_scene("pull_dense.toml", grid, lib) + " -q -o " + out + " --vtk " + vtk.string() +
                       " --set protocol.dry_density=2400");
  INFO(r.err);
  CHECK(r.code != 0);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("dry_density") && Contains("2400") && Contains("could not be compacted"));
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(out + ".partial"));
  CHECK_FALSE(fs::exists(out + ".checkpoint"));
  CHECK_FALSE(fs::exists(vtk)); // its first frames were written, then removed with the folder
}

TEST_CASE("prep_mu_factor scales the aggregate's rolling resistance with its sliding friction while the layers are made",
          "[protocol]") {
  // The pullout's preparation with rolling resistance between the clumps: the deposition takes
  // both coefficients down to prep_mu_factor of their own, the walls' removal brings both back.
  const auto grid = preset_grid("seed000-biaxial65", "pull_grid_roll.h5", "1", "2", {{"clamp-length", "30"}, {"trim-transverse", "back"}});
  std::string text;
  {
    std::ifstream in(pullout_scene("pull_roll.toml", grid, ball_library()));
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::string mu = "mu = 0.55\n";
  REQUIRE(text.find(mu) != std::string::npos);
  text.replace(text.find(mu), mu.size(), mu + "rolling = \"elastic_plastic\"\nmu_r = 0.3\n");
  using namespace interlock::solver;
  Setup s = build_setup(parse_scene(text, "pull_roll.toml"));
  const int am = s.material_id("agg", "test");
  auto stage = [&](const std::string& name) -> Stage& {
    for (auto& st : s.stages)
      if (st.name == name)
        return st;
    FAIL("no stage " << name);
    return s.stages.front();
  };
  CHECK(s.engine.table.get(am, am).mu_r == Approx(0.3));
  stage("lower.deposit").enter(s);
  CHECK(s.engine.table.get(am, am).mu == Approx(0.055));
  CHECK(s.engine.table.get(am, am).mu_r == Approx(0.03));
  CHECK(s.engine.table.get(am, am).rolling == 1);
  stage("walls.removed").enter(s);
  CHECK(s.engine.table.get(am, am).mu == Approx(0.55));
  CHECK(s.engine.table.get(am, am).mu_r == Approx(0.3));
}

TEST_CASE("a compaction plate still on its way at the stage's time goes on down to its level", "[protocol]") {
  // At 0.02 m/s the lid needs more than deposit_time + settle_time (0.35 s) to come down from
  // the loose pour to its level: before the extension this preparation stopped at 1134 kg/m3,
  // 51.7 mm, and ended in an error. The run ends after the lower layer (a saved state).
  const auto grid = preset_grid("seed000-biaxial65", "pull_grid_slow.h5", "1", "2", {{"clamp-length", "30"}, {"trim-transverse", "back"}});
  const auto lib = ball_library();
  const auto out = (cli_dir() / "pull_slow.h5").string(), state = (cli_dir() / "pull_slow.state").string();
  const Run r = solver(pullout_scene("pull_slow.toml", grid, lib) + " -q -o " + out + " --set protocol.compact_speed=0.02" +
                       " --set run.save_state=" + state + " --set run.save_state_after=lower.compact");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(report_value(out, "lower.compact.target_reached [-]") == 1);
  CHECK(report_value(out, "lower.compact.dry_density [kg/m3]") == Approx(1250).epsilon(0.01));
  // It took longer than the stage's own time (0.35 s at the real density, x10 with the density
  // scaling of 100), and no longer than it needed: the lid stops at its level.
  const auto [t0, t1] = stage_span(out, 1);
  CHECK(t1 - t0 > 3.5);
  CHECK(t1 - t0 < 10);
}

TEST_CASE("pullout, reduced: every stage runs, the servo holds, mass is kept, the grid resists", "[verification][protocol]") {
  const auto grid = preset_grid("seed000-biaxial65", "pull_grid.h5", "1", "2", {{"clamp-length", "30"}, {"trim-transverse", "back"}});
  const auto lib = ball_library();
  const auto out = (cli_dir() / "pull.h5").string();
  const Run r = solver(pullout_scene("pull.toml", grid, lib) + " -q -o " + out);
  INFO(r.err);
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(out));
  CHECK_FALSE(fs::exists(out + ".partial"));
  // Every stage ran, in order, and ended with a row.
  const auto stage = column(out, "stage [-]");
  CHECK(stage.front() == 0);
  CHECK(stage.back() == 6);
  // Both halves were compacted to the target dry density (the lids reached their levels).
  CHECK(report_value(out, "lower.compact.target_reached [-]") == 1);
  CHECK(report_value(out, "upper.compact.target_reached [-]") == 1);
  // The servo brings the plate to the normal stress: within 10 % when the pull starts (this
  // reduced run's loading stage ends by its time, before the 3 % criterion is met).
  CHECK(report_value(out, "specimen.plate_stress [Pa]") == Approx(25e3).epsilon(0.1));
  // ... and says whether the stage met its 3 % (stress_tolerance) or ended off the target.
  const double off = std::abs(report_value(out, "specimen.plate_stress [Pa]") - 25e3) / 25e3;
  CHECK(report_value(out, "normal.load.target_reached [-]") == (off < 0.03 ? 1 : 0));
  const auto ps = column(out, "plate.stress [Pa]");
  CHECK(ps.back() == Approx(25e3).epsilon(0.25));
  // Forces finite; the grid pulls back on the clamp (positive) at the end of the pull.
  const auto f = column(out, "pullout.force [N]"), d = column(out, "pullout.displacement [m]");
  double mean = 0;
  int n = 0;
  for (size_t k = 0; k < f.size(); ++k) {
    CHECK(std::isfinite(f[k]));
    if (stage[k] == 6) {
      mean += f[k];
      ++n;
    }
  }
  REQUIRE(n > 3);
  CHECK(mean / n > 0);
  CHECK(d.back() == Approx(1e-3).epsilon(0.02));
  CHECK(report_value(out, "pullout.peak_force [N]") > mean / n);
  // The slack clamp carries no force until the pull: held instead, this run's clamp carries a
  // mean |F| of 29 N under the normal load and 8.8 N when the pull starts, against a 2.2 kN
  // peak; slack, 1.1 N and 0.06 N. The displacement counts from the pull's start.
  const double peak = report_value(out, "pullout.peak_force [N]");
  CHECK(std::abs(report_value(out, "pull.initial_force [N]")) < 1e-3 * peak);
  double load_mean = 0;
  int load_n = 0;
  for (size_t k = 0; k < f.size(); ++k)
    if (stage[k] == 5) {
      load_mean += std::abs(f[k]);
      ++load_n;
    }
  REQUIRE(load_n > 10);
  CHECK(load_mean / load_n < 3e-3 * peak);
  for (size_t k = 0; k < f.size(); ++k)
    if (stage[k] == 6) {
      CHECK(std::abs(d[k]) < 1e-5); // the first row of the pull
      break;
    }
  // Mass conserved: every clump placed is still inside the box.
  check_clumps_inside(out, 0, 0.12, 0.075, 0.2);
  // The grid's strain over the pull (postproc from the frame that opens it): the clamped ribs
  // (out of the box, x < 0) move rigidly, so their bonds keep their length; those in the box
  // strain by small amounts (this 1 mm pull: |strain| ~1e-4, bending included) — a wrong
  // reference frame would give strains of order one. From frame 0 (no grid yet) it is refused.
  const auto pp = cli_dir() / "pull_pp";
  const std::string P = POSTPROC_EXE, o = " -q -o " + pp.string();
  const Run rs = run_tool(P, "rib-strain " + out + " --stage pull" + o);
  INFO(rs.err);
  REQUIRE(rs.code == 0);
  std::vector<double> x0, strain;
  {
    std::ifstream in(pp / "rib_strain.csv");
    for (std::string l; std::getline(in, l);) {
      if (l.empty() || !(std::isdigit(static_cast<unsigned char>(l[0])) || l[0] == '-'))
        continue;
      std::stringstream row(l);
      std::string c[4];
      for (auto& x : c)
        std::getline(row, x, ',');
      x0.push_back(std::stod(c[1]));
      strain.push_back(std::stod(c[3]));
    }
  }
  REQUIRE(strain.size() > 5);
  int clamped = 0, inside = 0;
  double most = 0;
  for (size_t k = 0; k < strain.size(); ++k) {
    CHECK(std::abs(strain[k]) < 0.01);
    if (x0[k] < -2e-3) {
      CHECK(std::abs(strain[k]) < 1e-9);
      ++clamped;
    } else if (x0[k] > 2e-3) {
      most = std::max(most, std::abs(strain[k]));
      ++inside;
    }
  }
  CHECK(clamped > 0);
  CHECK(inside > 0);
  CHECK(most > 1e-6);
  CHECK(run_tool(P, "junction-strain " + out + " --stage pull" + o).code == 0);
  const Run early = run_tool(P, "rib-strain " + out + o);
  CHECK(early.code != 0);
  CHECK_THAT(early.err, Contains("no grid"));
}

TEST_CASE("pullout, reduced, under a surcharge plate: the dead weight carries its stress on average",
          "[verification][protocol]") {
  // plate = weight: the top plate is a dead weight of 25 kPa x the box's plan area. Over the
  // loading stage the spheres' mean push is its load less M dv / t (the plate at rest: the load);
  // the servo of the same run ends at 24.0 kPa and averages 19.6 kPa over the stage.
  const auto [r, out] = dead_weight_pullout("pull_w", "", "");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(report_value(out, "normal.load.target_reached [-]") == 1);
  CHECK(report_value(out, "specimen.plate_stress [Pa]") == Approx(25e3).epsilon(0.03));
  const auto stage = column(out, "stage [-]"), ps = column(out, "plate.stress [Pa]");
  double mean = 0;
  int n = 0;
  for (size_t k = 0; k < ps.size(); ++k)
    if (stage[k] == 5) {
      mean += ps[k];
      ++n;
    }
  REQUIRE(n > 100);
  CHECK(mean / n == Approx(25e3).epsilon(0.02)); // the logged rows, 5 ms apart
  const auto f = column(out, "pullout.force [N]");
  CHECK(std::isfinite(f.back()));
  CHECK(report_value(out, "pullout.peak_force [N]") > 0);
}

TEST_CASE("pullout: with plate_rest_speed the dead weight's loading ends only once the plate has come to rest",
          "[protocol]") {
  // The stress on average and the unbalanced force ratio can be met while the specimen still
  // settles under the plate; plate_rest_speed makes the stage wait for a whole window in which the
  // plate went down slower than that. ubf = 1 lets the ratio pass early (this small specimen's
  // ratio hovers near 1), so without the rest the stage would end at the first logged row on
  // target with the ratio below 1, the plate still going down faster than v_rest.
  constexpr double v_rest = 0.5e-3, window = 0.05; // m/s, s
  const auto [r, out] = dead_weight_pullout(
      "pull_rest", "", "--set protocol.ubf=1 --set protocol.plate_rest_speed=0.5mm/s --set protocol.plate_rest_window=0.05s");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const double v = report_value(out, "normal.load.settling_speed [m/s]");
  CHECK(std::abs(v) < v_rest);
  const auto [t0, t1] = stage_span(out, 5);
  CHECK(t1 - t0 < 3.49); // it ended on its criteria, before its time (3.5 s)
  const auto t = column(out, "time [s]"), z = column(out, "wall.top.z [m]"), stage = column(out, "stage [-]");
  const auto ps = column(out, "plate.stress [Pa]"), ubf = column(out, "unbalanced_force_ratio [-]");
  auto z_at = [&](double when) { // the last logged stage-5 row at or before `when`
    double zz = NAN;
    for (size_t k = 0; k < t.size() && t[k] <= when + 1e-9; ++k)
      if (stage[k] == 5)
        zz = z[k];
    return zz;
  };
  double t_first = NAN;
  for (size_t k = 0; k < t.size(); ++k)
    if (stage[k] == 5 && t[k] - t0 > window && std::abs(ps[k] - 25e3) < 0.03 * 25e3 && ubf[k] < 1) {
      t_first = t[k];
      break;
    }
  REQUIRE(std::isfinite(t_first));
  CHECK((z_at(t_first - window) - z_at(t_first)) / window > v_rest); // still settling there
  CHECK(t1 - t_first > window);                                        // and the stage went on
  CHECK((z_at(t1 - window) - z_at(t1)) / window < 1.5 * v_rest);     // the rows 5 ms apart
}

TEST_CASE("pullout: grid_release = load gives the grid its pull mass for the normal load, which lasts normal_load_time",
          "[protocol][state]") {
  // The grid (mass scaling 2e4 in the preparation) takes pull_mass_scaling 2e3 when the normal
  // load begins, so the specimen settles under its load around the grid it is pulled with; the
  // time step is set again there (the lighter grid's) and not at the pull. The run saves its state
  // after the load and is pulled from it: a pull from there may not change the pull mass, which
  // has acted.
  const auto state = (cli_dir() / "pull_rel.state").string();
  const std::string keys = " --set protocol.normal_load_time=0.4s --set protocol.pull_distance=0.3mm";
  const auto [r, out] = dead_weight_pullout("pull_rel", "grid_release = \"load\"\n",
                                            keys + " --set run.save_state=" + state + " --set run.save_state_after=normal.load");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(report_value(out, "normal.load.dt [s]") < 0.9 * report_value(out, "walls.removed.dt [s]"));
  const auto [t0, t1] = stage_span(out, 5);
  CHECK(t1 - t0 == Approx(0.4).margin(0.011)); // rows 5 ms apart (the default would be 3.5 s)
  const auto scene = (cli_dir() / "pull_rel.toml").string();
  const auto pulled = (cli_dir() / "pull_rel_pulled.h5").string();
  const Run p = solver(scene + " -q -o " + pulled + keys + " --set run.start_from=" + state);
  INFO(p.err);
  REQUIRE(p.code == 0);
  const auto names = interlock::H5File::open(pulled).attr_text("/report", "names");
  CHECK_THAT(names, Contains("normal.load.dt [s]"));
  CHECK_THAT(names, !Contains("pull.dt [s]"));
  CHECK(report_value(pulled, "pullout.peak_force [N]") > 0);
  const auto again = (cli_dir() / "pull_rel_again.h5").string();
  const Run a = solver(scene + " -q -o " + again + keys + " --set run.start_from=" + state + " --set protocol.pull_mass_scaling=200");
  CHECK(a.code != 0);
  CHECK_THAT(a.err, Contains("pull_mass_scaling") && Contains("prepared by a different scene"));
  CHECK_FALSE(fs::exists(again));
}

TEST_CASE("pullout: a grid released at the pull may take another pull mass in a run from the loaded state",
          "[protocol][state]") {
  // grid_release = pull: the normal load runs with the preparation's grid (mass scaling 2e4), so
  // a state saved after it has not used pull_mass_scaling. Pulled from it with the scene's 2e3 and
  // with a grid ten times lighter (2e2), the lighter pull's step is sqrt(10) shorter (the grid's
  // spheres set the step in the pull).
  const auto state = (cli_dir() / "pull_sv.state").string();
  const std::string keys = " --set protocol.normal_load_time=0.4s --set protocol.pull_distance=0.3mm";
  const auto [r, out] = dead_weight_pullout("pull_sv", "", keys + " --set run.save_state=" + state + " --set run.save_state_after=normal.load");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto scene = (cli_dir() / "pull_sv.toml").string();
  auto pull = [&](const std::string& name, const std::string& sets) {
    const auto o = (cli_dir() / name).string();
    return std::pair{solver(scene + " -q -o " + o + keys + " --set run.start_from=" + state + sets), o};
  };
  const auto [a, heavy] = pull("pull_sv_heavy.h5", "");
  const auto [b, light] = pull("pull_sv_light.h5", " --set protocol.pull_mass_scaling=200");
  INFO(a.err << b.err);
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  CHECK(report_value(light, "pull.dt [s]") == Approx(report_value(heavy, "pull.dt [s]") / std::sqrt(10.0)).epsilon(0.01));
  CHECK(report_value(light, "pullout.peak_force [N]") > 0);
  CHECK(report_value(light, "pullout.peak_force [N]") != report_value(heavy, "pullout.peak_force [N]"));
  // A preparation key is still refused.
  const auto [c, bad] = pull("pull_sv_bad.h5", " --set protocol.dry_density=1200");
  CHECK(c.code != 0);
  CHECK_THAT(c.err, Contains("dry_density"));
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("pullout: a grid that does not fit the box, does not reach out of it, or is to be grown in, is refused", "[protocol][errors]") {
  const auto lib = ball_library();
  const auto out = (cli_dir() / "pull_bad.h5").string();
  const auto longg = preset_grid("seed000-biaxial65", "pull_long.h5", "2", "2", {{"clamp-length", "30"}});
  Run r = solver(pullout_scene("pull_long.toml", longg, lib) + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("length"));
  const auto stubless = preset_grid("seed000-biaxial65", "pull_nostub.h5", "1", "2");
  r = solver(pullout_scene("pull_nostub.toml", stubless, lib) + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("clamp-length"));
  // The grid passes the front wall's slot from the start: it cannot be grown into the finished box.
  const auto fits = preset_grid("seed000-biaxial65", "pull_grow.h5", "1", "2", {{"clamp-length", "30"}});
  r = solver(pullout_scene("pull_grow.toml", fits, lib, "grid_embed = \"grow\"\n") + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("grid_embed"));
  CHECK_THAT(r.err, Contains("slot"));
  CHECK_FALSE(fs::exists(out));
}

namespace {
std::string extension_scene(const std::string& name, const std::string& grid) {
  const auto path = cli_dir() / name;
  std::ofstream(path) << "[run]\nlocal_damping = 0.7\ndensity_scaling = 1e4\nseries_interval = \"1 ms\"\n"
                      << "[material.grid]\ndensity = 972\n[contact.default]\nemod = \"6e2 MPa\"\nmu = 0.43\n"
                      << "[grid.g]\nfile = \"" << grid << "\"\n"
                      << "[protocol]\ntest = \"aperture-extension\"\npull_rate = \"40 mm/s\"\nmax_force = \"0.12 kN\"\n"
                      << "report_force = \"0.1 kN\"\nimperfection = \"0.5 mm\"\n";
  return path.string();
}
} // namespace

TEST_CASE("aperture extension, reduced: the pull rises, the middle rib curls up and the junctions close in", "[verification][protocol]") {
  const auto grid = preset_grid("seed001-biaxial40", "ext_grid.h5", "2", "1");
  const auto out = (cli_dir() / "ext.h5").string();
  const Run r = solver(extension_scene("ext.toml", grid) + " -q -o " + out);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto f = column(out, "extension.force [N]"), h = column(out, "extension.rise [m]");
  const auto d = column(out, "extension.junction_distance [m]"), u = column(out, "extension.displacement [m]");
  for (size_t k = 0; k < f.size(); ++k)
    CHECK(std::isfinite(f[k]));
  // The test ends at the force limit, reached by pulling (positive displacement and force).
  CHECK(report_value(out, "extension.final_force [N]") >= 120);
  CHECK(u.back() > 0);
  // Starting from the 0.5 mm imperfection, the rib rises (up: the imperfection's side) as the
  // junctions it joins are drawn together.
  CHECK(h.front() == Approx(0.5e-3).margin(0.05e-3));
  CHECK(h.back() > 2 * h.front());
  CHECK(d.back() < d.front());
  const double spacing = report_value(out, "extension.junction_spacing [m]");
  CHECK(spacing == Approx(0.04).epsilon(1e-6));
  CHECK(report_value(out, "extension.rise_over_spacing [-]") == Approx(report_value(out, "extension.rise [m]") / spacing));
}

TEST_CASE("aperture extension: a grid without two apertures along MD is refused", "[protocol][errors]") {
  const auto grid = preset_grid("seed001-biaxial40", "ext_bad.h5", "3", "1");
  const auto out = (cli_dir() / "ext_bad.h5.run").string();
  const Run r = solver(extension_scene("ext_bad.toml", grid) + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("2x1"));
  CHECK(lines(r.err) == 1);
  CHECK_FALSE(fs::exists(out));
}
