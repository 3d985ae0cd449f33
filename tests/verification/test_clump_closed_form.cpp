// Rigid clumps: free rotation of an asymmetric body without damping conserves energy and
// angular momentum; a clump dropped on a floor comes to rest on it with its mass unchanged;
// the integration over blocks of clumps gives each clump its one-clump step bit for bit.
#include "../unit/cli_helpers.hpp"
#include "solver_helpers.hpp"
#include "interlock/solver/quaternion.hpp"
#include "interlock/solver/setup.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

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

namespace {
// The step of one clump as the clump header states it, body by body (the reference for the
// integration over blocks of clumps): loads summed over the members, local damping, leapfrog
// translation, the angular momentum kicked, free rotation split 1, 2, 3, 2, 1, renormalised,
// members placed.
void one_clump_step(Particles& p, Clump& c, const V4& g, double dt, double alpha) {
  V4 F{c.mass * g.x, c.mass * g.y, c.mass * g.z, 0}, T{};
  for (size_t m = 0; m < c.member_id.size(); ++m) { // in member order, component by component
    const int i = p.index_of[c.member_id[m]];
    const double fx = p.force[i].x + p.fext[i].x, fy = p.force[i].y + p.fext[i].y, fz = p.force[i].z + p.fext[i].z;
    const double dx = p.pos[i].x - c.x.x, dy = p.pos[i].y - c.x.y, dz = p.pos[i].z - c.x.z;
    F.x += fx, F.y += fy, F.z += fz;
    T.x += dy * fz - dz * fy, T.y += dz * fx - dx * fz, T.z += dx * fy - dy * fx;
    T.x += p.torque[i].x, T.y += p.torque[i].y, T.z += p.torque[i].z;
  }
  auto damp = [&](double f, double v) { return f - alpha * std::abs(f) * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0); };
  const V4 w0 = c.omega();
  F = {damp(F.x, c.v.x), damp(F.y, c.v.y), damp(F.z, c.v.z), 0};
  T = {damp(T.x, w0.x), damp(T.y, w0.y), damp(T.z, w0.z), 0};
  c.v = c.v + (dt / c.mass) * F;
  c.x = c.x + dt * c.v;
  c.L = c.L + dt * T;
  V4 pi = rotate_inv(c.q, c.L);
  const double I[3] = {c.inertia.x, c.inertia.y, c.inertia.z};
  for (const auto& [k, h] : {std::pair{0, dt / 2}, {1, dt / 2}, {2, dt}, {1, dt / 2}, {0, dt / 2}}) {
    double* pc[3] = {&pi.x, &pi.y, &pi.z};
    const double th = h * *pc[k] / I[k], sh = std::sin(th / 2), ch = std::cos(th / 2);
    const double cs = 1 - 2 * sh * sh, sn = 2 * sh * ch;
    const int a = (k + 1) % 3, b = (k + 2) % 3; // the plane turned: (y, z), (z, x), (x, y)
    const double pa = *pc[a], pb = *pc[b];
    // About x: (y, z) -> (c y + s z, -s y + c z); about y: (x, z) -> (c x - s z, s x + c z).
    if (k == 1) {
      *pc[b] = cs * pb - sn * pa;
      *pc[a] = sn * pb + cs * pa;
    } else {
      *pc[a] = cs * pa + sn * pb;
      *pc[b] = -sn * pa + cs * pb;
    }
    Quat r{ch, 0, 0, 0}, q = c.q;
    r[k + 1] = sh;
    multiply_components(q[0], q[1], q[2], q[3], r[0], r[1], r[2], r[3], c.q[0], c.q[1], c.q[2], c.q[3]);
  }
  const double n = std::sqrt(c.q[0] * c.q[0] + c.q[1] * c.q[1] + c.q[2] * c.q[2] + c.q[3] * c.q[3]);
  for (double& x : c.q)
    x /= n;
  c.L = rotate(c.q, pi);
  const V4 w = rotate(c.q, {pi.x / c.inertia.x, pi.y / c.inertia.y, pi.z / c.inertia.z, 0});
  for (size_t m = 0; m < c.member_id.size(); ++m) {
    const int i = p.index_of[c.member_id[m]];
    const V4 r = rotate(c.q, c.member_body[m]);
    p.pos[i] = {c.x.x + r.x, c.x.y + r.y, c.x.z + r.z, p.pos[i].w};
    p.vel[i] = {c.v.x + (w.y * r.z - w.z * r.y), c.v.y + (w.z * r.x - w.x * r.z), c.v.z + (w.x * r.y - w.y * r.x),
                p.vel[i].w};
    p.omega[i] = {w.x, w.y, w.z, p.omega[i].w};
    p.rot[i] = {p.rot[i].x + dt * w.x, p.rot[i].y + dt * w.y, p.rot[i].z + dt * w.z, p.rot[i].w};
  }
}

