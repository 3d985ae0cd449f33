#pragma once
// Linear parallel bond (Potyondy & Cundall 2004; seed 001 eqs 1-8) with the strain-softening
// table of seed 000 (eqs 1-2) and optional strengths. PHYSICS.md "Linear parallel bond".
// Choices (docs/physics.md): strain from the distance at formation, eps = (D - d0)/d0;
// tangent form (the current modulus acts on each increment, so the force-strain curve is
// piecewise linear and continuous); softening scales the normal and bending stiffness, in
// tension only; shear and twist keep their initial stiffness.
#include "interlock/solver/vec.hpp"

#include <cstdint>

namespace interlock::solver::contact {

struct BondLaw {
  double emod = 0, kappa = 1, lambda_r = 1; // E*_bar (Pa), k_n/k_s, radius multiplier
  double sigma_c = 1e300, tau_c = 1e300;    // strengths, Pa
  double eps1 = 0.02, eps2 = 0.05, l1 = 1, l2 = 1, l3 = 1; // softening table
  // Effects (solver/effects.hpp), off at zero. Viscosity: a Maxwell arm beside the elastic
  // bond, of the bond's own normal stiffness and relaxation time tau_v (s), so at a steady
  // strain rate it adds the viscous force E* tau_v A eps_dot (a dashpot of eta = E* tau_v) and
  // stays stable at the bond's time step, where a bare dashpot this large would not.
  // Prestrain: a residual tension at formation, the force of a strain `prestrain`.
  double tau_v = 0, prestrain = 0;
};

struct Bond {
  std::int32_t a = 0, b = 0;   // stable sphere ids
  std::int8_t cls = 0;         // bond class (grid.h5)
  double d0 = 0;               // centre distance at formation, m
  double rbar = 0, area = 0, inertia = 0, polar = 0; // R_bar, A, I, J
  double kn = 0, ks = 0;       // stress per length k_n = E*/L, k_s = k_n / kappa (N/m3)
  BondLaw law;
  // State: normal force (tension positive), shear force on b, twist moment on b (along n),
  // bending moment on b; history of the linear contact acting beside the bond.
  double fn = 0, mt = 0, fv = 0; // fv: the viscous arm's normal force (tension positive)
  V4 fs, mb, contact_fs;
  bool broken = false;
  double strain() const;       // of the last step
  double last_distance = 0;
};

// Sets the section and stiffness from the sphere radii (L = R_A + R_B).
Bond make_bond(std::int32_t a, std::int32_t b, double ra, double rb, double d0, const BondLaw& law);

// Softening factor lambda(eps) of the normal modulus (tension only).
double softening(const BondLaw& law, double eps);

struct BondKinematics {
  V4 n;           // unit, from a to b
  double ca, cb;  // distances from the centres to the bond's contact point
  V4 vt;          // tangential relative velocity of b's contact point
  double vn;      // normal relative velocity (positive separating)
  V4 dtheta;      // (omega_b - omega_a) dt
};

struct BondLoads {
  V4 fb, tb, ta; // force on b (a gets -fb), torques on b and a
};

// One step of the bond law; returns the loads and updates the stored forces. Breaks the bond
// (returning no load) when a strength is exceeded.
BondLoads bond_step(Bond& b, const BondKinematics& k, double distance, double dt);

} // namespace interlock::solver::contact
