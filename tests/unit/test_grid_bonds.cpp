#include "grid_helpers.hpp"
#include "interlock/core/neighbours.hpp"
#include "interlock/gridgen/checks.hpp"
#include "interlock/gridgen/generate.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>

using namespace interlock;
using namespace interlock::gridgen;

namespace {
double dist(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]); }
} // namespace

TEST_CASE("cell-grid close pairs equal the all-pairs answer", "[neighbours]") {
  const auto g = spec_with({{"apertures-md", "2"}, {"apertures-cmd", "1"}, {"layers", "2"}});
  const Spheres s = place_spheres(g, make_layout(g));
  const auto fast = close_pairs(s.pos, s.radius, 0.75e-3);
  std::vector<std::array<std::int32_t, 2>> slow;
  for (size_t i = 0; i < s.size(); ++i)
    for (size_t j = i + 1; j < s.size(); ++j)
      if (dist(s.pos[i], s.pos[j]) - s.radius[i] - s.radius[j] < 0.75e-3)
        slow.push_back({static_cast<int>(i), static_cast<int>(j)});
  CHECK(fast == slow);
  CHECK(fast.size() > s.size());
}

TEST_CASE("bonds respect the gap, stay within an element and never span an aperture",
          "[gridgen][bonds]") {
  for (const std::string type : {"biaxial", "triaxial"}) {
    INFO(type);
    const auto g = spec_with({{"type", type}, {"apertures-md", "2"}, {"apertures-cmd", "2"},
                              {"layers", "2"}, {"rib-thickness", "3"}});
    const Specimen sp = generate(g);
    REQUIRE(sp.bonds.size() > 0);
    for (size_t b = 0; b < sp.bonds.size(); ++b) {
      const auto [i, j] = sp.bonds.pair[b];
      const auto& ti = sp.spheres.tag[i];
      const auto& tj = sp.spheres.tag[j];
      CHECK(sp.bonds.d0[b] - sp.spheres.radius[i] - sp.spheres.radius[j] < g.bond_gap);
      CHECK(sp.bonds.d0[b] == Approx(dist(sp.spheres.pos[i], sp.spheres.pos[j])));
      if (ti.kind == tj.kind) {
        CHECK(ti.element == tj.element);
      } else {
        const auto& rib = sp.ribs[ti.kind == ElementKind::Rib ? ti.element : tj.element];
        const int jun = ti.kind == ElementKind::Junction ? ti.element : tj.element;
        CHECK((rib.junction_a == jun || rib.junction_b == jun));
      }
      // A bond is short: it never crosses an aperture (pitch 65 mm).
      CHECK(sp.bonds.d0[b] < 0.01);
    }
  }
}

TEST_CASE("bond classes by direction relative to the rib", "[gridgen][bonds]") {
  const auto g = spec_with({{"apertures-md", "1"}, {"apertures-cmd", "1"}, {"layers", "2"},
                            {"rib-thickness", "3"}});
  const Specimen sp = generate(g);
  std::map<BondClass, int> seen;
  for (size_t b = 0; b < sp.bonds.size(); ++b) {
    const auto [i, j] = sp.bonds.pair[b];
    const auto& ti = sp.spheres.tag[i];
    const auto& tj = sp.spheres.tag[j];
    const auto c = sp.bonds.cls[b];
    ++seen[c];
    if (ti.kind == ElementKind::Junction && tj.kind == ElementKind::Junction) {
      CHECK(c == BondClass::Junction);
      continue;
    }
    if (ti.kind == ElementKind::Rib && tj.kind == ElementKind::Rib) {
      const bool same_station = std::abs(ti.u - tj.u) < 1e-12;
      const Family f = ti.family;
      if (same_station && ti.layer == tj.layer)
        CHECK(c == BondClass::CrossRib);
      if (same_station && ti.lateral == tj.lateral && ti.layer != tj.layer)
        CHECK(c == BondClass::Vertical);
      if (!same_station && ti.lateral == tj.lateral && ti.layer == tj.layer)
        CHECK(c == (f == Family::MD ? BondClass::AlongMD : BondClass::AlongCMD));
    }
  }
  CHECK(seen[BondClass::AlongMD] > 0);
  CHECK(seen[BondClass::AlongCMD] > 0);
  CHECK(seen[BondClass::CrossRib] > 0);
  CHECK(seen[BondClass::Vertical] > 0);
  CHECK(seen[BondClass::Junction] > 0);
  CHECK(seen[BondClass::AlongDiag] == 0);
  const Specimen tri = generate(spec_with({{"type", "triaxial"}, {"apertures-md", "1"},
                                           {"apertures-cmd", "1"}}));
  int diag = 0;
  for (auto c : tri.bonds.cls)
    diag += c == BondClass::AlongDiag;
  CHECK(diag > 0);
}

