// postproc on synthetic input with known answers (issue 6): roses recover a sampled anisotropy,
// a band of known thickness is measured within one slice, a grid under a prescribed field gives
// the analytic strains and rotations, the resistance split on a hand-built contact set sums
// exactly; and bad input is refused.
#include "cli_helpers.hpp"
#include "interlock/core/error.hpp"
#include "interlock/gridgen/generate.hpp"
#include "interlock/core/h5.hpp"
#include "interlock/core/specimen_io.hpp"
#include "interlock/postproc/fields.hpp"
#include "interlock/postproc/grid_analyses.hpp"
#include "interlock/postproc/resistance.hpp"
#include "interlock/postproc/roses.hpp"
#include "interlock/postproc/shear_band.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

using namespace interlock;
using namespace interlock::postproc;
using Catch::Matchers::Contains;

namespace {
constexpr double kPi = 3.14159265358979323846;

// 1e5 normals in the x-z plane with density 1 + a cos 2(theta - tc); forces f0 (1 + an cos 2(theta - tn)).
RoseInput sampled(double a, double tc, double f0, double an, double tn, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  RoseInput in;
  while (in.normal.size() < 100000) {
    const double th = 2 * kPi * u(rng);
    if (u(rng) * (1 + a) > 1 + a * std::cos(2 * (th - tc)))
      continue;
    in.normal.push_back({std::cos(th), 0, std::sin(th)});
    in.fn.push_back(f0 * (1 + an * std::cos(2 * (th - tn))));
  }
  return in;
}

Frame grid_frame(const Specimen& s, const std::function<Vec3(const Vec3&)>& field) {
  Frame f;
  for (size_t i = 0; i < s.spheres.size(); ++i) {
    f.pos.push_back(field(s.spheres.pos[i]));
    f.radius.push_back(s.spheres.radius[i]);
    f.flags.push_back(2);
  }
  for (size_t b = 0; b < s.bonds.size(); ++b) {
    f.bids.push_back(s.bonds.pair[b]);
    f.bclass.push_back(static_cast<std::int8_t>(s.bonds.cls[b]));
    f.bbroken.push_back(0);
    f.bstrain.push_back(0);
    f.bfn.push_back(0);
  }
  return f;
}

GridTags tags_of(const Specimen& s) {
  GridTags g;
  g.name = "g";
  g.tags = s.spheres.tag;
  for (const auto& j : s.junctions)
    g.junction_centre.push_back(j.centre);
  g.ribs = s.ribs;
  return g;
}

Specimen small_grid() {
  ParamSet p;
  gridgen::declare_grid_params(p);
  p.set("apertures-md", "3", "t");
  p.set("apertures-cmd", "2", "t");
  p.set("rib-width-mid", "8", "t"); // constant width: along-rib bonds parallel to the rib axis
  return gridgen::generate(gridgen::grid_spec(p));
}
} // namespace

TEST_CASE("a series is found by its whole name, not by a longer one it begins", "[postproc]") {
  Series se;
  se.names = {"time [s]", "triaxial.deviator_target [Pa]", "triaxial.deviator [Pa]"};
  se.values = {0, 10, 1, 1, 20, 2};
  CHECK(se.full_name("triaxial.deviator", "run") == "triaxial.deviator [Pa]");
  CHECK(se.column("triaxial.deviator", "run") == std::vector<double>{1, 2});
  CHECK(se.full_name("triaxial.deviator_target [Pa]", "run") == "triaxial.deviator_target [Pa]");
  CHECK_THROWS_WITH(se.column("triaxial.dev", "run"), Contains("triaxial.dev") && Contains("no such series"));
}

