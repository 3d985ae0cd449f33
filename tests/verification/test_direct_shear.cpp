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

TEST_CASE("two-layer specimen: a grid grown into the finished specimen", "[protocol]") {
  // grid_embed = grow: the layers are the aggregate alone's (the lid compacts the lower one to the
  // interface itself, no protective gap), then the grid goes in at 2 % of its spheres' radii and
  // grows to them over grow_time under the servo plate; the aggregate makes room. Frames every
  // 0.2 s (a fifth of the growth at density scaling 100) show every grid sphere at the same
  // fraction of its own radius, the law's at the frame's time; at the end the radii are the
  // grid's own and the balls overlap the grid a fraction of what the grid at its own size would
  // have cut into them when it went in.
  const auto grid = preset_grid("seed001-biaxial40", "shear_grow_grid.h5", "2", "2");
  const auto lib = ball_library();
  const auto out = (cli_dir() / "shear_grow.h5").string();
  const double T = 0.1 * 10; // grow_time 0.1 s at the real density, x sqrt(density scaling 100)
  const std::string scene = shear_scene("shear_grow.toml", grid, lib, "grid_embed = \"grow\"\ngrow_time = \"0.1 s\"\n");
  const std::string opts = " -q --set run.frame_interval=0.2s --set run.checkpoint_interval=0.1s";
  const Run r = solver(scene + opts + " -o " + out);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(column(out, "stage [-]").back() == 7); // grid.grow before normal.load
  // (with the walls the lid stops 3.5 mm lower, at the grid's half thickness and its clearance)
  CHECK(report_value(out, "lower.lid_z [m]") == Approx(0.05).margin(1e-3));
  const double t0 = report_value(out, "walls.removed.end_time [s]");
  CHECK(report_value(out, "grid.grow.end_time [s]") >= t0 + T);
  const int first = static_cast<int>(report_value(out, "grid.g.first_id [-]"));
  const auto own = interlock::read_specimen(grid).spheres.radius;

  const auto f = interlock::H5File::open(out);
  const auto frames = interlock::run_frame_groups(f);
  // The deepest overlap of an aggregate ball with a grid sphere, over that sphere's own radius,
  // with the frame's radii or with the grid's own.
  auto deepest = [&](const std::string& fr, bool own_radii) {
    const auto id = f.read_i32(fr + "/spheres/id"), body = f.read_i32(fr + "/spheres/body");
    const auto rad = f.read_f64(fr + "/spheres/radius"), pos = f.read_f64(fr + "/spheres/position");
    double worst = 0;
    for (size_t i = 0; i < id.size(); ++i) {
      if (id[i] < first || id[i] >= first + static_cast<int>(own.size()))
        continue;
      const double ri = own[static_cast<size_t>(id[i] - first)];
      for (size_t j = 0; j < id.size(); ++j)
        if (body[j] >= 0) {
          const double d = std::hypot(pos[3 * i] - pos[3 * j], pos[3 * i + 1] - pos[3 * j + 1], pos[3 * i + 2] - pos[3 * j + 2]);
          worst = std::max(worst, ((own_radii ? ri : rad[i]) + rad[j] - d) / ri);
        }
    }
    return worst;
  };
  int growing = 0;
  std::string first_grown;
  for (const auto& fr : frames) {
    const double t = f.attr_number(fr, "time");
    if (t <= t0) // walls.removed's frames, before the grid is in
      continue;
    if (first_grown.empty())
      first_grown = fr;
    const auto id = f.read_i32(fr + "/spheres/id");
    const auto rad = f.read_f64(fr + "/spheres/radius");
    const double expect = 0.02 + 0.98 * std::min(1.0, (t - t0) / T);
    double lo = 1e9, hi = 0;
    for (size_t i = 0; i < id.size(); ++i)
      if (id[i] >= first && id[i] < first + static_cast<int>(own.size())) {
        const double q = rad[i] / own[static_cast<size_t>(id[i] - first)];
        lo = std::min(lo, q), hi = std::max(hi, q);
      }
    INFO("frame at t - t0 = " << t - t0 << " s");
    REQUIRE(hi > 0);
    CHECK(lo == Approx(expect).margin(0.01)); // a step's growth, and a frame at the stage's end
    CHECK(hi == Approx(expect).margin(0.01));
    if (t > t0 + 0.1 * T && t < t0 + 0.9 * T)
      ++growing;
  }
  CHECK(growing >= 2);
  // Put in at its own size the grid would have cut deep into the balls; grown, they made room.
  REQUIRE_FALSE(first_grown.empty());
  const double cut = deepest(first_grown, true), end = deepest(frames.back(), false);
  INFO("deepest overlap / own radius: at its own size in the first frame " << cut << ", at the end " << end);
  CHECK(cut > 1);   // a grid sphere inside a ball
  CHECK(end < 0.3); // a contact's overlap (the small spheres' soft contacts: 0.12 here)

  // Killed halfway through the growth and resumed, the run ends in the same state bit for bit
  // (the radii and the lists' rebuilds follow the stage's time, not the process).
  long mid = -1;
  for (const auto& fr : frames)
    if (mid < 0 && f.attr_number(fr, "time") > t0 + 0.5 * T)
      mid = static_cast<long>(f.attr_number(fr, "step"));
  REQUIRE(mid > 0);
  const auto killed = (cli_dir() / "shear_grow_cut.h5").string();
  const Run resumed = killed_and_resumed(scene + opts, killed, mid + 37);
  INFO(resumed.err);
  REQUIRE(resumed.code == 0);
  CHECK(last_positions(killed) == last_positions(out));
  CHECK(column(killed, "shear.stress [Pa]") == column(out, "shear.stress [Pa]"));
}

