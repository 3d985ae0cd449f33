#pragma once
// Linear parallel bond (Potyondy & Cundall 2004; seed 001 eqs 1-8) with the strain-softening
// table of seed 000 (eqs 1-2) and optional strengths. PHYSICS.md "Linear parallel bond".
// Choices (docs/physics.md): strain from the distance at formation, eps = (D - d0)/d0;
// tangent form (the current modulus acts on each increment, so the force-strain curve is
// piecewise linear and continuous); softening scales the normal and bending stiffness, in
// tension only; shear and twist keep their initial stiffness.
#include "interlock/solver/vec.hpp"

#include <cstdint>
#include <vector>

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

// Up to kBondBatch intact bonds as arrays (the pair loop's layout), kept between steps while the
// engine steps (interactions: BondBlocks): the spheres' places in memory, the constants that
// differ from bond to bond (the section's A, I, J follow from R_bar as in make_bond), the row of
// the law they share (BondRows) and the state. The bond law runs over a block without branches,
// so the compiler vectorises it.
constexpr int kBondBatch = 32;
struct BondBlock {
  int n = 0;
  int one_row = -1; // the row of every bond in the block, or -1
  std::int32_t i[kBondBatch], j[kBondBatch], row[kBondBatch];
  alignas(64) double d0[kBondBatch], kn[kBondBatch], ks[kBondBatch], rbar[kBondBatch];
  alignas(64) double ckn[kBondBatch], cks[kBondBatch]; // the linear contact's beside the bond
  // State, in and out.
  alignas(64) double last[kBondBatch], fn[kBondBatch], mt[kBondBatch], fv[kBondBatch];
  alignas(64) double fsx[kBondBatch], fsy[kBondBatch], fsz[kBondBatch], mbx[kBondBatch], mby[kBondBatch],
      mbz[kBondBatch], cfx[kBondBatch], cfy[kBondBatch], cfz[kBondBatch];
};

// What bonds share, one row per law and material pair: the softening table, the strengths, the
// Maxwell arm (viscous 1 with one, relax its factor exp(-dt / tau_v) over the step), and the
// damping and friction of the linear contact beside the bond.
struct BondRows {
  std::vector<double> eps1, eps2, l1, l2, l3, sigma_c, tau_c, tau_v, viscous, relax, cgn, cmu;
  std::vector<int> mat_a, mat_b; // the row's material pair
};

// A block's step in and out (scratch): the kinematics and the rows' constants in, the loads out.
struct BondBatch {
  // In: centre distance vector a->b, radii, velocities and spins of a and b, 1/m_a + 1/m_b.
  alignas(64) double dx[kBondBatch], dy[kBondBatch], dz[kBondBatch], ra[kBondBatch], rb[kBondBatch];
  alignas(64) double vax[kBondBatch], vay[kBondBatch], vaz[kBondBatch], vbx[kBondBatch], vby[kBondBatch],
      vbz[kBondBatch];
  alignas(64) double wax[kBondBatch], way[kBondBatch], waz[kBondBatch], wbx[kBondBatch], wby[kBondBatch],
      wbz[kBondBatch];
  alignas(64) double im[kBondBatch];
  // The bonds' rows (BondRows), copied for the block; filled_row: the row they all hold (-1: mixed
  // or not yet), so that a run of blocks of one row copies it once a step.
  int filled_row = -1;
  alignas(64) double eps1[kBondBatch], eps2[kBondBatch], l1[kBondBatch], l2[kBondBatch], l3[kBondBatch],
      sigma_c[kBondBatch], tau_c[kBondBatch], viscous[kBondBatch], relax[kBondBatch], cgn[kBondBatch],
      cmu[kBondBatch];
  // Out: broken (1) in this step, force on b (a gets its opposite), torques on b and a.
  alignas(64) double broke[kBondBatch];
  alignas(64) double fbx[kBondBatch], fby[kBondBatch], fbz[kBondBatch], tbx[kBondBatch], tby[kBondBatch],
      tbz[kBondBatch], tax[kBondBatch], tay[kBondBatch], taz[kBondBatch];
};

// One step of the bond law over the block (PHYSICS.md "Linear parallel bond"), its kinematics in
// b with the rows' constants: normal force, shear force, twisting and bending moments carried into the new bond plane and
// incremented; strengths checked (a broken bond gives no load and its state is cleared by the
// caller); the linear contact acting beside the bond from the reference distance d0 when closer
// than d0.
void bond_batch_law(BondBlock& c, BondBatch& b, double dt);

} // namespace interlock::solver::contact