TEST_CASE("roses recover a sampled anisotropy: a = 0.4, theta_c = 30 deg", "[postproc][roses]") {
  const auto in = sampled(0.4, 30 * kPi / 180, 10, 0.3, 50 * kPi / 180, 1);
  const RoseFit r = fit_roses(in, "xz", 10);
  CHECK(r.ac == Approx(0.4).margin(0.01));
  CHECK(r.theta_c * 180 / kPi == Approx(30).margin(1.0));
  CHECK(r.an == Approx(0.3).margin(0.01));
  CHECK(r.theta_n * 180 / kPi == Approx(50).margin(1.0));
  CHECK(r.f0 == Approx(10).epsilon(0.01));
  // Frequencies integrate to one over the circle.
  double s = 0;
  for (double v : r.frequency)
    s += v * 2 * kPi / r.frequency.size();
  CHECK(s == Approx(1.0).epsilon(1e-9));
  // Fabric tensor of planar normals: trace 1, phi_yy = 0, phi_xx - phi_zz = (a/2) cos 2 theta_c.
  CHECK(r.fabric[0][0] + r.fabric[1][1] + r.fabric[2][2] == Approx(1.0));
  CHECK(r.fabric[1][1] == Approx(0.0).margin(1e-12));
  CHECK(r.fabric[0][0] - r.fabric[2][2] == Approx(0.2 * std::cos(60 * kPi / 180)).margin(0.01));
  CHECK_THROWS_WITH(fit_roses(in, "xq", 10), Contains("--plane"));
  CHECK_THROWS_WITH(fit_roses(in, "xz", 7), Contains("--bin"));
  CHECK_THROWS_WITH(fit_roses(RoseInput{}, "xz", 10), Contains("no contacts"));
}

TEST_CASE("a shear band of known thickness is measured within one slice", "[postproc][band]") {
  // Displacement 0 below z = 0.08 m, linear to 10 mm at z = 0.14 m, constant above; grid at 0.1 m.
  BandInput in;
  for (int k = 0; k < 4000; ++k) {
    const double z = 0.2 * (k + 0.5) / 4000;
    in.z.push_back(z);
    in.dx.push_back(z < 0.08 ? 0.0 : z > 0.14 ? 0.01 : 0.01 * (z - 0.08) / 0.06);
  }
  const double slice = 0.004;
  const BandResult b = shear_band(in, 0.1, slice, 0.02, 1e-3, "mm");
  CHECK(b.lower == Approx(80).margin(slice * 1e3));
  CHECK(b.upper == Approx(140).margin(slice * 1e3));
  CHECK(b.thickness == Approx(60).margin(slice * 1e3));
  // A threshold above any curvature: no crossing, a clear error.
  CHECK_THROWS_WITH(shear_band(in, 0.1, slice, 1e6, 1e-3, "mm"), Contains("--threshold") && Contains("no band edge"));
}

TEST_CASE("a grid under a prescribed field: analytic rib strains, junction strains, rotations",
          "[postproc][grid]") {
  const Specimen s = small_grid();
  const GridTags g = tags_of(s);
  const Frame f0 = grid_frame(s, [](const Vec3& p) { return p; });
  // u_x = k x^2 / 2: the strain of a bond along x is k x_mid (exact for the chord).
  const double k = 0.2; // 1/m
  const Frame f = grid_frame(s, [&](const Vec3& p) { return Vec3{p[0] + 0.5 * k * p[0] * p[0], p[1], p[2]}; });
  const auto rows = rib_strain(g, f0, f, Family::MD);
  REQUIRE(rows.size() > 50);
  for (const auto& r : rows)
    CHECK(r.strain == Approx(k * r.x0).margin(1e-9));
  CHECK(std::any_of(rows.begin(), rows.end(), [](const auto& r) { return r.place == "edge"; }));
  const auto js = junction_strain(g, f0, f, Family::MD);
  for (const auto& r : js)
    CHECK(r.strain == Approx(k * r.x0).epsilon(1e-3)); // junction centroids: exact to centroid shifts
  // A rigid rotation by 2 degrees about z: every rib turns 2 degrees in plane.
  const double phi = 2 * kPi / 180;
  const Frame rot = grid_frame(s, [&](const Vec3& p) {
    return Vec3{std::cos(phi) * p[0] - std::sin(phi) * p[1], std::sin(phi) * p[0] + std::cos(phi) * p[1], p[2]};
  });
  for (const auto& r : rib_rotation(g, f0, rot)) {
    CHECK(r.in_plane_deg == Approx(2.0).epsilon(1e-6));
    CHECK(std::abs(r.out_of_plane_deg) < 1e-9);
  }
  // Transverse-rib spheres moved along x by 3 mm x 4u(1-u) (u from the tags: 0 and 1 at the
  // junction centres), junctions fixed: the deflection is 3 mm x max 4u(1-u) over the rib.
  Frame bent = f0;
  std::map<int, double> peak;
  for (size_t i = 0; i < s.spheres.size(); ++i) {
    const auto& t = s.spheres.tag[i];
    if (t.kind == ElementKind::Rib && t.family == Family::CMD) {
      const double w = 4 * t.u * (1 - t.u);
      bent.pos[i][0] += 0.003 * w;
      peak[t.element] = std::max(peak[t.element], w);
    }
  }
  int checked = 0;
  for (const auto& r : rib_rotation(g, f0, bent))
    if (r.family == Family::CMD) {
      CHECK(r.deflection == Approx(0.003 * peak[r.rib]).epsilon(1e-9));
      ++checked;
    } else {
      CHECK(r.deflection == Approx(0.0).margin(1e-12));
    }
  CHECK(checked > 0);
}