TEST_CASE("tags: u runs 0..1 between the junctions, edges and layers", "[gridgen][tags]") {
  const auto g = spec_with({{"apertures-md", "1"}, {"apertures-cmd", "1"}, {"layers", "2"},
                            {"across", "3"}});
  const Specimen sp = generate(g);
  for (size_t i = 0; i < sp.spheres.size(); ++i) {
    const auto& t = sp.spheres.tag[i];
    if (t.kind == ElementKind::Junction) {
      CHECK(t.u == -1.0);
      CHECK(t.family == Family::None);
      continue;
    }
    const Rib& r = sp.ribs[t.element];
    CHECK(t.family == r.family);
    // u is the projection on the rib axis, from junction_a to junction_b.
    const double L = std::hypot(r.end[0] - r.start[0], r.end[1] - r.start[1]);
    const double s = ((sp.spheres.pos[i][0] - r.start[0]) * (r.end[0] - r.start[0]) +
                      (sp.spheres.pos[i][1] - r.start[1]) * (r.end[1] - r.start[1])) / L;
    CHECK(t.u == Approx(s / L));
    CHECK(t.edge == (t.lateral == 0 || t.lateral == 2));
    CHECK((t.layer == Layer::Top) == (sp.spheres.pos[i][2] > 0));
    CHECK((t.layer == Layer::Bottom) == (sp.spheres.pos[i][2] < 0));
  }
}

namespace {
// A straight MD chain between two junction spheres at x = 0 and x = L: n bonds of touching
// spheres of radius r.
Specimen chain(int nbonds, double r, double emod) {
  Specimen sp;
  Layout l;
  const double L = 2 * r * nbonds;
  l.junctions = {Junction{{0, 0, 0}}, Junction{{L, 0, 0}}};
  Rib rib;
  rib.family = Family::MD;
  rib.junction_a = 0;
  rib.junction_b = 1;
  rib.start = {0, 0, 0};
  rib.end = {L, 0, 0};
  sp.ribs = {rib};
  sp.junctions = l.junctions;
  for (int k = 0; k <= nbonds; ++k) {
    SphereTags t;
    t.kind = (k == 0 || k == nbonds) ? ElementKind::Junction : ElementKind::Rib;
    t.element = k == 0 ? 0 : k == nbonds ? 1 : 0;
    t.family = t.kind == ElementKind::Rib ? Family::MD : Family::None;
    t.u = t.kind == ElementKind::Rib ? static_cast<double>(k) / nbonds : -1;
    sp.spheres.add({2 * r * k, 0, 0}, r, t);
  }
  for (int k = 0; k < nbonds; ++k) {
    sp.bonds.pair.push_back({k, k + 1});
    sp.bonds.cls.push_back(BondClass::AlongMD);
    sp.bonds.d0.push_back(2 * r);
  }
  sp.bond_params[static_cast<int>(BondClass::AlongMD)].emod = emod;
  return sp;
}
Layout layout_of(const Specimen& sp) {
  Layout l;
  l.junctions = sp.junctions;
  l.ribs = sp.ribs;
  l.node_ij = {{0, 0}, {1, 0}};
  return l;
}
} // namespace

TEST_CASE("axial rigidity of a bonded chain is E* A (k_n A per bond in series)",
          "[gridgen][checks]") {
  const double r = 1e-3, E = 8e8;
  const Specimen sp = chain(10, r, E);
  // Per bond k = E A / L with L = 2r; ten in series over length 20 r: EA = k (2r) = E pi r^2.
  CHECK(rib_axial_rigidity(layout_of(sp), sp, 0) == Approx(E * M_PI * r * r).epsilon(1e-12));
  // Two parallel chains double it (the section sums across).
  Specimen two = chain(10, r, E);
  const size_t n = two.spheres.size();
  for (size_t i = 0; i < n; ++i) {
    auto p = two.spheres.pos[i];
    p[1] = 3 * r;
    two.spheres.add(p, r, two.spheres.tag[i]);
  }
  for (int k = 0; k < 10; ++k) {
    two.bonds.pair.push_back({static_cast<int>(n) + k, static_cast<int>(n) + k + 1});
    two.bonds.cls.push_back(BondClass::AlongMD);
    two.bonds.d0.push_back(2 * r);
  }
  CHECK(rib_axial_rigidity(layout_of(two), two, 0) == Approx(2 * E * M_PI * r * r));
}

