// The porosity profile on spheres of known volume: one sphere's slabs against the closed form,
// a simple cubic packing's pi/6, a cylinder's section, the grid's spheres apart; the command line
// on a synthetic run, and its bad input.
#include "cli_helpers.hpp"
#include "interlock/core/error.hpp"
#include "interlock/postproc/porosity.hpp"
#include "interlock/postproc/run_file.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

using namespace interlock;
using namespace interlock::postproc;
using Catch::Matchers::Contains;

namespace {
constexpr double kPi = 3.14159265358979323846;
// The volume of a sphere of radius r about z = 0 between heights a < b.
double slab(double r, double a, double b) {
  a = std::clamp(a, -r, r), b = std::clamp(b, -r, r);
  return kPi * (r * r * (b - a) - (b * b * b - a * a * a) / 3);
}
} // namespace

TEST_CASE("porosity: one sphere's slices hold the closed-form slab volumes", "[postproc][porosity]") {
  const double r = 0.01;
  const PorosityRegion box{-0.02, 0.02, -0.02, 0.02, -0.01, 0.01};
  const auto p = porosity_profile({{0, 0, 0}}, {r}, {0}, box, 0.005, 2.5e-4);
  REQUIRE(p.z_lo.size() == 4);
  for (size_t s = 0; s < 4; ++s) {
    INFO("slice " << s);
    const double exact = slab(r, p.z_lo[s], p.z_hi[s]) / (0.04 * 0.04 * 0.005);
    CHECK(p.solid[s] == Approx(exact).epsilon(0.01));
    CHECK(p.grid_solid[s] == 0);
  }
  CHECK(p.solid_all == Approx(4.0 / 3 * kPi * r * r * r / (0.04 * 0.04 * 0.02)).epsilon(0.005));
  // The same sphere as a grid's: counted apart.
  const auto g = porosity_profile({{0, 0, 0}}, {r}, {1}, box, 0.005, 2.5e-4);
  CHECK(g.solid_all == 0);
  CHECK(g.grid_solid[1] == Approx(p.solid[1]));
  // In a cylinder of radius 15 mm about the box's centre line: the slab over the disc's area.
  PorosityRegion cyl = box;
  cyl.radius = 0.015;
  const auto c = porosity_profile({{0, 0, 0}}, {r}, {0}, cyl, 0.005, 2.5e-4);
  CHECK(c.solid[2] == Approx(slab(r, 0, 0.005) / (kPi * 0.015 * 0.015 * 0.005)).epsilon(0.01));
}

TEST_CASE("porosity: a simple cubic packing is pi/6 solid in every whole-period slice", "[postproc][porosity]") {
  std::vector<Vec3> c;
  std::vector<double> r;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 4; ++k) {
        c.push_back({0.005 + 0.01 * a, 0.005 + 0.01 * b, 0.005 + 0.01 * k});
        r.push_back(0.005);
      }
  // Overlapping copies (a clump's members) add nothing: the union is measured.
  for (int k = 0; k < 4; ++k) {
    c.push_back({0.005, 0.005, 0.005 + 0.01 * k + 0.001});
    r.push_back(0.004);
  }
  const auto p = porosity_profile(c, r, std::vector<std::int8_t>(c.size(), 0), {0, 0.04, 0, 0.04, 0, 0.04}, 0.01, 2.5e-4);
  REQUIRE(p.solid.size() == 4);
  for (double s : p.solid)
    CHECK(s == Approx(kPi / 6).epsilon(0.005));
  CHECK(p.solid_all == Approx(kPi / 6).epsilon(0.005));
  // A region a hair taller than four slices: the sliver above holds no lattice point and the
  // profile ends with the fourth (it was refused as an empty region).
  const auto q = porosity_profile(c, r, std::vector<std::int8_t>(c.size(), 0), {0, 0.04, 0, 0.04, 0, 0.0401}, 0.01, 5e-4);
  CHECK(q.solid.size() == 4);
  CHECK(q.solid_all == Approx(kPi / 6).epsilon(0.01));
}