TEST_CASE("resistance split on a hand-built contact set sums and matches hand calculation",
          "[postproc][resistance]") {
  // Spheres 0, 1: transverse-rib spheres; 2, 3, 4: aggregate.
  Frame f;
  f.flags = {2, 2, 0, 0, 0};
  f.pos.assign(5, Vec3{0, 0, 0});
  std::vector<char> rib = {1, 1, 0, 0, 0};
  auto contact = [&](int a, int b, Vec3 n, double fn, Vec3 fs) {
    f.cids.push_back({a, b});
    f.ckind.push_back(0);
    f.cnormal.push_back(n);
    f.cfn.push_back(fn);
    f.cfs.push_back(fs);
    f.cpoint.push_back({0, 0, 0});
  };
  const double c30 = std::cos(30 * kPi / 180), s30 = std::sin(30 * kPi / 180);
  contact(0, 2, {c30, 0, s30}, 10, {0, 0, 0});   // leading face, 30 deg: counts
  contact(3, 1, {-1, 0, 0}, 6, {0, 0, 1});       // normal 3 -> 1 is -x: grid -> particle is +x: counts
  contact(0, 4, {0, 0, 1}, 8, {1, 0, 0});        // 90 deg from x: not passive
  contact(2, 3, {1, 0, 0}, 5, {0, 0, 0});        // aggregate-aggregate: ignored
  // PR_g = -sum f_x on the grid: contact 1: force on particle 2 is 10 n -> on grid -10 c30;
  // contact 2: force on grid (second body 1) is 6 (-1) -> f_x on grid = -6.
  const Resistance r = resistance(f, rib, 55 * kPi / 180, 20.0, 50.0);
  CHECK(r.passive_contacts == 2);
  CHECK(r.pr_g == Approx(10 * c30 + 6));
  CHECK(r.fr_gs == Approx(20.0 - (10 * c30 + 6)));
  CHECK(r.fr_s == Approx(30.0));
  CHECK(r.pr_g + r.fr_gs + r.fr_s == Approx(r.total));
}

