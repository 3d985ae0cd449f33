// Closed-form checks of the linear contact law (PHYSICS.md, Verification): normal impacts
// (contact time, peak overlap, restitution with damping), oblique impacts in the sticking and
// sliding regimes against rigid-body theory, and a sphere on an incline rolling and sliding.
#include "solver_helpers.hpp"

#include <catch2/catch.hpp>

using namespace vh;

namespace {

struct Impact {
  double contact_time = 0, peak_overlap = 0, rebound = 0;
};

// Two equal spheres approaching head-on at +-v/2, or one sphere onto a wall at v.
Impact normal_impact(bool wall, double kn, double gamma, double v, double dt) {
  const double r = 0.005;
  const double m = sphere_mass(r);
  Engine e = engine(kn, kn, gamma, 0.5, dt);
  if (wall) {
    e.walls.push_back(plane({0, 0, 0, 0}, {0, 0, 1, 0}));
    e.p.add({0, 0, r + 1e-6, 0}, r, m, 0, -1);
    e.p.vel[0].z = -v;
  } else {
    e.p.add({0, 0, 0, 0}, r, m, 0, -1);
    e.p.add({2 * r + 1e-6, 0, 0, 0}, r, m, 0, -1);
    e.p.vel[0].x = v / 2;
    e.p.vel[1].x = -v / 2;
  }
  Impact out;
  bool seen = false;
  for (int s = 0; s < 400000; ++s) {
    e.step();
    const double ov = wall ? r - e.p.pos[0].z : 2 * r - (e.p.pos[1].x - e.p.pos[0].x);
    if (ov > 0) {
      seen = true;
      out.contact_time += dt;
      out.peak_overlap = std::max(out.peak_overlap, ov);
    } else if (seen) {
      break;
    }
  }
  out.rebound = wall ? e.p.vel[0].z / v : (e.p.vel[1].x - e.p.vel[0].x) / v;
  return out;
}

} // namespace

TEST_CASE("normal impact, sphere-sphere and sphere-wall: contact time, peak overlap, e = 1",
          "[verification][contact]") {
  const double kn = 1e5, v = 0.5, r = 0.005, m = sphere_mass(r);
  for (bool wall : {false, true}) {
    INFO((wall ? "sphere-wall" : "sphere-sphere"));
    const double meff = wall ? m : m / 2;
    const double w0 = std::sqrt(kn / meff);
    const double tc = kPi / w0;
    const Impact im = normal_impact(wall, kn, 0, v, tc / 4000);
    CHECK(im.contact_time == Approx(tc).epsilon(2e-3));
    CHECK(im.peak_overlap == Approx(v / w0).epsilon(1e-3));
    CHECK(im.rebound == Approx(1.0).epsilon(1e-3));
  }
}

TEST_CASE("normal impact with a viscous dashpot: restitution and contact time", "[verification][contact]") {
  const double kn = 1e5, r = 0.005, m = sphere_mass(r);
  for (bool wall : {false, true}) {
    for (double gamma : {5170.0, 1000.0}) {
      INFO((wall ? "sphere-wall" : "sphere-sphere") << " gamma " << gamma);
      const double meff = wall ? m : m / 2;
      const double w0 = std::sqrt(kn / meff);
      const double beta = gamma / (2 * w0);
      const double e = std::exp(-kPi * beta / std::sqrt(1 - beta * beta));
      const double tc = kPi / (w0 * std::sqrt(1 - beta * beta));
      const Impact im = normal_impact(wall, kn, gamma, 0.5, tc / 4000);
      CHECK(im.rebound == Approx(e).epsilon(3e-3));
      CHECK(im.contact_time == Approx(tc).epsilon(3e-3));
    }
  }
  // The benchmark's damping gives e ~ 0.5 for a sphere pair (../shared/bench/README.md).
  const double w0 = std::sqrt(kn / (m / 2)), beta = 5170 / (2 * w0);
  CHECK(std::exp(-kPi * beta / std::sqrt(1 - beta * beta)) == Approx(0.5).margin(0.06));
}

namespace {
struct Oblique {
  double vt, vn, spin;
};
// Stiff contact (overlap 0.4 % of r): rigid-body theory neglects the overlap.
Oblique oblique(double vt0, double vn0, double kappa, double mu) {
  const double r = 0.005, m = sphere_mass(r), kn = 1e9;
  const double tc = kPi * std::sqrt(m / kn);
  Engine e = engine(kn, kn / kappa, 0, mu, tc / 4000);
  e.walls.push_back(plane({0, 0, 0, 0}, {0, 0, 1, 0}));
  e.p.add({0, 0, r + 1e-9, 0}, r, m, 0, -1);
  e.p.vel[0].x = vt0;
  e.p.vel[0].z = -vn0;
  bool seen = false;
  for (int s = 0; s < 100000; ++s) {
    e.step();
    if (e.p.pos[0].z < r)
      seen = true;
    else if (seen)
      break;
  }
  return {e.p.vel[0].x, e.p.vel[0].z, e.p.omega[0].y};
}
} // namespace

