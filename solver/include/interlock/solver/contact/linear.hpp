#pragma once
// Linear contact (Cundall & Strack 1979; Itasca PFC linear model; LAMMPS gran/hooke/history):
// normal spring with an optional viscous dashpot, no tension; incremental tangential spring
// with Coulomb slip, its history kept in the contact plane. Pure kernels: explicit inputs,
// returned values. PHYSICS.md "Linear contact".
#include "interlock/solver/vec.hpp"

#include <algorithm>
#include <cmath>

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
  bool operator==(const LinearParams&) const = default;
};

struct Stiffness {
  double kn, ks;
};

// rmin, lsum: the smaller radius and R_A + R_B (ball-wall: R and R).
inline Stiffness deformability_stiffness(double emod, double kappa, double rmin, double lsum) {
  const double kn = 3.14159265358979323846 * rmin * rmin * emod / lsum;
  return {kn, kn / kappa};
}
inline Stiffness stiffness(const LinearParams& p, double rmin, double lsum) {
  if (!p.deformability)
    return {p.kn, p.ks};
  return deformability_stiffness(p.emod, p.kappa, rmin, lsum);
}

// Normal force on the contact, compression positive: the spring k_n overlap (never tension,
// overlap > 0 in contact) plus the dashpot -gamma_n m_eff v_n over the whole overlap, as in
// LAMMPS gran/hooke/history; so the closed-form restitution e = exp(-pi beta / sqrt(1 -
// beta^2)) holds (near separation the sum can be slightly attractive). vn: relative normal
// velocity, negative approaching.
inline double normal_force(double kn, double gamma_n, double overlap, double vn, double meff) {
  return kn * overlap - gamma_n * meff * vn;
}
inline double normal_force(const LinearParams& p, const Stiffness& k, double overlap, double vn,
                           double meff) {
  return normal_force(k.kn, p.gamma_n, overlap, vn, meff);
}

// Tangential force update. `f` (force on body B, in the contact plane of the previous step) is
// carried into the plane of normal n (projected, magnitude kept) and turned by the angle
// spin_dt (the bodies' mean spin about n times the step); then f -= ks_dt vt (ks_dt = ks dt),
// capped at lim = mu fn (Coulomb slip). Components and no branches, so that a batch of contacts
// vectorises over it (interactions: the pair loop); two square roots per contact.
inline void tangential_update(double nx, double ny, double nz, double vtx, double vty, double vtz,
                              double spin_dt, double ks_dt, double lim, double& fx, double& fy,
                              double& fz) {
  const double m0sq = fx * fx + fy * fy + fz * fz;
  const double a = fx * nx + fy * ny + fz * nz;
  double tx = fx - a * nx, ty = fy - a * ny, tz = fz - a * nz;
  // Rotation about n by the small angle spin_dt: t += spin_dt n x t.
  const double rx = ny * tz - nz * ty, ry = nz * tx - nx * tz, rz = nx * ty - ny * tx;
  tx += spin_dt * rx;
  ty += spin_dt * ry;
  tz += spin_dt * rz;
  const double m1sq = tx * tx + ty * ty + tz * tz;
  // Magnitude kept: scale sqrt(m0^2 / m1^2) (t = 0 when m1 = 0, whatever the scale).
  const double keep = std::sqrt(m0sq / (m1sq + (m1sq == 0 ? 1.0 : 0.0)));
  fx = keep * tx - ks_dt * vtx;
  fy = keep * ty - ks_dt * vty;
  fz = keep * tz - ks_dt * vtz;
  const double msq = fx * fx + fy * fy + fz * fz;
  // Coulomb: scale by lim / |f| when above lim (lim = 0: no shear force).
  const double cap = std::min(1.0, lim / std::sqrt(msq + (msq == 0 ? 1.0 : 0.0)));
  fx *= cap;
  fy *= cap;
  fz *= cap;
}

// The same update on padded vectors, spin_n the mean spin about n, fn the normal force.
inline void tangential_force(const LinearParams& p, const Stiffness& k, const V4& n, const V4& vt,
                             double spin_n, double dt, double fn, V4& fs) {
  tangential_update(n.x, n.y, n.z, vt.x, vt.y, vt.z, spin_n * dt, k.ks * dt, p.mu * (fn > 0 ? fn : 0),
                    fs.x, fs.y, fs.z);
}

} // namespace interlock::solver::contact
