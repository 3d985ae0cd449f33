// The repeated-load triaxial protocol from the solver's command line, reduced to seconds: a small
// cylinder of balls in the segmented membrane, two load cycles, with and without a grid; every
// stage, the confinement, the deviator's sign, the settlement per cycle, mass kept; bad input.
#include "protocol_helpers.hpp"
#include "run_helpers.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string triaxial_scene(const std::string& name, const std::string& grid, const std::string& lib,
                           const std::string& extra = "") {
  const auto path = cli_dir() / name;
  std::ofstream(path) << granular_head("1.5e3 MPa") << R"([grid.g]
file = ")" << grid << R"("
[protocol]
test = "triaxial"
library = ")" << lib << R"("
radius = "60 mm"
height = "100 mm"
layers = 2
segments = 8
d50 = "20 mm"
cu = 1.3
dry_density = 1250
porosity0 = 0.5
deposit_time = "0.12 s"
settle_time = "0.1 s"
compact_speed = 0.5
prep_mu_factor = 0.1
ubf = 0.3
confining_stress = "34.5 kPa"
stress_tolerance = 0.1
deviator = "100 kPa"
load_time = "0.2 s"
rest_time = "0.1 s"
platen_gain = 2e-5
cycles = 2
)" << extra;
  return path.string();
}

std::string state_of(const std::string& name) { return (cli_dir() / (name + ".state")).string(); }

// The reduced specimen NAME prepared and saved after its confinement (state_of(NAME)); the scene's path.
std::string confined(const std::string& name, const std::string& extra) {
  const auto grid = preset_grid("seed004-rect46x64", "tri_grid.h5", "3", "2");
  const auto scene = triaxial_scene(name + ".toml", grid, ball_library(), extra);
  const Run r = solver(scene + " -q -o " + (cli_dir() / (name + "_prep.h5")).string() + " --set run.save_state=" +
                       state_of(name) + " --set run.save_state_after=confine");
  INFO(r.err);
  REQUIRE(r.code == 0);
  return scene;
}

} // namespace

TEST_CASE("triaxial, reduced: confinement, two load cycles, settlement per cycle, with and without a grid", "[verification][protocol]") {
  const auto grid = preset_grid("seed004-rect46x64", "tri_grid.h5", "3", "2");
  const auto lib = ball_library();
  for (const bool reinforced : {false, true}) {
    INFO((reinforced ? "with the grid" : "unreinforced"));
    const auto out = (cli_dir() / (reinforced ? "tri_grid_run.h5" : "tri_none_run.h5")).string();
    const Run r = solver(triaxial_scene(reinforced ? "tri_g.toml" : "tri_n.toml", grid, lib,
                                        reinforced ? "" : "grid = \"none\"\n") + " -q -o " + out);
    INFO(r.err);
    REQUIRE(r.code == 0);
    const auto stage = column(out, "stage [-]");
    CHECK(stage.back() == 7); // 5 preparation stages, confine, two cycles
    CHECK(report_value(out, "triaxial.reinforced [-]") == (reinforced ? 1 : 0));
    CHECK(report_value(out, "cycles.done [-]") == 2);
    // Confinement: the membrane and the platen at the confining stress when the cycles start.
    CHECK(report_value(out, "specimen.radial_stress [Pa]") == Approx(34.5e3).epsilon(0.1));
    CHECK(report_value(out, "specimen.platen_stress [Pa]") == Approx(34.5e3).epsilon(0.1));
    // The deviator follows the haversine: the target exact, the measured one positive and of its order.
    const auto q = column(out, "triaxial.deviator [Pa]"), qt = column(out, "triaxial.deviator_target [Pa]");
    double qmax = 0, qtmax = 0;
    for (size_t k = 0; k < q.size(); ++k) {
      CHECK(std::isfinite(q[k]));
      if (stage[k] >= 6) {
        qmax = std::max(qmax, q[k]);
        qtmax = std::max(qtmax, qt[k]);
      }
    }
    CHECK(qtmax == Approx(100e3).epsilon(0.02));
    // The measured deviator of the pulse's order: the loaded platen and this packing of scaled
    // mass follow it with their inertia (docs/protocols.md).
    CHECK(qmax > 0.5 * 100e3);
    CHECK(qmax < 1.1 * 100e3);
    // Permanent settlement after each cycle: finite, downwards, accumulating.
    const double s1 = report_value(out, "cycle.1.settlement [m]"), s2 = report_value(out, "cycle.2.settlement [m]");
    CHECK(s1 > 0);
    CHECK(s2 >= s1 - 1e-5);
    CHECK(s2 < 0.02);
    check_clumps_inside(out, -0.09, 0.09, 0.09, 0.2);
  }
}

