// Rigid clumps: free rotation of an asymmetric body without damping conserves energy and
// angular momentum; a clump dropped on a floor comes to rest on it with its mass unchanged.
#include "solver_helpers.hpp"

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