TEST_CASE("postproc command line: a synthetic run, every analysis writes its files, bad input", "[postproc][cli]") {
  const Specimen s = small_grid();
  std::vector<Frame> frames = {grid_frame(s, [](const Vec3& p) { return p; }),
                               grid_frame(s, [](const Vec3& p) { return Vec3{p[0] * 1.01, p[1], p[2]}; })};
  // Add aggregate spheres with contacts on the second frame and a displacement profile.
  for (auto& fr : frames) {
    for (int k = 0; k < 200; ++k) {
      fr.pos.push_back({0.01 * (k % 10), 0.05, 0.002 * k});
      fr.radius.push_back(0.002);
      fr.flags.push_back(0);
    }
  }
  const int n = static_cast<int>(s.spheres.size());
  for (int k = 0; k < 200; ++k) {
    const double z = 0.002 * k;
    frames[1].pos[n + k][0] += z < 0.1 ? 0.0 : z > 0.3 ? 0.01 : 0.01 * (z - 0.1) / 0.2;
    const double th = 0.3 * k;
    frames[1].cids.push_back({n + k, n + (k + 1) % 200});
    frames[1].ckind.push_back(0);
    frames[1].cnormal.push_back({std::cos(th), 0, std::sin(th)});
    frames[1].cfn.push_back(1 + 0.1 * k);
    frames[1].cfs.push_back({0, 0, 0});
    frames[1].cpoint.push_back({0, 0, z});
  }
  for (auto& fr : frames) {
    fr.wpoint = {{0, 0, 0}};
    fr.wforce = {{0, 0, 0}};
  }
  frames[1].time = 1;
  Series se;
  se.names = {"time [s]", "grid.g.clamp_fx [N]", "box.fx [N]"};
  se.values = {0, 0, 0, 1, 5, 12};
  const auto dir = cli_dir() / "pp";
  const auto run = (dir.parent_path() / "synthetic_run.h5").string();
  write_run_file(run, frames, se, {tags_of(s)}, {"agg"});
  const std::string P = POSTPROC_EXE;
  const std::string o = " -q -o " + dir.string();
  for (const std::string a : {"rib-strain", "junction-strain", "rib-rotation", "roses"}) {
    const Run r = run_tool(P, a + " " + run + o);
    INFO(a << ": " << r.err);
    CHECK(r.code == 0);
  }
  CHECK(run_tool(P, "shear-band " + run + o + " --slice 10mm --grid-z 0.2 --threshold 0.001").code == 0);
  CHECK(run_tool(P, "resistance " + run + o + " --total-series box.fx").code == 0);
  CHECK(run_tool(P, "curves " + run + o + " --x time --y box.fx").code == 0);
  for (const char* f : {"rib_strain.csv", "rib_strain.png", "junction_strain.csv", "rib_rotation.csv",
                        "roses.csv", "roses.png", "shear_band.csv", "shear_band.png", "resistance.csv",
                        "curve.csv", "curve.png"})
    CHECK(std::filesystem::exists(dir / f));
  // Every table has units in its header.
  const std::string head = slurp(dir / "resistance.csv");
  CHECK_THAT(head, Contains("PR_g [N]") && Contains("time [s]"));
  // Bad input: one line, non-zero.
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"roses /nonexistent/run.h5", "/nonexistent/run.h5"},
      {"roses " + run + " --frame 9", "no such frame"},
      {"roses " + run + " --frame 0", "no contacts"},
      {"curves " + run + " --x time --y nosuch", "nosuch"},
      {"shear-band " + run + " --grid-z 0.2 --threshold 1e9", "no band edge"},
      {"roses " + run + " --plane ab", "--plane"},
      {"report " + run, "/report"},
  };
  for (const auto& c : cases) {
    const Run r = run_tool(P, c.args + o);
    INFO(c.args << " -> " << r.err);
    CHECK(r.code != 0);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(c.expect));
  }
  // A run without grid tags: the grid analyses say so.
  const auto bare = (dir.parent_path() / "bare_run.h5").string();
  write_run_file(bare, frames, se, {}, {"agg"});
  const Run g = run_tool(P, "rib-strain " + bare + o);
  CHECK(g.code != 0);
  CHECK_THAT(g.err, Contains("no grid tags"));
}

