// Rigid clumps: free rotation of an asymmetric body without damping conserves energy and
// angular momentum; a clump dropped on a floor comes to rest on it with its mass unchanged.
#include "../unit/cli_helpers.hpp"
#include "solver_helpers.hpp"
#include "interlock/solver/setup.hpp"

#include <catch2/catch.hpp>

using namespace vh;

namespace {
interlock::ClumpTemplate three_sphere_template() {
  interlock::ClumpTemplate t;
  t.name = "asym";
  t.spheres = {{0.004, 0, 0, 0.003}, {-0.003, 0.002, 0, 0.0025}, {0, -0.002, 0.0015, 0.002}};
  t.volume = 2e-7;
  t.principal_moments = {2e-12, 5e-12, 9e-12}; // per unit density, m5: asymmetric
  return t;
}
} // namespace

TEST_CASE("free rotation of an asymmetric clump: energy and angular momentum conserved",
          "[verification][clump]") {
  Engine e = engine(1e5, 1e5, 0, 0.5, 1);
  const auto t = three_sphere_template();
  add_clump(e.p, e.clumps, t, 2650, {0, 0, 0, 0}, {1, 0, 0, 0}, 0);
  auto& c = e.clumps[0];
  // Spin mostly about the intermediate axis (the unstable one) with some of the others.
  const V4 w0{0.3, 20, 0.5, 0};
  c.L = {c.inertia.x * w0.x, c.inertia.y * w0.y, c.inertia.z * w0.z, 0};
  e.dt = 1e-3 / norm(w0); // omega dt = 1e-3
  const double E0 = c.kinetic_energy();
  const V4 L0 = c.L;
  double worst = 0;
  for (int s = 0; s < 100000; ++s) {
    e.step();
    worst = std::max(worst, std::abs(c.kinetic_energy() - E0) / E0);
  }
  CHECK(worst < 1e-6);
  // Exact in exact arithmetic; round-off from 1e5 frame changes stays far below 1e-10.
  CHECK(norm(c.L - L0) / norm(L0) < 1e-10);
  WARN("free rotation: max relative energy error " << worst << ", |dL|/|L| " << norm(c.L - L0) / norm(L0));
  // It did tumble: the body axis 2 left its start direction (intermediate-axis instability).
  const V4 e2 = c.to_world({0, 1, 0, 0});
  CHECK(std::abs(e2.y) < 0.99);
  // Members follow the body rigidly.
  for (size_t m = 0; m < c.member_id.size(); ++m) {
    const V4 r = e.p.pos[e.p.index_of[c.member_id[m]]] - c.x;
    CHECK(norm(r) == Approx(norm(c.member_body[m])).epsilon(1e-12));
  }
}

TEST_CASE("a clump dropped on a floor settles on it", "[verification][clump]") {
  Engine e = engine(1e4, 1e4, 50, 0.5, 1);
  e.gravity = {0, 0, -9.81, 0};
  e.alpha = 0.3;
  e.walls.push_back(plane({0, 0, 0, 0}, {0, 0, 1, 0}));
  const auto t = three_sphere_template();
  add_clump(e.p, e.clumps, t, 2650, {0, 0, 0.02, 0}, {0.9, 0.3, 0.2, 0.1}, 0);
  auto& c = e.clumps[0];
  const double n = std::sqrt(0.81 + 0.09 + 0.04 + 0.01);
  for (double& x : c.q)
    x /= n;
  place_members(e.p, c);
  e.dt = 2e-6;
  for (int s = 0; s < 300000; ++s)
    e.step();
  CHECK(norm(c.v) < 1e-3);
  double zmin = 1;
  for (auto id : c.member_id) {
    const auto& q = e.p.pos[e.p.index_of[id]];
    zmin = std::min(zmin, q.z - q.w);
  }
  CHECK(zmin < 0);      // resting in contact with the floor
  CHECK(zmin > -1e-4);  // with a small overlap: mg/kn = 5e-4 N / 1e4 N/m per contact
  CHECK(c.mass == Approx(2650 * 2e-7));
}

