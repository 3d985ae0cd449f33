#include "interlock/clumpgen/spheres.hpp"
#include "interlock/clumpgen/synth.hpp"
#include "interlock/core/error.hpp"
#include "mesh_helpers.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace interlock;
using namespace interlock::clumpgen;
using Catch::Matchers::Contains;

namespace {

Mesh gravel(std::uint64_t seed) {
  SynthOptions o;
  o.seed = seed;
  return clean_mesh(synth_particle(o), false, "synth", nullptr);
}

// Independent inside test: the generalised winding number (solid angles, van Oosterom &
// Strackee), not the ray casting that measure_fidelity uses.
bool inside_winding(const Mesh& m, const Vec3& p) {
  double w = 0;
  for (const auto& t : m.f) {
    Vec3 a, b, c;
    for (int k = 0; k < 3; ++k) {
      a[k] = m.v[t[0]][k] - p[k];
      b[k] = m.v[t[1]][k] - p[k];
      c[k] = m.v[t[2]][k] - p[k];
    }
    const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                       a[2] * (b[0] * c[1] - b[1] * c[0]);
    const double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const double bc = b[0] * c[0] + b[1] * c[1] + b[2] * c[2];
    const double ca = c[0] * a[0] + c[1] * a[1] + c[2] * a[2];
    w += 2 * std::atan2(det, la * lb * lc + ab * lc + bc * la + ca * lb);
  }
  return w / (4 * M_PI) > 0.5;
}

} // namespace

TEST_CASE("union volume of two overlapping spheres matches the lens formula", "[clumpgen][fidelity]") {
  const double r = 1, d = 1.2;
  const double lens = M_PI * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const double exact = 2 * 4.0 / 3.0 * M_PI - lens;
  CHECK(union_volume({{0, 0, 0, r}, {d, 0, 0, r}}, 400) == Approx(exact).epsilon(1e-3));
  CHECK(union_volume({{0, 0, 0, r}, {0, 0, 0, 0.5}}, 400) == Approx(4.0 / 3.0 * M_PI).epsilon(1e-3));
}

TEST_CASE("fidelity figures agree with an independent fine-voxel computation", "[clumpgen][fidelity]") {
  const Mesh m = gravel(11);
  const MeshQuery q(m);
  const double vs = mass_properties(m, "g").volume;
  // A deliberately imperfect clump: three spheres, one poking out of the surface.
  const Vec3 c = mass_properties(m, "g").centroid;
  const double R = std::cbrt(3 * vs / (4 * M_PI));
  const std::vector<Sphere> s = {{c[0], c[1], c[2], 0.7 * R},
                                 {c[0] + 0.5 * R, c[1], c[2], 0.5 * R},
                                 {c[0], c[1] + 0.9 * R, c[2], 0.45 * R}};
  const Fidelity f = measure_fidelity(q, vs, s);
  CHECK(f.error_estimate < 1e-3);
  // Voxels: 90^3 over the joint bounding box, winding-number inside test.
  Vec3 lo = q.lo(), hi = q.hi();
  for (const auto& sp : s)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], sp[k] - sp[3]);
      hi[k] = std::max(hi[k], sp[k] + sp[3]);
    }
  const int n = 90;
  double in_c = 0, outside = 0, uncovered = 0;
  const double dv = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]) / (n * n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 p{lo[0] + (i + 0.5) * (hi[0] - lo[0]) / n, lo[1] + (j + 0.5) * (hi[1] - lo[1]) / n,
                     lo[2] + (k + 0.5) * (hi[2] - lo[2]) / n};
        bool cl = false;
        for (const auto& sp : s)
          cl = cl || (p[0] - sp[0]) * (p[0] - sp[0]) + (p[1] - sp[1]) * (p[1] - sp[1]) +
                             (p[2] - sp[2]) * (p[2] - sp[2]) <= sp[3] * sp[3];
        const bool ms = inside_winding(m, p);
        in_c += cl * dv;
        outside += (cl && !ms) * dv;
        uncovered += (!cl && ms) * dv;
      }
  CHECK(f.clump_volume / vs == Approx(in_c / vs).margin(0.01));
  CHECK(f.outside / vs == Approx(outside / vs).margin(0.01));
  CHECK(f.uncovered / vs == Approx(uncovered / vs).margin(0.01));
  CHECK(f.outside > 0.01 * vs); // the third sphere does poke out
  CHECK(f.max_protrusion > 0);
}