TEST_CASE("a run killed in a stage that ends by its criterion resumes bit-identical", "[verification][protocol]") {
  // normal.load ends when the plate is on its target in equilibrium, asked every 50th step past
  // its shortest duration; a resumed run counts those steps on from the checkpoint (until
  // 2026-12-24 it counted them again from the resume, so the stage ended some steps apart).
  const auto lib = ball_library();
  const std::string scene = shear_scene("shear_kill.toml", preset_grid("seed001-biaxial40", "shear_kill_grid.h5", "2", "2"),
                                        lib, "grid = \"none\"\n");
  // (ubf 0.99: the stage ends by its criterion, ~1.9 s into its 3.2 s)
  const std::string opts = " -q --set run.frame_interval=0.02s --set run.checkpoint_interval=0.01s --set protocol.ubf=0.99";
  const auto full = (cli_dir() / "shear_kill_full.h5").string(), cut = (cli_dir() / "shear_kill_cut.h5").string();
  REQUIRE(solver(scene + opts + " -o " + full).code == 0);
  // A frame in normal.load (stage 5) past its 0.02 s and before its end: the step to stop after.
  const auto stage = column(full, "stage [-]"), time = column(full, "time [s]");
  double t_in = -1, t_out = -1;
  for (size_t k = 0; k < stage.size(); ++k)
    if (stage[k] == 5)
      t_in = t_in < 0 ? time[k] : t_in, t_out = time[k];
  REQUIRE(t_out > t_in + 0.1);
  REQUIRE(t_out < t_in + 3.0); // ended by its criterion, not by its longest duration
  const auto f = interlock::H5File::open(full);
  long step = -1;
  for (const auto& fr : interlock::run_frame_groups(f)) {
    const double t = f.attr_number(fr, "time");
    if (step < 0 && t > t_in + 0.05 && t < t_out - 0.03)
      step = static_cast<long>(f.attr_number(fr, "step"));
  }
  REQUIRE(step > 0);
  const Run r = killed_and_resumed(scene + opts, cut, step + 13);
  INFO(r.err);
  REQUIRE(r.code == 0);
  CHECK(last_positions(cut) == last_positions(full));
  CHECK(column(cut, "time [s]") == column(full, "time [s]"));
}