TEST_CASE("postproc --stage on a protocol-like run: measured over the stage, a grid inserted later",
          "[postproc][cli]") {
  // Frame 0: 200 aggregate spheres, no grid yet; frame 1 closes stage "prep" (the aggregate
  // shifted 50 mm along x, the grid inserted after it, ids 200...); frame 2 closes stage "shear"
  // (the aggregate above z = 0.1 m sheared by up to 10 mm, the grid stretched 1 % along x).
  const Specimen s = small_grid();
  const int na = 200;
  std::vector<Frame> frames(3);
  for (int q = 0; q < 3; ++q) {
    for (int k = 0; k < na; ++k) {
      const double z = 0.002 * k;
      const double shear = q < 2 ? 0.0 : z < 0.1 ? 0.0 : z > 0.3 ? 0.01 : 0.01 * (z - 0.1) / 0.2;
      frames[q].pos.push_back({0.01 * (k % 10) + (q > 0 ? 0.05 : 0.0) + shear, 0.05, z});
      frames[q].radius.push_back(0.002);
      frames[q].flags.push_back(0);
    }
    if (q > 0) {
      Frame g = grid_frame(s, [&](const Vec3& p) { return q < 2 ? p : Vec3{p[0] * 1.01, p[1], p[2]}; });
      frames[q].pos.insert(frames[q].pos.end(), g.pos.begin(), g.pos.end());
      frames[q].radius.insert(frames[q].radius.end(), g.radius.begin(), g.radius.end());
      frames[q].flags.insert(frames[q].flags.end(), g.flags.begin(), g.flags.end());
      for (auto b : g.bids)
        frames[q].bids.push_back({b[0] + na, b[1] + na});
      frames[q].bclass = g.bclass, frames[q].bbroken = g.bbroken, frames[q].bstrain = g.bstrain, frames[q].bfn = g.bfn;
    }
    frames[q].time = q;
    frames[q].wpoint = {{0, 0, 0}};
    frames[q].wforce = {{0, 0, 0}};
  }
  GridTags tags = tags_of(s);
  tags.first_id = na;
  Series se;
  se.names = {"time [s]", "stage [-]", "box.fx [N]", "grid.g.clamp_fx [N]"};
  se.stages = {"prep", "shear"};
  se.values = {0, 0, 0, 0, 0.5, 0, 0, 0, 1, 0, 0, 0, 1.5, 1, 6, 2, 2, 1, 12, 4};
  const auto dir = cli_dir() / "pp-stage";
  const auto run = (cli_dir() / "staged_run.h5").string();
  write_run_file(run, frames, se, {tags}, {"agg"});
  const std::string P = POSTPROC_EXE, o = " -q -o " + dir.string();
  auto column = [&](const std::string& file, size_t c) {
    std::vector<double> v;
    std::istringstream in(slurp(dir / file));
    for (std::string l; std::getline(in, l);) {
      if (l.empty() || l[0] == '#' || !std::isdigit(static_cast<unsigned char>(l[0])) && l[0] != '-')
        continue;
      std::istringstream row(l);
      std::string x;
      for (size_t k = 0; k <= c && std::getline(row, x, ','); ++k)
        if (k == c)
          v.push_back(std::stod(x));
    }
    return v;
  };

  // The shear band over the shear stage: the profile runs from 0 (below) to 10 mm (above), the
  // preparation's 50 mm left out; measured from frame 0 it would carry them.
  REQUIRE(run_tool(P, "shear-band " + run + o + " --stage shear --slice 10mm --grid-z 0.2 --threshold 0.001").code == 0);
  const auto dx = column("shear_band.csv", 1);
  REQUIRE(dx.size() > 10);
  CHECK(*std::min_element(dx.begin(), dx.end()) == Approx(0).margin(1e-9));
  CHECK(*std::max_element(dx.begin(), dx.end()) == Approx(10).margin(0.2));
  CHECK_THAT(slurp(dir / "shear_band.csv"), Contains("against frame 1 at t = 1 s"));
  REQUIRE(run_tool(P, "shear-band " + run + o + " --slice 10mm --grid-z 0.2 --threshold 0.001").code == 0);
  const auto dx0 = column("shear_band.csv", 1);
  CHECK(*std::min_element(dx0.begin(), dx0.end()) == Approx(50).margin(1e-6));

  // The grid's strain over the stage: 1 % along MD; from frame 0 (no grid yet) a clear refusal.
  REQUIRE(run_tool(P, "rib-strain " + run + o + " --stage shear").code == 0);
  for (double e : column("rib_strain.csv", 3))
    CHECK(e == Approx(0.01).margin(1e-9));
  const Run early = run_tool(P, "rib-strain " + run + o);
  CHECK(early.code != 0);
  CHECK(lines(early.err) == 1);
  CHECK_THAT(early.err, Contains("frame") && Contains("no grid 'g' yet") && Contains("--stage"));

  // Resistance over the stage's frames (1 and 2); without --stage over the frames that hold the grid.
  REQUIRE(run_tool(P, "resistance " + run + o + " --stage shear --total-series box.fx").code == 0);
  CHECK(column("resistance.csv", 0) == std::vector<double>{1, 2});
  CHECK(column("resistance.csv", 4) == std::vector<double>{0, 12});
  REQUIRE(run_tool(P, "resistance " + run + o + " --total-series box.fx").code == 0);
  CHECK(column("resistance.csv", 0) == std::vector<double>{1, 2});

  // Bad stages and frames: one line naming them.
  const std::pair<std::string, std::string> bad[] = {
      {"shear-band " + run + " --stage nosuch", "nosuch"},
      {"shear-band " + run + " --stage nosuch", "prep, shear"},
      {"rib-strain " + run + " --stage shear --frame 0", "before the stage's first frame 1"},
  };
  for (const auto& [args, expect] : bad) {
    const Run r = run_tool(P, args + o);
    INFO(args << " -> " << r.err);
    CHECK(r.code != 0);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains(expect));
  }
}