namespace {
// A straight rod of ten 2 mm members 1.5 mm apart along x, with principal moments (per unit
// density) small for its length: the rocking about y on a floor is stiffer than one member's
// rolling suggests.
interlock::ClumpTemplate rod_template() {
  interlock::ClumpTemplate t;
  t.name = "rod";
  for (int k = 0; k < 10; ++k)
    t.spheres.push_back({0.0015 * (k - 4.5), 0, 0, 0.002});
  t.volume = 2e-7;
  t.principal_moments = {2e-7 * 2e-6, 2e-7 * 3e-6, 2e-7 * 3.5e-6};
  return t;
}
} // namespace

TEST_CASE("the critical time step of a clump comes from its own inertia and its members' levers",
          "[verification][clump]") {
  const double kn = 1e3, ks = 1e3;
  Engine e = engine(kn, ks, 0, 0.5, 1);
  add_clump(e.p, e.clumps, rod_template(), 2650, {0, 0, 0.002, 0}, {1, 0, 0, 0}, 0);
  const auto& c = e.clumps[0];
  const double M = c.mass, r = 0.002, ox = 0.0015 * 4.5;
  // Translation: sqrt(M / (kn + ks)); rotation about x: lever r; about y and z: the end
  // member, normal lever ox, shear lever ox + r.
  const double expect = 0.5 * std::min({std::sqrt(M / (kn + ks)), std::sqrt(c.inertia.x / (ks * r * r)),
                                        std::sqrt(c.inertia.y / (kn * ox * ox + ks * (ox + r) * (ox + r)))});
  CHECK(e.critical_dt(0.5) == Approx(expect).epsilon(1e-12));

  // Lying on a floor on all ten members at that step, rocking about y: stable (at the step of
  // one member's own rolling, 0.5 sqrt(0.4 M r^2 / (ks r^2)), omega dt = 2.5 and it blows up).
  e.gravity = {0, 0, -9.81, 0};
  e.walls.push_back(plane({0, 0, 0, 0}, {0, 0, 1, 0}));
  const double z0 = r - M * 9.81 / (10 * kn); // resting at equilibrium
  auto& b = e.clumps[0];
  b.x = {0, 0, z0, 0};
  b.L = {0, b.inertia.y * 0.01, 0, 0};
  place_members(e.p, b);
  e.dt = e.critical_dt(0.5);
  double wmax = 0, dz = 0;
  for (int s = 0; s < 20000; ++s) {
    e.step();
    wmax = std::max(wmax, norm(b.omega()));
    dz = std::max(dz, std::abs(b.x.z - z0));
  }
  WARN("rod on a floor at dt " << e.dt << " s: max |omega| " << wmax << " rad/s, max |dz| " << dz << " m");
  CHECK(wmax < 0.02);
  CHECK(dz < 1e-6);
}

TEST_CASE("a scene's clumps are placed interlocked, their members clear of each other", "[verification][clump]") {
  // 800 rods (bounding radius 8.75 mm) in a 0.1 m cube: their bounding spheres would take
  // 2.2 times its volume; the rods themselves take 0.16 of it.
  interlock::ClumpLibrary lib;
  lib.templates = {rod_template()};
  lib.provenance = interlock::Provenance{"test", "0", "test", ""};
  const auto file = (cli_dir() / "rods.h5").string();
  interlock::write_clumps(file, lib);
  const std::string scene = "[material.agg]\ndensity = 2650\n[contact.default]\nkn = \"1e4 N/m\"\n[clumps.bed]\nfile = \"" + file + "\"\ncount = 800\n"
                            "region_lo = [0, 0, 0]\nregion_hi = [0.1, 0.1, 0.1]\n";
  const Setup st = build_setup(parse_scene(scene, "rods"));
  const Engine& e = st.engine;
  REQUIRE(e.clumps.size() == 800);
  size_t overlaps = 0;
  double lo = 1, hi = 0;
  for (size_t a = 0; a < e.p.size(); ++a) {
    const V4& x = e.p.pos[a];
    lo = std::min({lo, x.x - x.w, x.y - x.w, x.z - x.w});
    hi = std::max({hi, x.x + x.w, x.y + x.w, x.z + x.w});
    for (size_t b = a + 1; b < e.p.size(); ++b)
      if (e.p.body[a] != e.p.body[b]) {
        const V4 d = e.p.pos[b] - x;
        overlaps += d.x * d.x + d.y * d.y + d.z * d.z < (x.w + e.p.pos[b].w) * (x.w + e.p.pos[b].w);
      }
  }
  CHECK(overlaps == 0);
  CHECK(lo >= 0);    // inside the box
  CHECK(hi <= 0.1);
}