bool same_bits(const V4& a, const V4& b) { return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w; }
} // namespace

TEST_CASE("clumps integrated in blocks step each clump as one clump alone, on any thread count",
          "[verification][clump]") {
  // 150 clumps of one to ten members (two full blocks and a part), tumbling, loaded at random,
  // visited in a shuffled order; then stepped by the reference one at a time.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles p;
  std::vector<Clump> clumps;
  for (int c = 0; c < 150; ++c) {
    interlock::ClumpTemplate t;
    t.name = "c";
    for (int m = 0; m <= c % 10; ++m)
      t.spheres.push_back({0.003 * u(rng), 0.003 * u(rng), 0.002 * u(rng), 0.001 + 0.0005 * (u(rng) + 1)});
    t.volume = 1e-7 * (1 + c % 10);
    t.principal_moments = {t.volume * 1e-6 * (1.5 + u(rng)), t.volume * 2e-6 * (1.5 + u(rng)),
                           t.volume * 3e-6 * (1.5 + u(rng))};
    Quat q{u(rng), u(rng), u(rng), u(rng)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& x : q)
      x /= n;
    add_clump(p, clumps, t, 2650, {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng), 0}, q, 0);
    clumps.back().v = {u(rng), u(rng), u(rng), 0};
    clumps.back().L = {1e-7 * u(rng), 1e-7 * u(rng), c % 7 == 0 ? 0.0 : 1e-7 * u(rng), 0};
  }
  for (size_t i = 0; i < p.size(); ++i) {
    p.force[i] = {u(rng), u(rng), u(rng), 0};
    p.torque[i] = {1e-3 * u(rng), 1e-3 * u(rng), 1e-3 * u(rng), 0};
    p.fext[i] = i % 5 == 0 ? V4{0.1 * u(rng), 0, 0, 0} : V4{};
  }
  std::vector<std::int32_t> order(clumps.size());
  for (size_t c = 0; c < order.size(); ++c)
    order[c] = static_cast<std::int32_t>(c);
  std::shuffle(order.begin(), order.end(), rng);
  const V4 g{0, 0, -9.81, 0};
  const double dt = 1e-5;
  for (const double alpha : {0.0, 0.7}) {
    Particles ref = p;
    std::vector<Clump> ref_clumps = clumps;
    for (auto& c : ref_clumps)
      one_clump_step(ref, c, g, dt, alpha);
    for (const int threads : {1, 3}) {
      Particles q = p;
      std::vector<Clump> cl = clumps;
      integrate_clumps(q, cl, clump_members(q, cl, order), g, dt, alpha, threads);
      int differ = 0;
      for (size_t c = 0; c < cl.size(); ++c)
        differ += !(same_bits(cl[c].x, ref_clumps[c].x) && same_bits(cl[c].v, ref_clumps[c].v) &&
                    cl[c].L.x == ref_clumps[c].L.x && cl[c].L.y == ref_clumps[c].L.y &&
                    cl[c].L.z == ref_clumps[c].L.z && cl[c].q == ref_clumps[c].q);
      for (size_t i = 0; i < q.size(); ++i)
        differ += !(same_bits(q.pos[i], ref.pos[i]) && same_bits(q.vel[i], ref.vel[i]) &&
                    same_bits(q.omega[i], ref.omega[i]) && same_bits(q.rot[i], ref.rot[i]));
      INFO("alpha " << alpha << ", threads " << threads);
      CHECK(differ == 0);
      CHECK(cl[0].x.x != clumps[0].x.x); // it moved
    }
  }
}