TEST_CASE("oblique impact on a wall: sliding regime against rigid-body theory", "[verification][contact]") {
  // Sliding throughout when vt/vn > 3.5 mu (1 + e); e = 1 here.
  const double r = 0.005, mu = 0.2, vn = 0.5, vt = 2.0; // vt/vn = 4 > 1.4
  const Oblique o = oblique(vt, vn, 1.0, mu);
  CHECK(o.vn == Approx(vn).epsilon(2e-3));
  CHECK(o.vt == Approx(vt - mu * 2 * vn).epsilon(2e-3));
  CHECK(o.spin == Approx(5 * mu * vn / r).epsilon(3e-3)); // +y spin for +x motion on a floor
  CHECK(std::atan2(o.vt, o.vn) == Approx(std::atan2(vt - 2 * mu * vn, vn)).epsilon(2e-3));
}

TEST_CASE("oblique impact on a wall: sticking regime, tangential spring with kappa = 7/2",
          "[verification][contact]") {
  // With ks = 2/7 kn the tangential and normal periods agree; sticking throughout (vt/vn <
  // 3.5 mu) reverses the contact-point velocity: vt' = 3/7 vt, spin' = 10/7 vt / r.
  const double r = 0.005, mu = 0.5, vn = 0.5, vt = 0.3; // vt/vn = 0.6 < 1.75
  const Oblique o = oblique(vt, vn, 3.5, mu);
  CHECK(o.vn == Approx(vn).epsilon(2e-3));
  CHECK(o.vt == Approx(3.0 / 7.0 * vt).epsilon(5e-3));
  CHECK(o.spin == Approx(10.0 / 7.0 * vt / r).epsilon(5e-3));
  // Contact-point velocity reversed: v + omega x (-r z) = vt' - spin' r (x component).
  CHECK(o.vt - o.spin * r == Approx(-vt).epsilon(5e-3));
}

namespace {
double last_rotation = 0; // accumulated rotation of the last incline run, rad
double incline_distance(double theta, double mu, double t_end) {
  const double r = 0.005, m = sphere_mass(r), kn = 1e6;
  Engine e = engine(kn, kn, 2 * std::sqrt(kn / m), mu, 2e-6); // critically damped normal
  e.gravity = {0, 0, -9.81, 0};
  const V4 n{-std::sin(theta), 0, std::cos(theta), 0};
  e.walls.push_back(plane({0, 0, 0, 0}, n));
  const double ov = m * 9.81 * std::cos(theta) / kn; // start at the static overlap
  e.p.add((r - ov) * n, r, m, 0, -1);
  const V4 x0 = e.p.pos[0];
  const long steps = static_cast<long>(t_end / e.dt);
  for (long s = 0; s < steps; ++s)
    e.step();
  const V4 down{std::cos(theta), 0, std::sin(theta), 0}; // down-slope is -down
  last_rotation = std::abs(e.p.rot[0].y);
  return -dot(e.p.pos[0] - x0, down);
}
} // namespace

TEST_CASE("sphere on an incline: rolls at 5/7 g sin(theta) below the slip limit, slides above",
          "[verification][contact]") {
  const double g = 9.81, t = 0.2;
  const double th_roll = 10 * kPi / 180, mu_roll = 0.5; // tan 10 deg = 0.18 < 3.5 mu
  const double rolled = incline_distance(th_roll, mu_roll, t);
  CHECK(rolled == Approx(0.5 * 5.0 / 7.0 * g * std::sin(th_roll) * t * t).epsilon(0.01));
  CHECK(last_rotation == Approx(rolled / 0.005).epsilon(0.01)); // rolling without slip: s / R
  const double th_slide = 30 * kPi / 180, mu_slide = 0.1; // tan 30 deg = 0.58 > 0.35
  CHECK(incline_distance(th_slide, mu_slide, t) ==
        Approx(0.5 * g * (std::sin(th_slide) - mu_slide * std::cos(th_slide)) * t * t).epsilon(0.01));
}

TEST_CASE("rolling resistance: a rolling sphere stops after 7 v0^2 / (10 mu_r g)", "[verification][contact]") {
  // Plastic rolling moment mu_r R F_n against the rolling: a = -(5/7) mu_r g for a solid sphere.
  const double r = 0.005, m = sphere_mass(r), kn = 1e6, mu_r = 0.1, v0 = 0.1, g = 9.81;
  Engine e = engine(kn, kn, 2 * std::sqrt(kn / m), 0.5, 2e-6);
  auto& c = e.table.p[0];
  c.rolling = 1;
  c.mu_r = mu_r;
  e.gravity = {0, 0, -g, 0};
  e.walls.push_back(plane({0, 0, 0, 0}, {0, 0, 1, 0}));
  e.p.add({0, 0, r - m * g / kn, 0}, r, m, 0, -1);
  e.p.vel[0].x = v0;
  e.p.omega[0].y = v0 / r; // rolling without slip
  double x_stop = 0;
  for (int s = 0; s < 200000; ++s) {
    e.step();
    if (e.p.vel[0].x <= 0) {
      x_stop = e.p.pos[0].x;
      break;
    }
  }
  CHECK(x_stop == Approx(7 * v0 * v0 / (10 * mu_r * g)).epsilon(0.02));
  // Without the part the sphere keeps rolling.
  Engine f = engine(kn, kn, 2 * std::sqrt(kn / m), 0.5, 2e-6);
  f.gravity = {0, 0, -g, 0};
  f.walls.push_back(plane({0, 0, 0, 0}, {0, 0, 1, 0}));
  f.p.add({0, 0, r - m * g / kn, 0}, r, m, 0, -1);
  f.p.vel[0].x = v0;
  f.p.omega[0].y = v0 / r;
  for (int s = 0; s < 20000; ++s)
    f.step();
  CHECK(f.p.vel[0].x == Approx(v0).epsilon(1e-3));
}
