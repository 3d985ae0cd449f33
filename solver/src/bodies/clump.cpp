#include "interlock/solver/bodies/clump.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace interlock::solver {
namespace {

using Q = std::array<double, 4>;

Q mul(const Q& a, const Q& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

V4 rotate(const Q& q, const V4& v) { // q v q*
  const V4 u{q[1], q[2], q[3], 0};
  const V4 t = 2.0 * cross(u, v);
  return v + q[0] * t + cross(u, t);
}

V4 rotate_inv(const Q& q, const V4& v) { return rotate({q[0], -q[1], -q[2], -q[3]}, v); }

double comp(const V4& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }

// Exact free rotation about body axis k for time h: the body turns by theta = h pi_k / I_k,
// the body-frame momentum pi turns by -theta about the same axis.
void axis_flow(Q& q, V4& pi, const V4& I, int k, double h) {
  const double th = h * comp(pi, k) / comp(I, k);
  // One sine and cosine of the half angle give the quaternion and the full angle's.
  const double sh = std::sin(th / 2), ch = std::cos(th / 2);
  const double c = 1 - 2 * sh * sh, s = 2 * sh * ch;
  Q r{ch, 0, 0, 0};
  if (k == 0) {
    r[1] = sh;
    pi = {pi.x, c * pi.y + s * pi.z, -s * pi.y + c * pi.z, 0};
  } else if (k == 1) {
    r[2] = sh;
    pi = {c * pi.x - s * pi.z, pi.y, s * pi.x + c * pi.z, 0};
  } else {
    r[3] = sh;
    pi = {c * pi.x + s * pi.y, -s * pi.x + c * pi.y, pi.z, 0};
  }
  q = mul(q, r);
}

double damp(double f, double v, double a) {
  return f - a * std::abs(f) * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0);
}

// The members from the body state, with the body's angular velocity w.
void place(Particles& p, const Clump& c, const V4& w) {
  for (size_t m = 0; m < c.member_id.size(); ++m) {
    const int i = p.index_of[c.member_id[m]];
    const V4 r = rotate(c.q, c.member_body[m]);
    const double rad = p.pos[i].w;
    p.pos[i] = {c.x.x + r.x, c.x.y + r.y, c.x.z + r.z, rad};
    const double iv = p.vel[i].w, iw = p.omega[i].w;
    p.vel[i] = c.v + cross(w, r);
    p.vel[i].w = iv;
    p.omega[i] = {w.x, w.y, w.z, iw};
  }
}

} // namespace

V4 Clump::to_world(const V4& b) const { return rotate(q, b); }

V4 Clump::omega() const {
  const V4 pi = rotate_inv(q, L);
  return rotate(q, {pi.x / inertia.x, pi.y / inertia.y, pi.z / inertia.z, 0});
}

double Clump::kinetic_energy() const {
  const V4 pi = rotate_inv(q, L);
  return 0.5 * mass * dot(v, v) +
         0.5 * (pi.x * pi.x / inertia.x + pi.y * pi.y / inertia.y + pi.z * pi.z / inertia.z);
}

void place_members(Particles& p, const Clump& c) { place(p, c, c.omega()); }

int add_clump(Particles& p, std::vector<Clump>& clumps, const ClumpTemplate& t, double density,
              const V4& x, const std::array<double, 4>& q, int material) {
  Clump c;
  c.x = x;
  c.q = q;
  c.mass = density * t.volume;
  c.inertia = {density * t.principal_moments[0], density * t.principal_moments[1],
               density * t.principal_moments[2], 0};
  const int index = static_cast<int>(clumps.size());
  for (const auto& s : t.spheres) {
    c.member_body.push_back({s[0], s[1], s[2], s[3]});
    c.member_id.push_back(static_cast<std::int32_t>(p.size()));
    // Contact mass is the clump's; the member itself is moved by the body.
    p.add({0, 0, 0, 0}, s[3], c.mass, material, index);
  }
  clumps.push_back(c);
  place_members(p, clumps.back());
  return index;
}

std::vector<std::int32_t> clump_memory_order(const Particles& p, const std::vector<Clump>& clumps) {
  std::vector<std::pair<std::int32_t, std::int32_t>> first(clumps.size());
  for (size_t c = 0; c < clumps.size(); ++c)
    first[c] = {clumps[c].member_id.empty() ? -1 : p.index_of[clumps[c].member_id[0]], static_cast<std::int32_t>(c)};
  std::sort(first.begin(), first.end());
  std::vector<std::int32_t> order(clumps.size());
  for (size_t k = 0; k < first.size(); ++k)
    order[k] = first[k].second;
  return order;
}

void integrate_clumps(Particles& p, std::vector<Clump>& clumps, const std::vector<std::int32_t>& order,
                      const V4& g, double dt, double alpha, int threads) {
  // Each clump reads its members' forces and writes only its own members: independent.
  const long nc = static_cast<long>(clumps.size());
  const bool ordered = order.size() == clumps.size();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (long k = 0; k < nc; ++k) {
    auto& c = clumps[ordered ? order[k] : k];
    V4 F{c.mass * g.x, c.mass * g.y, c.mass * g.z, 0}, T{};
    for (size_t m = 0; m < c.member_id.size(); ++m) {
      const int i = p.index_of[c.member_id[m]];
      const V4 f = p.force[i] + p.fext[i];
      add(F, f);
      add(T, cross(p.pos[i] - c.x, f));
      add(T, p.torque[i]);
    }
    if (alpha > 0) {
      const V4 w = c.omega();
      F = {damp(F.x, c.v.x, alpha), damp(F.y, c.v.y, alpha), damp(F.z, c.v.z, alpha), 0};
      T = {damp(T.x, w.x, alpha), damp(T.y, w.y, alpha), damp(T.z, w.z, alpha), 0};
    }
    c.v = c.v + (dt / c.mass) * F;
    c.x = c.x + dt * c.v;
    c.L = c.L + dt * T;
    V4 pi = rotate_inv(c.q, c.L);
    axis_flow(c.q, pi, c.inertia, 0, dt / 2);
    axis_flow(c.q, pi, c.inertia, 1, dt / 2);
    axis_flow(c.q, pi, c.inertia, 2, dt);
    axis_flow(c.q, pi, c.inertia, 1, dt / 2);
    axis_flow(c.q, pi, c.inertia, 0, dt / 2);
    const double n = std::sqrt(c.q[0] * c.q[0] + c.q[1] * c.q[1] + c.q[2] * c.q[2] + c.q[3] * c.q[3]);
    for (double& x : c.q)
      x /= n;
    c.L = rotate(c.q, pi);
    const V4 w = rotate(c.q, {pi.x / c.inertia.x, pi.y / c.inertia.y, pi.z / c.inertia.z, 0});
    place(p, c, w);
    for (auto id : c.member_id) {
      V4& r = p.rot[p.index_of[id]];
      r.x += dt * w.x, r.y += dt * w.y, r.z += dt * w.z;
    }
  }
}

} // namespace interlock::solver
