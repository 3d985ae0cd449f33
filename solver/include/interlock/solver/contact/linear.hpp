#pragma once
// Linear contact (Cundall & Strack 1979; Itasca PFC linear model; LAMMPS gran/hooke/history):
// normal spring with an optional viscous dashpot, no tension; incremental tangential spring
// with Coulomb slip, its history kept in the contact plane. Pure kernels: explicit inputs,
// returned values. PHYSICS.md "Linear contact".
#include "interlock/solver/vec.hpp"

namespace interlock::solver::contact {

struct LinearParams {
  // Stiffness: direct form (kn, ks in N/m) or PFC deformability form (kn = pi Rmin^2 E* / L,
  // ks = kn / kappa, L = R_A + R_B; ball-wall L = R).
  bool deformability = false;
  double kn = 0, ks = 0;       // N/m, direct form
  double emod = 0, kappa = 1;  // Pa, -, deformability form
  double gamma_n = 0;          // normal viscous damping per unit effective mass, 1/s
  double mu = 0;               // Coulomb friction coefficient
  int rolling = 0;             // rolling part id (contact/registry.hpp): 0 none, 1 elastic_plastic
  double mu_r = 0;             // rolling resistance coefficient
};

struct Stiffness {
  double kn, ks;
};

// rmin, lsum: the smaller radius and R_A + R_B (ball-wall: R and R).
inline Stiffness stiffness(const LinearParams& p, double rmin, double lsum) {
  if (!p.deformability)
    return {p.kn, p.ks};
  const double kn = 3.14159265358979323846 * rmin * rmin * p.emod / lsum;
  return {kn, kn / p.kappa};
}

// Normal force on the contact, compression positive: the spring k_n overlap (never tension,
// overlap > 0 in contact) plus the dashpot -gamma_n m_eff v_n over the whole overlap, as in
// LAMMPS gran/hooke/history; so the closed-form restitution e = exp(-pi beta / sqrt(1 -
// beta^2)) holds (near separation the sum can be slightly attractive). vn: relative normal
// velocity, negative approaching.
inline double normal_force(const LinearParams& p, const Stiffness& k, double overlap, double vn,
                           double meff) {
  return k.kn * overlap - p.gamma_n * meff * vn;
}

// Tangential force update. `fs` (force on body B, in the contact plane of the previous step) is
// carried into the plane of normal n (projected, magnitude kept) and turned with the bodies'
// mean spin about n over the step; then fs -= ks vt dt, capped at mu fn (Coulomb slip).
// Returns true when sliding.
inline bool tangential_force(const LinearParams& p, const Stiffness& k, const V4& n, const V4& vt,
                             double spin_n, double dt, double fn, V4& fs) {
  const double m0 = norm(fs);
  if (m0 > 0) {
    const double a = dot(fs, n);
    V4 t = fs - a * n;
    // Rotation about n by angle spin_n dt (small): t += (spin_n dt) n x t.
    const V4 r = cross(n, t);
    t = t + (spin_n * dt) * r;
    const double m1 = norm(t);
    fs = m1 > 0 ? (m0 / m1) * t : V4{};
  }
  fs.x -= k.ks * vt.x * dt;
  fs.y -= k.ks * vt.y * dt;
  fs.z -= k.ks * vt.z * dt;
  const double lim = p.mu * (fn > 0 ? fn : 0);
  const double m = norm(fs);
  if (m > lim) {
    const double s = m > 0 ? lim / m : 0;
    fs = s * fs;
    return true;
  }
  return false;
}

} // namespace interlock::solver::contact
