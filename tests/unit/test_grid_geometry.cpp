#include "grid_helpers.hpp"
#include "interlock/core/error.hpp"
#include "interlock/gridgen/generate.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <set>

using namespace interlock;
using namespace interlock::gridgen;
using Catch::Matchers::Contains;

TEST_CASE("biaxial layout: junction and rib counts, pitch, apertures", "[gridgen][geometry]") {
  const auto g = spec_with({{"aperture", "65"}, {"apertures-md", "4"}, {"apertures-cmd", "3"}});
  const Layout l = make_layout(g);
  CHECK(l.junctions.size() == 5 * 4);
  CHECK(l.ribs.size() == 4 * 4 + 3 * 5);
  CHECK(l.apertures == 12);
  CHECK(l.plan_area == Approx(4 * 0.065 * 3 * 0.065));
  for (const auto& r : l.ribs) {
    const double len = std::hypot(r.end[0] - r.start[0], r.end[1] - r.start[1]);
    CHECK(len == Approx(0.065));
    if (r.family == Family::MD)
      CHECK(std::abs(r.end[1] - r.start[1]) < 1e-12);
    else
      CHECK(std::abs(r.end[0] - r.start[0]) < 1e-12);
  }
}

TEST_CASE("rectangular apertures take separate MD and CMD pitches", "[gridgen][geometry]") {
  const auto g = spec_with({}, "seed004-rect46x64");
  const Layout l = make_layout(g);
  for (const auto& r : l.ribs) {
    const double len = std::hypot(r.end[0] - r.start[0], r.end[1] - r.start[1]);
    CHECK(len == Approx(r.family == Family::MD ? 0.046 : 0.064));
  }
}

TEST_CASE("triaxial layout: three families at 60 degrees, hexagon pitch = 2 x rib pitch",
          "[gridgen][geometry]") {
  const auto g = spec_with({{"type", "triaxial"}, {"aperture", "75"}, {"apertures-md", "4"},
                            {"apertures-cmd", "3"}});
  const Layout l = make_layout(g);
  CHECK(g.rib_pitch() == Approx(0.075 * std::sqrt(3.0) / 2)); // 64.95 mm
  CHECK(l.apertures == 20);
  std::set<int> angles;
  for (const auto& r : l.ribs) {
    const double len = std::hypot(r.end[0] - r.start[0], r.end[1] - r.start[1]);
    CHECK(len == Approx(0.075));
    double a = std::atan2(r.end[1] - r.start[1], r.end[0] - r.start[0]) * 180 / M_PI;
    angles.insert(static_cast<int>(std::lround(a)));
  }
  CHECK(angles == std::set<int>{-30, 30, 90});
  const Specimen s = generate(g);
  double rib_pitch = 0, hex = 0;
  for (const auto& [k, v] : s.checks) {
    if (k == "rib_pitch [m]")
      rib_pitch = v;
    if (k == "hexagon_pitch [m]")
      hex = v;
  }
  CHECK(rib_pitch == Approx(g.rib_pitch()).epsilon(1e-9));
  CHECK(hex == Approx(2 * rib_pitch).epsilon(1e-9));
  // Area of 20 triangles of side 75 mm: 487 cm2 (seed 002, with its unit corrected).
  CHECK(l.apertures * std::sqrt(3.0) / 4 * 0.075 * 0.075 == Approx(0.0487).epsilon(1e-3));
}

TEST_CASE("spheres follow the rib taper and stay inside the rib width", "[gridgen][geometry]") {
  const auto g = spec_with({{"aperture", "40"}, {"rib-width-junction", "8"},
                            {"rib-width-mid", "4"}, {"apertures-md", "2"}, {"apertures-cmd", "2"}});
  const Layout l = make_layout(g);
  const Spheres s = place_spheres(g, l);
  double r_near_mid = 0, r_near_junction = 1;
  double min_u = 1, max_u = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const auto& t = s.tag[i];
    if (t.kind != ElementKind::Rib || t.element != 0)
      continue;
    const Rib& r = l.ribs[0];
    const double y = s.pos[i][1] - r.start[1];
    // Lateral extent never exceeds the local half width.
    const double L = 0.040, h = junction_half(g);
    const double xi = std::clamp((t.u * L - h) / (L - 2 * h), 0.0, 1.0);
    CHECK(std::abs(y) + s.radius[i] <= rib_width(g, xi) / 2 + 1e-4);
    if (std::abs(t.u - 0.5) < 0.03)
      r_near_mid = std::max(r_near_mid, s.radius[i]);
    r_near_junction = std::min(r_near_junction, t.u < 0.2 ? s.radius[i] : 1.0);
    min_u = std::min(min_u, t.u);
    max_u = std::max(max_u, t.u);
  }
  CHECK(r_near_mid == Approx(0.004 / 6).epsilon(0.05));
  CHECK(r_near_junction == Approx(0.008 / 6).epsilon(0.12));
  CHECK(min_u > 0.0);
  CHECK(max_u < 1.0);
  CHECK(min_u < 0.15);
  CHECK(max_u > 0.85);
}