TEST_CASE("porosity: bad slices, voxels and regions are refused naming the value", "[postproc][porosity]") {
  const PorosityRegion box{0, 0.04, 0, 0.04, 0, 0.04};
  CHECK_THROWS_WITH(porosity_profile({}, {}, {}, box, 0, 1e-3), Contains("--slice"));
  CHECK_THROWS_WITH(porosity_profile({}, {}, {}, box, 0.01, -1e-3), Contains("--voxel") && Contains("-0.001"));
  CHECK_THROWS_WITH(porosity_profile({}, {}, {}, box, 0.01, 0.006), Contains("half the slice"));
  CHECK_THROWS_WITH(porosity_profile({}, {}, {}, {0, 0.04, 0, 0.04, 0.04, 0.01}, 0.01, 1e-3), Contains("empty"));
  PorosityRegion thin = box;
  thin.radius = 1e-5;
  CHECK_THROWS_WITH(porosity_profile({}, {}, {}, thin, 0.01, 1e-3), Contains("no lattice point"));
}

TEST_CASE("postproc porosity: a synthetic run's profile, the grid apart, and bad input", "[postproc][porosity][cli]") {
  // A cubic packing of 10 mm spheres 40 x 40 x 40 mm with a grid sphere in its gap at mid-height,
  // and a fixed sphere (a platen's) above it that is not the specimen.
  Frame f;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int k = 0; k < 4; ++k) {
        f.pos.push_back({0.005 + 0.01 * a, 0.005 + 0.01 * b, 0.005 + 0.01 * k});
        f.radius.push_back(0.005);
        f.flags.push_back(0);
      }
  f.pos.push_back({0.01, 0.01, 0.02});
  f.radius.push_back(0.002);
  f.flags.push_back(2);
  f.pos.push_back({0.02, 0.02, 0.06});
  f.radius.push_back(0.01);
  f.flags.push_back(1);
  f.time = 1;
  Series se;
  se.names = {"time [s]"};
  se.values = {0, 1};
  const auto dir = cli_dir() / "porosity";
  const auto run = (cli_dir() / "porosity_run.h5").string();
  write_run_file(run, {f}, se, {}, {"agg"});
  const std::string P = POSTPROC_EXE, o = " -q -o " + dir.string();
  const Run r = run_tool(P, "porosity " + run + o + " --slice 10mm --voxel 0.5mm");
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string csv = slurp(dir / "porosity.csv");
  CHECK_THAT(csv, Contains("solid_fraction [-]") && Contains("grid_solid_fraction [-]") && Contains("z 0..0.04 m"));
  CHECK(std::filesystem::exists(dir / "porosity.png"));
  // The region is the aggregate's extent: 4 slices, pi/6 each (the fixed sphere left out).
  std::istringstream in(csv);
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#' && line[0] != 'z') {
      std::vector<double> v;
      std::istringstream l(line);
      for (std::string cell; std::getline(l, cell, ',');)
        v.push_back(std::stod(cell));
      rows.push_back(v);
    }
  REQUIRE(rows.size() == 4);
  for (const auto& row : rows)
    CHECK(row[3] == Approx(kPi / 6).epsilon(0.01));
  CHECK(rows[0][5] == 0);
  CHECK(rows[1][5] + rows[2][5] > 0); // the grid sphere at 20 mm, in the slices either side
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"porosity " + run + " --voxel 6mm --slice 10mm", "--voxel"},
      {"porosity " + run + " --slice -5mm", "--slice"},
      {"porosity " + run + " --z-lo 50mm --z-hi 10mm", "empty"},
      {"porosity " + run + " --x-lo nan", "--x-lo"},
  };
  for (const auto& c : cases) {
    std::filesystem::remove_all(dir);
    const Run e = run_tool(P, c.args + o);
    INFO(c.args << " -> " << e.err);
    CHECK(e.code != 0);
    CHECK(lines(e.err) == 1);
    CHECK_THAT(e.err, Contains(c.expect));
    CHECK_FALSE(std::filesystem::exists(dir / "porosity.csv"));
  }
}
