// The repeated-load triaxial protocol from the solver's command line, reduced to seconds: a small
// cylinder of balls in the segmented membrane, two load cycles, with and without a grid; every
// stage, the confinement, the deviator's sign, the settlement per cycle, mass kept; bad input.
#include "protocol_helpers.hpp"
#include "run_helpers.hpp"

#include <catch2/catch.hpp>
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
    // The platen lags the pulse: this packing of scaled mass takes time to compress (docs/protocols.md).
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
}