TEST_CASE("triaxial, monotonic: the platen at a constant rate under the confinement: peak deviator, friction angle, "
          "volumetric strain, one prepared specimen at two rates", "[verification][protocol]") {
  const auto scene = confined("tri_m", "grid = \"none\"\nloading = \"monotonic\"\naxial_rate = \"2.5 mm/s\"\n"
                                        "axial_strain = 0.04\n");
  const auto state = state_of("tri_m");
  const auto out = (cli_dir() / "tri_mono_run.h5").string();
  Run r = solver(scene + " -q -o " + out + " --set run.start_from=" + state);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto stage = column(out, "stage [-]");
  CHECK(stage.back() == 6); // 5 preparation stages, confine, compress: no cycles
  CHECK_FALSE(has_report_value(out, "cycles.done [-]"));
  // Ended on the strain asked for, within the last check interval (50 steps).
  const double eps = report_value(out, "compression.final_strain [-]");
  CHECK(eps >= 0.04);
  CHECK(eps < 0.041);
  // The membrane held the confinement while the platen moved: the mean over the compression.
  const auto sr = column(out, "triaxial.radial_stress [Pa]"), q = column(out, "triaxial.deviator [Pa]");
  const auto ea = column(out, "triaxial.axial_strain [-]"), ev = column(out, "triaxial.volumetric_strain [-]");
  double sum = 0, n = 0;
  for (size_t k = 0; k < stage.size(); ++k)
    if (stage[k] == 6) {
      sum += sr[k];
      n += 1;
      CHECK(std::isfinite(q[k]));
      CHECK(std::abs(ev[k]) < 0.1);
      CHECK(ea[k] >= -1e-4);
    }
  REQUIRE(n > 10);
  CHECK(sum / n == Approx(34.5e3).epsilon(0.1));
  // A granular specimen carries a positive deviator with a peak friction angle of a granular
  // material, sin(phi) = q / (q + 2 s3) at the peak, reached inside the test.
  const double qp = report_value(out, "compression.peak_deviator [Pa]");
  const double s3 = report_value(out, "compression.radial_stress_at_peak [Pa]");
  const double phi = report_value(out, "compression.friction_angle [deg]");
  CHECK(qp > 10e3);
  CHECK(phi == Approx(std::asin(qp / (qp + 2 * s3)) * 180 / 3.14159265358979).margin(1e-9));
  CHECK(phi > 15);
  CHECK(phi < 60);
  const double ep = report_value(out, "compression.strain_at_peak [-]");
  CHECK(ep > 0);
  CHECK(ep <= 0.04);
  // The volume from the membrane: at the confinement at most the 8-gon of radius R (where the
  // segments start) times the height; the servo has moved them in a little onto the packing.
  const double h0 = report_value(out, "specimen.height [m]"), v0 = 8 * std::tan(3.14159265358979 / 8) * 0.06 * 0.06 * h0;
  CHECK(report_value(out, "specimen.volume [m3]") <= 1.001 * v0);
  CHECK(report_value(out, "specimen.volume [m3]") > 0.8 * v0);
  CHECK(std::isfinite(report_value(out, "compression.final_volumetric_strain [-]")));
  check_clumps_inside(out, -0.09, 0.09, 0.09, 0.2);

  // The same specimen at twice the rate: the rate is a loading key, the confinement is not.
  const auto fast = (cli_dir() / "tri_mono_fast.h5").string();
  r = solver(scene + " -q -o " + fast + " --set run.start_from=" + state + " --set protocol.axial_rate=5mm/s");
  REQUIRE(r.code == 0);
  CHECK(report_value(fast, "compression.rate [m/s]") == Approx(5e-3));
  CHECK(report_value(fast, "specimen.height [m]") == h0);
  CHECK(report_value(fast, "compression.peak_deviator [Pa]") != qp);
  const auto bad = (cli_dir() / "tri_mono_bad.h5").string();
  r = solver(scene + " -q -o " + bad + " --set run.start_from=" + state + " --set protocol.confining_stress=50kPa");
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("confining_stress"));
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("triaxial, cyclic: one confined specimen loaded with another pulse or more cycles, the loading's kind is the "
          "preparation's",
          "[verification][protocol]") {
  const auto scene = confined("tri_c", "grid = \"none\"\n");
  const auto state = state_of("tri_c");
  // The pulse's keys act from the first cycle on: another period and amplitude are allowed.
  const auto out = (cli_dir() / "tri_c_slow.h5").string();
  Run r = solver(scene + " -q -o " + out + " --set run.start_from=" + state +
             " --set protocol.load_time=0.4s --set protocol.rest_time=0.2s --set protocol.deviator=80kPa");
  REQUIRE(r.code == 0);
  CHECK(report_value(out, "cycles.done [-]") == 2);
  const auto t = column(out, "time [s]"), qt = column(out, "triaxial.deviator_target [Pa]");
  const auto stage = column(out, "stage [-]");
  double qtmax = 0, t0 = -1, t1 = 0;
  for (size_t k = 0; k < qt.size(); ++k)
    if (stage[k] >= 6) {
      qtmax = std::max(qtmax, qt[k]);
      t0 = t0 < 0 ? t[k] : t0;
      t1 = t[k];
    }
  CHECK(qtmax == Approx(80e3).epsilon(0.02));
  CHECK(t1 - t0 == Approx(2 * 0.6).margin(0.03)); // two cycles of 0.4 + 0.2 s, not of the scene's 0.2 + 0.1 s
  // More cycles only add stages after the saved one: the first two are those of the scene's
  // two, bit for bit, and the third settles further.
  const auto two = (cli_dir() / "tri_c_two.h5").string(), three = (cli_dir() / "tri_c_three.h5").string();
  r = solver(scene + " -q -o " + two + " --set run.start_from=" + state);
  REQUIRE(r.code == 0);
  r = solver(scene + " -q -o " + three + " --set run.start_from=" + state + " --set protocol.cycles=3");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(report_value(three, "cycles.done [-]") == 3);
  for (const char* key : {"cycle.1.settlement [m]", "cycle.2.settlement [m]"})
    CHECK(report_value(three, key) == report_value(two, key));
  CHECK(report_value(three, "cycle.3.settlement [m]") > report_value(two, "cycle.2.settlement [m]"));
  // The kind of loading is the preparation's: refused, naming it, nothing written.
  const auto bad = (cli_dir() / "tri_c_bad.h5").string();
  r = solver(scene + " -q -o " + bad + " --set run.start_from=" + state + " --set protocol.loading=monotonic");
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("loading"));
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("triaxial, cyclic: a load-controlled platen applies the pulse as a force and follows it closer than the servo",
          "[verification][protocol]") {
  // The same confined specimen, its platen servoed with a low gain (as a stiff specimen caps it)
  // or loaded by the target stress on the membrane's section: the measured deviator's peak.
  const auto scene = confined("tri_L", "grid = \"none\"\n");
  const auto state = state_of("tri_L");
  auto peak = [&](const std::string& name, const std::string& sets) {
    const auto out = (cli_dir() / (name + ".h5")).string();
    const Run r = solver(scene + " -q -o " + out + " --set run.start_from=" + state + " " + sets);
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(report_value(out, "cycles.done [-]") == 2);
    CHECK(report_value(out, "cycle.2.settlement [m]") > 0);
    const auto q = column(out, "triaxial.deviator [Pa]"), qt = column(out, "triaxial.deviator_target [Pa]");
    const auto stage = column(out, "stage [-]");
    double qmax = 0, qtmax = 0;
    for (size_t k = 0; k < q.size(); ++k)
      if (stage[k] >= 6) {
        CHECK(std::isfinite(q[k]));
        qmax = std::max(qmax, q[k]);
        qtmax = std::max(qtmax, qt[k]);
      }
    CHECK(qtmax == Approx(100e3).epsilon(0.02)); // the target is logged for either platen
    return qmax;
  };
  const double servo = peak("tri_L_servo", "--set protocol.platen=servo");
  const double load = peak("tri_L_load", "--set protocol.platen=load");
  WARN("peak measured deviator against 100 kPa: servo " << servo << " Pa, load-controlled " << load << " Pa");
  CHECK(load == Approx(100e3).epsilon(0.15));
  CHECK(std::abs(load - 100e3) < std::abs(servo - 100e3));
  // A platen too light for the step on its contacts: one line naming the key, nothing written.
  const auto bad = (cli_dir() / "tri_L_bad.h5").string();
  const Run r = solver(scene + " -q -o " + bad + " --set run.start_from=" + state +
                       " --set protocol.platen=load --set protocol.platen_mass=1e-12");
  CHECK(r.code != 0);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("mass"));
  CHECK_FALSE(fs::exists(bad));
}