TEST_CASE("section from bond discs: area and second moments by parallel axes",
          "[gridgen][checks]") {
  const auto g = spec_with({{"rib-width-junction", "6"}, {"rib-width-mid", "6"},
                            {"across", "3"}, {"apertures-md", "1"}, {"apertures-cmd", "1"}});
  const Specimen sp = generate(g);
  const Layout l = make_layout(g);
  // Constant 6 mm rib, 3 spheres of r = 1 mm across at y = -2, 0, 2 mm: along-rib bonds cross
  // the mid cut; the diagonal ones too (gap 0.83 mm > 0.75 mm: none form here).
  int md_rib = 0;
  const double len = 0.065;
  const Section s = rib_section(g, l, sp, md_rib, len / 2 + 0.5e-3);
  const double R = 1e-3, A = M_PI * R * R, I0 = M_PI * R * R * R * R / 4;
  CHECK(s.area == Approx(3 * A));
  CHECK(s.i_in == Approx(3 * I0 + 2 * A * 4e-6));
  CHECK(s.i_out == Approx(3 * I0));
  CHECK(s.area_nom == Approx(0.006 * 0.0035));
}

TEST_CASE("open-area ratio of one disc in a cell", "[gridgen][checks]") {
  const auto g = spec_with({{"aperture", "65"}});
  Layout l;
  l.junctions = {Junction{{0, 0, 0}}};
  Spheres s;
  s.add({0, 0, 0}, 0.01, SphereTags{});
  const double expect = 1 - M_PI * 0.01 * 0.01 / (0.065 * 0.065);
  CHECK(open_area_ratio(g, l, s, 1e-4) == Approx(expect).epsilon(2e-3));
}

TEST_CASE("checks pass on generated grids and fail on a broken one", "[gridgen][checks]") {
  const auto g = spec_with({{"apertures-md", "2"}, {"apertures-cmd", "2"}});
  Specimen sp = generate(g);
  std::map<std::string, double> c(sp.checks.begin(), sp.checks.end());
  CHECK(c.at("components [-]") == 1);
  CHECK(c.at("isolated_spheres [-]") == 0);
  CHECK(c.at("pitch_error_max [-]") < 1e-9);
  CHECK(c.at("largest_rib_gap [m]") < g.bond_gap);
  CHECK(c.at("spheres [-]") == sp.spheres.size());
  CHECK(c.at("apertures [-]") == 4);
  // Rib pitch and stiffness: J = EA / spacing; the bond-chain EA is below the nominal
  // rectangle's (discs cover less than the rectangle) but of its order.
  CHECK(c.at("rib_pitch [m]") == Approx(0.065));
  const double ratio = c.at("stiffness.MD [N/m]") / c.at("stiffness.MD.nominal [N/m]");
  CHECK(ratio > 0.2);
  CHECK(ratio < 1.0);
  CHECK(c.at("open_area_ratio [-]") == Approx(c.at("open_area_ratio_nominal [-]")).epsilon(0.1));
  // Remove every bond of one rib sphere: isolated, and the grid falls apart.
  const Layout l = make_layout(g);
  int victim = -1;
  for (size_t i = 0; i < sp.spheres.size() && victim < 0; ++i)
    if (sp.spheres.tag[i].kind == ElementKind::Rib)
      victim = static_cast<int>(i);
  Bonds kept;
  for (size_t b = 0; b < sp.bonds.size(); ++b)
    if (sp.bonds.pair[b][0] != victim && sp.bonds.pair[b][1] != victim) {
      kept.pair.push_back(sp.bonds.pair[b]);
      kept.cls.push_back(sp.bonds.cls[b]);
      kept.d0.push_back(sp.bonds.d0[b]);
    }
  sp.bonds = kept;
  CHECK_THROWS_WITH(run_checks(g, l, sp), Catch::Matchers::Contains("not one connected piece"));
}

TEST_CASE("every preset generates a single connected grid", "[gridgen][presets]") {
  for (const auto& p : presets()) {
    INFO(p.name);
    const auto g = spec_with({{"apertures-md", "2"}, {"apertures-cmd", "2"}}, p.name);
    Specimen sp;
    REQUIRE_NOTHROW(sp = generate(g));
    std::map<std::string, double> c(sp.checks.begin(), sp.checks.end());
    CHECK(c.at("components [-]") == 1);
  }
}
