// The direct shear protocol from the solver's command line, reduced to seconds: a small box of
// balls, with and without a grid at the shear plane; every stage, the servo, the sign of the
// shear stress, the grid's tension, mass kept; bad geometry refused.
#include "protocol_helpers.hpp"
#include "run_helpers.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

TEST_CASE("direct shear, reduced: the aggregate alone and with a grid, every stage, servo, signs, mass", "[verification][protocol]") {
  const auto grid = preset_grid("seed001-biaxial40", "shear_grid.h5", "2", "2");
  const auto lib = ball_library();
  for (const bool reinforced : {false, true}) {
    INFO((reinforced ? "with the grid" : "aggregate alone"));
    const auto out = (cli_dir() / (reinforced ? "shear_grid_run.h5" : "shear_soil_run.h5")).string();
    const Run r = solver(shear_scene(reinforced ? "shear_g.toml" : "shear_s.toml", grid, lib,
                                     std::string(reinforced ? "" : "grid = \"none\"\n") + "shear_frames = \"0.5 mm\"\n") +
                         " -q -o " + out);
    INFO(r.err);
    REQUIRE(r.code == 0);
    REQUIRE(fs::exists(out));
    const auto stage = column(out, "stage [-]");
    CHECK(stage.back() == 6);
    CHECK(report_value(out, "lower.compact.target_reached [-]") == 1);
    CHECK(report_value(out, "upper.compact.target_reached [-]") == 1);
    CHECK(report_value(out, "shear.reinforced [-]") == (reinforced ? 1 : 0));
    // The servo holds the normal stress through the shear.
    CHECK(report_value(out, "specimen.plate_stress [Pa]") == Approx(25e3).epsilon(0.1));
    const auto ps = column(out, "plate.stress [Pa]"), tau = column(out, "shear.stress [Pa]");
    const auto s = column(out, "shear.displacement [m]"), tg = column(out, "grid.clamp_force [N]");
    double tmean = 0, gmean = 0, psmean = 0;
    int n = 0;
    for (size_t k = 0; k < tau.size(); ++k) {
      CHECK(std::isfinite(tau[k]));
      if (stage[k] == 6) {
        tmean += tau[k];
        gmean += tg[k];
        psmean += ps[k];
        ++n;
      }
    }
    REQUIRE(n > 3);
    CHECK(psmean / n == Approx(25e3).epsilon(0.25));
    // The lower box moved the stated distance; the upper box resists it (positive shear stress,
    // a fraction of the normal stress); the grid is in tension at its clamp only with a grid.
    CHECK(s.back() == Approx(2e-3).epsilon(1e-3));
    CHECK(tmean / n > 0);
    CHECK(tmean / n < 25e3 * 1.5);
    if (reinforced)
      CHECK(gmean / n > 0);
    else
      CHECK(gmean == 0);
    CHECK(report_value(out, "shear.peak_stress [Pa]") > 0);
    // Balls fill their bodies: the clumps' solid fraction is 1 - porosity.
    CHECK(report_value(out, "specimen.clump_solid_fraction [-]") == Approx(1 - report_value(out, "specimen.porosity [-]")));
    check_clumps_inside(out, -0.01, 0.13, 0.05, 0.2);

    // postproc over the shear stage: a frame every 0.5 mm of shear (the frame opening the stage,
    // four on the way, the one closing it); the band's displacement profile runs from the lower
    // box's 2 mm at the bottom to almost nothing at the top; with the grid, the resistance
    // components over those frames, the total positive at the end.
    const auto pp = cli_dir() / (reinforced ? "shear_grid_pp" : "shear_soil_pp");
    fs::remove_all(pp);
    const std::string P = POSTPROC_EXE, o = " -q -o " + pp.string();
    const Run band = run_tool(P, "shear-band " + out + " --stage shear --grid-z 50mm --slice 10mm --threshold 0.001" + o);
    INFO(band.err);
    REQUIRE(band.code == 0);
    std::vector<double> dx;
    {
      std::ifstream f(pp / "shear_band.csv");
      for (std::string l; std::getline(f, l);)
        if (!l.empty() && std::isdigit(static_cast<unsigned char>(l[0])))
          dx.push_back(std::stod(l.substr(l.find(',') + 1)));
    }
    REQUIRE(dx.size() >= 8);
    CHECK(dx.front() == Approx(2).margin(0.2));
    CHECK(std::abs(dx.back()) < 0.5);
    if (reinforced) {
      const Run res = run_tool(P, "resistance " + out + " --stage shear --total-series shear.force --clamp-series grid.clamp_force" + o);
      INFO(res.err);
      REQUIRE(res.code == 0);
      std::vector<std::vector<double>> rows;
      std::ifstream f(pp / "resistance.csv");
      for (std::string l; std::getline(f, l);) {
        if (l.empty() || !std::isdigit(static_cast<unsigned char>(l[0])))
          continue;
        std::vector<double> v;
        std::stringstream in(l);
        for (std::string x; std::getline(in, x, ',');)
          v.push_back(std::stod(x));
        rows.push_back(v);
      }
      REQUIRE(rows.size() == 6);
      CHECK(rows.back()[4] > 0);
      CHECK(rows.back()[1] + rows.back()[2] + rows.back()[3] == Approx(rows.back()[4]));
    }
  }
}