TEST_CASE("fields: displacement and rotation on a section plane, wall force against height",
          "[postproc][fields]") {
  Frame f0, f;
  for (int k = 0; k < 100; ++k) {
    const Vec3 p{0.01 * (k % 10), (k < 50 ? 0.0 : 0.2), 0.01 * (k / 10)};
    f0.pos.push_back(p);
    f.pos.push_back({p[0] + 0.001 * p[2], p[1], p[2] - 0.0005});
    f0.rot.push_back({0, 0.1, 0});
    f.rot.push_back({0, 0.1 + 2 * p[2], 0});
  }
  const auto rows = section_displacement(f0, f, 0.0, 0.01);
  CHECK(rows.size() == 50);
  for (const auto& r : rows) {
    CHECK(r.dx == Approx(0.001 * r.z).margin(1e-15));
    CHECK(r.dz == Approx(-0.0005));
    CHECK(r.rot_y == Approx(2 * r.z).margin(1e-12));
  }
  CHECK_THROWS_WITH(section_displacement(f0, f, 0.1, 0.01), Contains("no sphere within"));
  // Wall contacts: forces 1..10 N at heights 0.005..0.095 m, 0.02 m bins.
  Frame w;
  w.wpoint = {{0, 0, 0}};
  for (int k = 0; k < 10; ++k) {
    w.cids.push_back({k, 0});
    w.ckind.push_back(1);
    w.cpoint.push_back({0, 0, 0.005 + 0.01 * k});
    w.cfn.push_back(k + 1.0);
  }
  const auto bins = wall_force_profile(w, 0, 0.02);
  REQUIRE(bins.size() == 5);
  CHECK(bins[0].force == Approx(1 + 2));
  CHECK(bins[4].force == Approx(9 + 10));
  CHECK_THROWS_WITH(wall_force_profile(w, 3, 0.02), Contains("--wall"));
}

TEST_CASE("a run file without its series group is refused naming the group", "[postproc][errors]") {
  const auto p = (cli_dir() / "no_series.h5").string();
  {
    H5File f = H5File::create(p);
    write_provenance(f, "interlock.run", Provenance{"t", "0", "t", ""});
  }
  const Run r = run_tool(POSTPROC_EXE, "curves " + p + " --x time --y x -q -o " + (cli_dir() / "ns").string());
  CHECK(r.code != 0);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("missing group /series"));
}

TEST_CASE("a run whose frame numbering has a gap is read from the frames it holds", "[postproc]") {
  // A run killed before its frames were flushed (docs/formats.md) can lack its first frames.
  const auto p = (cli_dir() / "gap.h5").string();
  std::vector<Frame> frames(4);
  for (size_t k = 0; k < frames.size(); ++k) {
    frames[k].time = 0.5 * static_cast<double>(k);
    frames[k].pos = {{0.01 * static_cast<double>(k), 0, 0}};
    frames[k].radius = {0.005};
    frames[k].flags = {0};
  }
  Series s;
  s.names = {"time [s]"};
  s.values = {0, 1.5};
  write_run_file(p, frames, s, {}, {"agg"});
  {
    H5File f = H5File::open_rw(p);
    f.remove("/frames/000000");
    f.remove("/frames/000002");
  }
  const RunFile r(p);
  REQUIRE(r.frames() == 2);
  CHECK(r.frame_time(0) == 0.5);
  CHECK(r.frame(1).time == 1.5);
  CHECK(r.frame(1).pos[0][0] == Approx(0.03));
  CHECK(r.frame_at(1.4) == 1);
  CHECK_THROWS_WITH(r.frame(2), Contains("the run has 2"));
}