TEST_CASE("triaxial: particles wider than the radius, or a grid too small for the specimen, are refused", "[protocol][errors]") {
  const auto lib = ball_library();
  const auto out = (cli_dir() / "tri_bad.h5").string();
  const auto small = preset_grid("seed004-rect46x64", "tri_small.h5", "1", "1");
  Run r = solver(triaxial_scene("tri_small.toml", small, lib) + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("radius"));
  CHECK_THAT(r.err, Contains("apertures"));
  r = solver(triaxial_scene("tri_wide.toml", small, lib, "grid = \"none\"\n") + " -q -o " + out + " --set protocol.d50=70mm");
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("d50"));
  CHECK_FALSE(fs::exists(out));
  r = solver(triaxial_scene("tri_load.toml", small, lib, "grid = \"none\"\nloading = \"sideways\"\n") + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("loading") && Contains("sideways"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("triaxial: with the protective walls off before the upper compaction the mould still holds the pour",
          "[protocol]") {
  // A loose pour (porosity0 0.8: to 168 mm) stands above the membrane's 100 mm; the mould around
  // it goes only with the walls' settling stage, so the upper compaction keeps every clump in the
  // membrane's octagon (its corners at 60 mm / cos(pi / 8) = 64.9 mm) and reaches its target over
  // the whole specimen (the interface slab included). Until 2026-12-18 the mould went with the
  // protective walls and the plate pressed the pour out over the membrane's top.
  const auto grid = preset_grid("seed004-rect46x64", "tri_grid.h5", "3", "2");
  const auto out = (cli_dir() / "tri_walls_before.h5").string();
  const Run r = solver(triaxial_scene("tri_wb.toml", grid, ball_library(), "protective_walls_off = \"before_compaction\"\n") +
                       " -q -o " + out + " --set protocol.porosity0=0.8 --set run.save_state=" + state_of("tri_wb") +
                       " --set run.save_state_after=upper.compact");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto f5 = interlock::H5File::open(out);
  const std::string fr = last_frame(f5);
  const auto pos = f5.read_f64(fr + "/spheres/position"), rad = f5.read_f64(fr + "/spheres/radius");
  const auto body = f5.read_i32(fr + "/spheres/body");
  double rmax = 0;
  for (size_t i = 0; i < body.size(); ++i)
    if (body[i] >= 0)
      rmax = std::max(rmax, std::hypot(pos[3 * i], pos[3 * i + 1]) + rad[i]);
  CHECK(rmax < 0.0654); // inside the octagon (0.5 mm for the overlaps against its segments)
  // The plate came down from above the membrane: it starts the upper compaction (stage 3) on the pour.
  const auto stage = column(out, "stage [-]"), zp = column(out, "wall.platen.z [m]");
  size_t k = 0;
  while (k < stage.size() && stage[k] < 3)
    ++k;
  REQUIRE(k < stage.size());
  CHECK(zp[k] > 0.15);
  CHECK(report_value(out, "upper.compact.target_reached [-]") == 1);
}

TEST_CASE("triaxial: load_mass_scaling gives the grid another mass from the first cycle on, in a run from the confined state",
          "[protocol][state]") {
  // The reduced reinforced specimen (the grid at mass scaling 2e4 in the preparation) confined
  // and saved; cycled from there with the grid 10 and 100 times lighter: the step is set again as
  // the first cycle starts, sqrt(10) shorter each time (the grid's spheres set it), and without the
  // key it is not set again.
  const auto scene = confined("tri_lm", "");
  const auto state = state_of("tri_lm");
  auto cycle = [&](const std::string& name, const std::string& sets) {
    const auto o = (cli_dir() / name).string();
    return std::pair{solver(scene + " -q -o " + o + " --set run.start_from=" + state + sets), o};
  };
  const auto [a, same] = cycle("tri_lm_same.h5", "");
  const auto [b, mid] = cycle("tri_lm_mid.h5", " --set protocol.load_mass_scaling=2e3");
  const auto [c, light] = cycle("tri_lm_light.h5", " --set protocol.load_mass_scaling=2e2");
  INFO(a.err << b.err << c.err);
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  REQUIRE(c.code == 0);
  CHECK_THAT(interlock::H5File::open(same).attr_text("/report", "names"), !Contains("cycle.1.dt [s]"));
  CHECK(report_value(mid, "cycle.1.dt [s]") < 0.9 * report_value(mid, "walls.removed.dt [s]"));
  CHECK(report_value(light, "cycle.1.dt [s]") == Approx(report_value(mid, "cycle.1.dt [s]") / std::sqrt(10.0)).epsilon(0.01));
  for (const auto& o : {same, mid, light}) {
    CHECK(report_value(o, "cycle.1.settlement [m]") > 0);
    CHECK(report_value(o, "cycle.1.settlement [m]") < 0.02);
  }
  CHECK(report_value(light, "cycle.1.settlement [m]") != report_value(same, "cycle.1.settlement [m]"));
  // The grid's inertia against the aggregate's: reported at the confinement, and again as the
  // grid takes its loading mass, a tenth and a hundredth of it.
  const double r0 = report_value(same, "specimen.grid_inertia_ratio [-]");
  CHECK(r0 > 0);
  CHECK_THAT(interlock::H5File::open(same).attr_text("/report", "names"), !Contains("cycle.1.inertia_ratio [-]"));
  CHECK(report_value(mid, "cycle.1.inertia_ratio [-]") == Approx(r0 / 10).epsilon(1e-9));
  CHECK(report_value(light, "cycle.1.inertia_ratio [-]") == Approx(r0 / 100).epsilon(1e-9));
}

TEST_CASE("triaxial: a grid grown into the finished specimen under the confinement", "[protocol]") {
  // grid_embed = grow: the layers are the unreinforced specimen's (the lid at the grid's level,
  // no gap), then the disc grows from 2 % of its spheres' radii to their own while the membrane
  // and the platen servo to the confinement (the stage before confine); the run saved after it.
  const auto grid = preset_grid("seed004-rect46x64", "tri_grid.h5", "3", "2");
  const auto out = (cli_dir() / "tri_grow.h5").string();
  const Run r = solver(triaxial_scene("tri_grow.toml", grid, ball_library(), "grid_embed = \"grow\"\n") + " -q -o " + out +
                       " --set run.save_state=" + state_of("tri_grow") + " --set run.save_state_after=confine");
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(column(out, "stage [-]").back() == 6); // five preparation stages, grid.grow, confine
  CHECK(report_value(out, "lower.lid_z [m]") == Approx(0.05).margin(1e-3));
  CHECK(report_value(out, "grid.grow.end_time [s]") > report_value(out, "walls.removed.end_time [s]"));
  CHECK(report_value(out, "specimen.radial_stress [Pa]") == Approx(34.5e3).epsilon(0.1));
  CHECK(report_value(out, "specimen.platen_stress [Pa]") == Approx(34.5e3).epsilon(0.1));
  // Every grid sphere at one of the grid's own radii (not at a fraction of it).
  const auto own = interlock::read_specimen(grid).spheres.radius;
  const int first = static_cast<int>(report_value(out, "grid.g.first_id [-]"));
  const auto f5 = interlock::H5File::open(out);
  const std::string fr = last_frame(f5);
  const auto id = f5.read_i32(fr + "/spheres/id");
  const auto rad = f5.read_f64(fr + "/spheres/radius");
  int grid_spheres = 0, at_own = 0;
  for (size_t i = 0; i < id.size(); ++i)
    if (id[i] >= first && id[i] < first + static_cast<int>(own.size())) {
      ++grid_spheres;
      at_own += std::any_of(own.begin(), own.end(), [&](double r0) { return std::abs(rad[i] - r0) < 1e-12; });
    }
  CHECK(grid_spheres > 0);
  CHECK(at_own == grid_spheres);
}