TEST_CASE("the grid is mirror-symmetric about its centre lines", "[gridgen][geometry]") {
  for (const std::string type : {"biaxial", "triaxial"}) {
    const auto g = spec_with({{"type", type}, {"aperture", "65"}, {"apertures-md", "2"},
                              {"apertures-cmd", "2"}});
    const Layout l = make_layout(g);
    const Spheres s = place_spheres(g, l);
    double xmax = 0, ymax = 0;
    for (const auto& j : l.junctions) {
      xmax = std::max(xmax, j.centre[0]);
      ymax = std::max(ymax, j.centre[1]);
    }
    std::multiset<std::array<long, 4>> a, mx, my;
    auto q = [](double v) { return std::lround(v * 1e7); };
    for (size_t i = 0; i < s.size(); ++i) {
      const auto& p = s.pos[i];
      a.insert({q(p[0]), q(p[1]), q(p[2]), q(s.radius[i])});
      mx.insert({q(xmax - p[0]), q(p[1]), q(p[2]), q(s.radius[i])});
      my.insert({q(p[0]), q(ymax - p[1]), q(p[2]), q(s.radius[i])});
    }
    INFO(type);
    CHECK(a == mx);
    if (type == "biaxial")
      CHECK(a == my);
  }
}

TEST_CASE("clamp stubs, clamp tags and trimmed transverse ribs", "[gridgen][tags]") {
  const auto g = spec_with({{"apertures-md", "3"}, {"apertures-cmd", "2"},
                            {"clamp-length", "20"}, {"trim-transverse", "back"}});
  const Layout l = make_layout(g);
  int stubs = 0, cmd_last = 0;
  for (const auto& r : l.ribs) {
    stubs += r.junction_a < 0;
    if (r.family == Family::CMD && std::abs(r.start[0] - 3 * 0.065) < 1e-9)
      ++cmd_last;
  }
  CHECK(stubs == 3);
  CHECK(cmd_last == 0);
  CHECK(l.apertures == 3 * 2 - 2);
  const Specimen sp = generate(g);
  for (size_t i = 0; i < sp.spheres.size(); ++i) {
    const auto& t = sp.spheres.tag[i];
    const auto& p = sp.spheres.pos[i];
    if (p[0] < -g.junction_size / 2 - 1e-9)
      CHECK(t.clamp); // everything in front of the first junction column is in the clamp
    if (t.clamp)
      CHECK(p[0] < g.junction_size / 2 + 1e-9);
  }
}

TEST_CASE("bad geometry is refused with the key and value named", "[gridgen][errors]") {
  CHECK_THROWS_WITH(spec_with({{"aperture", "10"}, {"rib-width-junction", "12"}}),
                    Contains("rib-width-junction") && Contains("'12'") &&
                        Contains("no aperture"));
  CHECK_THROWS_WITH(spec_with({{"type", "triaxial"}, {"aperture", "20"},
                               {"rib-width-junction", "12"}}),
                    Contains("too wide"));
  CHECK_THROWS_WITH(spec_with({{"type", "triaxial"}, {"pitch-md", "40"}}),
                    Contains("pitch-md"));
  CHECK_THROWS_WITH(spec_with({{"apertures-md", "0"}}), Contains("apertures-md"));
  CHECK_THROWS_WITH(spec_with({{"length", "30"}}), Contains("length") && Contains("'30'"));
  CHECK_THROWS_WITH(spec_with({{"bond.md.soft-eps2", "0.01"}}), Contains("soft-eps2"));
  CHECK_THROWS_WITH(spec_with({}, "nosuch"), Contains("unknown preset") && Contains("nosuch"));
}

TEST_CASE("extent by length and width", "[gridgen][geometry]") {
  const auto g = spec_with({{"length", "1000"}, {"width", "1000"}, {"aperture", "65"}});
  CHECK(g.n_md == 15);
  CHECK(g.n_cmd == 15);
}