TEST_CASE("shrinking ball finds the inscribed sphere of a cube face and of a sphere", "[clumpgen]") {
  const Mesh cube = box(1, 1, 1);
  const MeshQuery q(cube);
  const Sphere s = shrinking_ball(q, {0.5, 0.5, 0}, {0, 0, -1}, 2);
  CHECK(s[3] == Approx(0.5).epsilon(1e-4));
  CHECK(s[2] == Approx(0.5).epsilon(1e-4));
  const Sphere c = shrinking_ball(q, {0.3, 0.2, 0}, {0, 0, -1}, 2);
  CHECK(c[3] == Approx(0.2).epsilon(1e-4)); // touches the face y = 0 first
}

TEST_CASE("a sphere mesh gives one sphere and E_V near zero", "[clumpgen][spheres]") {
  const Mesh m = icosphere(0.01, 4);
  const MeshQuery q(m);
  const double vs = mass_properties(m, "ball").volume;
  ClumpOptions o;
  o.ev_target = 0.05;
  const auto r = make_clump(m, q, vs, o, "ball");
  CHECK(r.spheres.size() == 1);
  CHECK(r.fidelity.ev < 0.01);
  CHECK(r.spheres[0][3] == Approx(0.01).epsilon(0.01));
}

TEST_CASE("E_V falls as spheres are added, and every target is met", "[clumpgen][spheres]") {
  const Mesh m = gravel(5);
  const MeshQuery q(m);
  const double vs = mass_properties(m, "g").volume;
  for (const std::string method : {"greedy", "fm"}) {
    INFO(method);
    for (double target : {0.15, 0.087, 0.05}) {
      ClumpOptions o;
      o.ev_target = target;
      o.method = method;
      o.max_spheres = 3000;
      const auto r = make_clump(m, q, vs, o, "g");
      CHECK(r.fidelity.ev <= target);
      CHECK(r.fidelity.symdiff <= 2 * target * vs);
      CHECK(r.fidelity.error_estimate < 0.001);
    }
  }
  ClumpOptions o;
  o.ev_target = 0.03;
  const auto r = make_clump(m, q, vs, o, "g");
  double prev = 1.0;
  for (size_t k = 1; k <= r.spheres.size(); k += std::max<size_t>(1, r.spheres.size() / 12)) {
    const std::vector<Sphere> prefix(r.spheres.begin(), r.spheres.begin() + k);
    const double ev = measure_fidelity(q, vs, prefix).ev;
    CHECK(ev <= prev + 1e-3);
    prev = ev;
  }
}

TEST_CASE("the greedy default needs fewer spheres than fm, deterministically", "[clumpgen][spheres]") {
  const Mesh m = gravel(7);
  const MeshQuery q(m);
  const double vs = mass_properties(m, "g").volume;
  ClumpOptions g, f;
  f.method = "fm";
  const auto a = make_clump(m, q, vs, g, "g");
  const auto b = make_clump(m, q, vs, f, "g");
  CHECK(static_cast<double>(b.spheres.size()) / a.spheres.size() >= 1.5);
  const auto again = make_clump(m, q, vs, g, "g");
  CHECK(again.spheres == a.spheres);
  g.seed = 99;
  CHECK(make_clump(m, q, vs, g, "g").spheres != a.spheres);
}

TEST_CASE("limits that make the target unreachable are reported", "[clumpgen][spheres][errors]") {
  const Mesh m = gravel(3);
  const MeshQuery q(m);
  const double vs = mass_properties(m, "g").volume;
  ClumpOptions o;
  o.ev_target = 0.01;
  o.max_spheres = 3;
  CHECK_THROWS_WITH(make_clump(m, q, vs, o, "g.stl"), Contains("g.stl") && Contains("not reached"));
}
