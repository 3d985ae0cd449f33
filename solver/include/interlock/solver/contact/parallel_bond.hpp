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

// A batch of intact bonds as arrays (the pair loop's layout, interactions: bond_forces): the
// kinematics and the state in, the state and the loads out. The bond law runs over the arrays
// without branches, so the compiler vectorises it.
constexpr int kBondBatch = 32;
struct BondBatch {
  int n = 0;
  std::int32_t k[kBondBatch], i[kBondBatch], j[kBondBatch];
  // In: centre distance vector a->b, radii, velocities and spins of a and b.
  alignas(64) double dx[kBondBatch], dy[kBondBatch], dz[kBondBatch], ra[kBondBatch], rb[kBondBatch];
  alignas(64) double vax[kBondBatch], vay[kBondBatch], vaz[kBondBatch], vbx[kBondBatch], vby[kBondBatch],
      vbz[kBondBatch];
  alignas(64) double wax[kBondBatch], way[kBondBatch], waz[kBondBatch], wbx[kBondBatch], wby[kBondBatch],
      wbz[kBondBatch];
  // The bond's constants (with the law's table; viscous 1 with a Maxwell arm, relax its factor
  // exp(-dt / tau_v) over the step) and the linear contact's beside it.
  alignas(64) double d0[kBondBatch], kn[kBondBatch], ks[kBondBatch], area[kBondBatch], inertia[kBondBatch],
      polar[kBondBatch], rbar[kBondBatch], eps1[kBondBatch], eps2[kBondBatch], l1[kBondBatch], l2[kBondBatch],
      l3[kBondBatch], viscous[kBondBatch], relax[kBondBatch], sigma_c[kBondBatch], tau_c[kBondBatch];
  alignas(64) double ckn[kBondBatch], cks[kBondBatch], cgn[kBondBatch], cmu[kBondBatch], im[kBondBatch];
  // State, in and out.
  alignas(64) double last[kBondBatch], fn[kBondBatch], mt[kBondBatch], fv[kBondBatch];
  alignas(64) double fsx[kBondBatch], fsy[kBondBatch], fsz[kBondBatch], mbx[kBondBatch], mby[kBondBatch],
      mbz[kBondBatch], cfx[kBondBatch], cfy[kBondBatch], cfz[kBondBatch];
  // Out: broken (1) in this step, force on b (a gets its opposite), torques on b and a.
  alignas(64) double broke[kBondBatch];
  alignas(64) double fbx[kBondBatch], fby[kBondBatch], fbz[kBondBatch], tbx[kBondBatch], tby[kBondBatch],
      tbz[kBondBatch], tax[kBondBatch], tay[kBondBatch], taz[kBondBatch];
};

// One step of the bond law over the batch (PHYSICS.md "Linear parallel bond"): normal force,
// shear force, twisting and bending moments carried into the new bond plane and incremented;
// strengths checked (a broken bond gives no load and its state is cleared by the caller); the
// linear contact acting beside the bond from the reference distance d0 when closer than d0.
void bond_batch_law(BondBatch& b, double dt);

} // namespace interlock::solver::contact
