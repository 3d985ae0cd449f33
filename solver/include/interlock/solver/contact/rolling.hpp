#pragma once
// Rolling resistance, elastic-plastic spring (Ai, Chen, Rotter & Ooi 2011, model C without the
// dashpot; Jiang et al. 2005): the rolling moment on body B grows as -k_r dtheta_r with the
// relative rolling rotation (in the contact plane) and is capped at mu_r R_eff F_n;
// k_r = 2.25 mu_r^2 R_eff^2 k_n. Carried into the new contact plane each step like the shear
// force.
#include "interlock/solver/vec.hpp"

namespace interlock::solver::contact {

// dtheta: (omega_B - omega_A) dt; returns nothing, updates mr (moment on B).
inline void rolling_moment(double mu_r, double kn, double r_eff, const V4& n, const V4& dtheta,
                           double fn, V4& mr) {
  const double m0 = norm(mr);
  if (m0 > 0) {
    const V4 t = mr - dot(mr, n) * n;
    const double m1 = norm(t);
    mr = m1 > 0 ? (m0 / m1) * t : V4{};
  }
  const V4 roll = dtheta - dot(dtheta, n) * n;
  const double kr = 2.25 * mu_r * mu_r * r_eff * r_eff * kn;
  mr = mr - kr * roll;
  const double lim = mu_r * r_eff * (fn > 0 ? fn : 0);
  const double m = norm(mr);
  if (m > lim)
    mr = (m > 0 ? lim / m : 0.0) * mr;
}

} // namespace interlock::solver::contact
