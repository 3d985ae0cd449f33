#include "interlock/solver/contact/parallel_bond.hpp"

#include <algorithm>
#include <cmath>

namespace interlock::solver::contact {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Carries a vector lying in the old contact plane into the plane normal to n, keeping its size.
V4 keep_in_plane(const V4& v, const V4& n) {
  const double m0 = norm(v);
  if (m0 == 0)
    return V4{};
  const V4 t = v - dot(v, n) * n;
  const double m1 = norm(t);
  return m1 > 0 ? (m0 / m1) * t : V4{};
}
} // namespace

double Bond::strain() const { return d0 > 0 ? (last_distance - d0) / d0 : 0; }

Bond make_bond(std::int32_t a, std::int32_t b, double ra, double rb, double d0, const BondLaw& law) {
  Bond bd;
  bd.a = a;
  bd.b = b;
  bd.d0 = d0;
  bd.last_distance = d0;
  bd.law = law;
  bd.rbar = law.lambda_r * std::min(ra, rb);
  bd.area = kPi * bd.rbar * bd.rbar;
  bd.inertia = kPi * bd.rbar * bd.rbar * bd.rbar * bd.rbar / 4;
  bd.polar = 2 * bd.inertia;
  bd.kn = law.emod / (ra + rb);
  bd.ks = bd.kn / law.kappa;
  bd.fn = law.prestrain * bd.kn * bd.area * d0; // tension positive
  return bd;
}

double softening(const BondLaw& law, double eps) {
  if (eps <= 0)
    return 1.0; // compression: initial modulus
  return eps <= law.eps1 ? law.l1 : eps <= law.eps2 ? law.l2 : law.l3;
}

BondLoads bond_step(Bond& b, const BondKinematics& k, double distance, double dt) {
  BondLoads out;
  if (b.broken)
    return out;
  // Tangent form: the modulus at the strain reached is applied to this step's increment.
  const double eps_mid = 0.5 * (b.last_distance + distance) / b.d0 - 1.0;
  const double lam = softening(b.law, eps_mid);
  b.last_distance = distance;
  b.fn += lam * b.kn * b.area * k.vn * dt;
  b.fs = keep_in_plane(b.fs, k.n);
  b.fs = b.fs - (b.ks * b.area * dt) * k.vt;
  const double tw = dot(k.dtheta, k.n);
  const V4 bend = k.dtheta - tw * k.n;
  b.mt -= b.ks * b.polar * tw;
  b.mb = keep_in_plane(b.mb, k.n);
  b.mb = b.mb - (lam * b.kn * b.inertia) * bend;
  if (b.law.tau_v > 0) // the Maxwell arm, relaxing exactly over the step
    b.fv = (b.fv + lam * b.kn * b.area * k.vn * dt) * std::exp(-dt / b.law.tau_v);
  const double fv = b.fv;
  const double sigma = std::max(b.fn + fv, 0.0) / b.area + norm(b.mb) * b.rbar / b.inertia;
  const double tau = norm(b.fs) / b.area + std::abs(b.mt) * b.rbar / b.polar;
  if (sigma >= b.law.sigma_c || tau >= b.law.tau_c) {
    b.broken = true;
    b.fn = b.mt = b.fv = 0;
    b.fs = b.mb = V4{};
    return out;
  }
  out.fb = b.fs - (b.fn + fv) * k.n;
  const V4 m = b.mt * k.n + b.mb;
  out.tb = m + (-k.cb) * cross(k.n, b.fs);
  out.ta = (-1.0) * m + (-k.ca) * cross(k.n, b.fs);
  return out;
}

} // namespace interlock::solver::contact