TEST_CASE("direct shear: a grid too long for the box, or a shear beyond the overhang, is refused", "[protocol][errors]") {
  const auto lib = ball_library();
  const auto out = (cli_dir() / "shear_bad.h5").string();
  const auto longg = preset_grid("seed001-biaxial40", "shear_long.h5", "4", "2");
  Run r = solver(shear_scene("shear_long.toml", longg, lib) + " -q -o " + out);
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("lower_length"));
  const auto grid = preset_grid("seed001-biaxial40", "shear_ok.h5", "2", "2");
  r = solver(shear_scene("shear_far.toml", grid, lib) + " -q -o " + out + " --set protocol.shear_distance=15mm");
  CHECK(r.code != 0);
  CHECK_THAT(r.err, Contains("shear_distance"));
  CHECK_THAT(r.err, Contains("overhang"));
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("two-layer specimen: the interface walls go before or after the upper compaction", "[protocol]") {
  // The reduced reinforced box, ended after the upper compaction. With the walls there (seed
  // 002) no aggregate sphere reaches into the slab between the lid and the upper protective
  // wall; with the walls removed first the plate presses upper balls through the apertures.
  // The library's clumps fill 0.6 of their bodies: their solid fraction is 0.6 of 1 - porosity.
  const auto grid = preset_grid("seed001-biaxial40", "shear_walls_grid.h5", "2", "2");
  const auto lib = ball_library(0.6);
  int in_slab[2] = {0, 0};
  double plate_z[2] = {0, 0}, upper_mass[2] = {0, 0};
  for (int before = 0; before < 2; ++before) {
    const auto out = (cli_dir() / (before ? "shear_walls_before.h5" : "shear_walls_after.h5")).string();
    const auto state = (cli_dir() / (before ? "shear_walls_before.state" : "shear_walls_after.state")).string();
    const Run r = solver(shear_scene(before ? "shear_walls_b.toml" : "shear_walls_a.toml", grid, lib,
                                     std::string("protective_walls_off = \"") +
                                         (before ? "before_compaction" : "after_compaction") + "\"\n") +
                         " -q -o " + out + " --set run.save_state=" + state + " --set run.save_state_after=upper.compact");
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(report_value(out, "upper.compact.target_reached [-]") == 1);
    for (const std::string layer : {"lower.compact", "upper.compact"})
      CHECK(report_value(out, layer + ".clump_solid_fraction [-]") ==
            Approx(0.6 * (1 - report_value(out, layer + ".porosity [-]"))));
    plate_z[before] = column(out, "wall.top.z [m]").back();
    upper_mass[before] = report_value(out, "upper.mass [kg]");
    const auto f5 = interlock::H5File::open(out);
    const std::string fr = last_frame(f5);
    const auto pos = f5.read_f64(fr + "/spheres/position"), rad = f5.read_f64(fr + "/spheres/radius");
    const auto body = f5.read_i32(fr + "/spheres/body");
    // The slab: from the lid (where the lower layer's compaction left it) to the upper protective
    // wall, the grid's half thickness (2.5 mm) and the default 1 mm clearance above the 50 mm
    // interface; 0.5 mm allowed for the overlaps against the walls.
    const double lo = report_value(out, "lower.lid_z [m]") + 5e-4, hi = 0.05 + 0.0035 - 5e-4;
    for (size_t i = 0; i < body.size(); ++i)
      if (body[i] >= 0 && pos[3 * i + 2] - rad[i] < hi && pos[3 * i + 2] + rad[i] > lo)
        ++in_slab[before];
  }
  CHECK(in_slab[0] == 0);
  CHECK(in_slab[1] > 0);
  // The same upper layer; compacted with the walls gone it also fills the slab between the layers
  // (2 x 3.5 mm over the lower box's 120 mm against the upper's 100 mm), so the plate ends
  // 3.5 mm x (1 + 120 / 100) = 7.7 mm lower: the whole specimen at dry_density.
  CHECK(upper_mass[1] == upper_mass[0]);
  CHECK(plate_z[0] - plate_z[1] == Approx(0.0077).margin(3e-4));
}
