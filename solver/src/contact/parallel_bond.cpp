#include "interlock/solver/contact/parallel_bond.hpp"

#include "interlock/solver/contact/linear.hpp"

#include <algorithm>
#include <cmath>

namespace interlock::solver::contact {
namespace {
constexpr double kPi = 3.14159265358979323846;

// Carries a vector lying in the old bond plane into the plane normal to n, keeping its size.
inline void keep_in_plane(double nx, double ny, double nz, double& x, double& y, double& z) {
  const double m0 = std::sqrt(x * x + y * y + z * z);
  const double a = x * nx + y * ny + z * nz;
  const double tx = x - a * nx, ty = y - a * ny, tz = z - a * nz;
  const double m1 = std::sqrt(tx * tx + ty * ty + tz * tz);
  const bool keep = m0 != 0 && m1 > 0;
  const double s = m0 / (m1 > 0 ? m1 : 1.0);
  x = keep ? s * tx : 0.0;
  y = keep ? s * ty : 0.0;
  z = keep ? s * tz : 0.0;
}

inline double softening(double eps, double eps1, double eps2, double l1, double l2, double l3) {
  return eps <= 0 ? 1.0 : eps <= eps1 ? l1 : eps <= eps2 ? l2 : l3; // compression: initial modulus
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
  return softening(eps, law.eps1, law.eps2, law.l1, law.l2, law.l3);
}

void bond_batch_law(BondBlock& c, BondBatch& b, double dt) {
  const int n = c.n;
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double rbar = c.rbar[q], area = kPi * rbar * rbar, inertia = kPi * rbar * rbar * rbar * rbar / 4,
                 polar = 2 * inertia; // (make_bond's)
    // Kinematics: unit normal a->b, the contact point's distances from the centres, the
    // relative velocity of b's contact point, the relative rotation over the step.
    const double dist = std::sqrt(b.dx[q] * b.dx[q] + b.dy[q] * b.dy[q] + b.dz[q] * b.dz[q]);
    const double inv = 1.0 / dist;
    const double nx = inv * b.dx[q], ny = inv * b.dy[q], nz = inv * b.dz[q];
    const double ca = dist * b.ra[q] / (b.ra[q] + b.rb[q]), cb = dist - ca;
    const double wax = b.wax[q], way = b.way[q], waz = b.waz[q], wbx = b.wbx[q], wby = b.wby[q], wbz = b.wbz[q];
    const double vrx = (b.vbx[q] - cb * (wby * nz - wbz * ny)) - (b.vax[q] + ca * (way * nz - waz * ny));
    const double vry = (b.vby[q] - cb * (wbz * nx - wbx * nz)) - (b.vay[q] + ca * (waz * nx - wax * nz));
    const double vrz = (b.vbz[q] - cb * (wbx * ny - wby * nx)) - (b.vaz[q] + ca * (wax * ny - way * nx));
    const double vn = vrx * nx + vry * ny + vrz * nz;
    const double vtx = vrx - vn * nx, vty = vry - vn * ny, vtz = vrz - vn * nz;
    const double thx = dt * (wbx - wax), thy = dt * (wby - way), thz = dt * (wbz - waz);
    // Tangent form: the modulus at the strain reached acts on this step's increment.
    const double eps_mid = 0.5 * (c.last[q] + dist) / c.d0[q] - 1.0;
    const double lam = softening(eps_mid, b.eps1[q], b.eps2[q], b.l1[q], b.l2[q], b.l3[q]);
    c.last[q] = dist;
    const double inc = lam * c.kn[q] * area * vn * dt;
    const double fn = c.fn[q] + inc;
    double fsx = c.fsx[q], fsy = c.fsy[q], fsz = c.fsz[q];
    keep_in_plane(nx, ny, nz, fsx, fsy, fsz);
    const double cs = c.ks[q] * area * dt;
    fsx = fsx - cs * vtx, fsy = fsy - cs * vty, fsz = fsz - cs * vtz;
    const double tw = thx * nx + thy * ny + thz * nz;
    const double mt = c.mt[q] - c.ks[q] * polar * tw;
    double mbx = c.mbx[q], mby = c.mby[q], mbz = c.mbz[q];
    keep_in_plane(nx, ny, nz, mbx, mby, mbz);
    const double cm = lam * c.kn[q] * inertia;
    mbx = mbx - cm * (thx - tw * nx), mby = mby - cm * (thy - tw * ny), mbz = mbz - cm * (thz - tw * nz);
    const double fv = b.viscous[q] != 0 ? (c.fv[q] + inc) * b.relax[q] : c.fv[q];
    const double sigma = std::max(fn + fv, 0.0) / area +
                         std::sqrt(mbx * mbx + mby * mby + mbz * mbz) * rbar / inertia;
    const double tau = std::sqrt(fsx * fsx + fsy * fsy + fsz * fsz) / area +
                       std::abs(mt) * rbar / polar;
    const bool broke = sigma >= b.sigma_c[q] || tau >= b.tau_c[q];
    b.broke[q] = broke ? 1.0 : 0.0;
    c.fn[q] = fn, c.mt[q] = mt, c.fv[q] = fv;
    c.fsx[q] = fsx, c.fsy[q] = fsy, c.fsz[q] = fsz, c.mbx[q] = mbx, c.mby[q] = mby, c.mbz[q] = mbz;
    // The bond's loads: force on b, moments on b and a.
    const double mx = mt * nx + mbx, my = mt * ny + mby, mz = mt * nz + mbz;
    const double sx = ny * fsz - nz * fsy, sy = nz * fsx - nx * fsz, sz = nx * fsy - ny * fsx;
    double fbx = fsx - (fn + fv) * nx, fby = fsy - (fn + fv) * ny, fbz = fsz - (fn + fv) * nz;
    double tbx = mx + (-cb) * sx, tby = my + (-cb) * sy, tbz = mz + (-cb) * sz;
    double tax = (-1.0) * mx + (-ca) * sx, tay = (-1.0) * my + (-ca) * sy, taz = (-1.0) * mz + (-ca) * sz;
    // The linear contact beside the bond, from the reference distance d0 (history cleared apart).
    const double ov = c.d0[q] - dist;
    const bool touch = ov > 0;
    const double im = b.im[q];
    const double meff = (im > 0 ? 1.0 : 0.0) / (im > 0 ? im : 1.0);
    const double fc = normal_force(c.ckn[q], b.cgn[q], ov, vn, meff);
    const double spin = 0.5 * ((wax * nx + way * ny + waz * nz) + (wbx * nx + wby * ny + wbz * nz));
    double cfx = c.cfx[q], cfy = c.cfy[q], cfz = c.cfz[q];
    tangential_update(nx, ny, nz, vtx, vty, vtz, spin * dt, c.cks[q] * dt, b.cmu[q] * (fc > 0 ? fc : 0), cfx,
                      cfy, cfz);
    const double ux = ny * cfz - nz * cfy, uy = nz * cfx - nx * cfz, uz = nx * cfy - ny * cfx;
    fbx = touch ? fbx + (fc * nx + cfx) : fbx;
    fby = touch ? fby + (fc * ny + cfy) : fby;
    fbz = touch ? fbz + (fc * nz + cfz) : fbz;
    tbx = touch ? tbx + (-cb) * ux : tbx, tby = touch ? tby + (-cb) * uy : tby, tbz = touch ? tbz + (-cb) * uz : tbz;
    tax = touch ? tax + (-ca) * ux : tax, tay = touch ? tay + (-ca) * uy : tay, taz = touch ? taz + (-ca) * uz : taz;
    c.cfx[q] = touch ? cfx : 0.0, c.cfy[q] = touch ? cfy : 0.0, c.cfz[q] = touch ? cfz : 0.0;
    b.fbx[q] = fbx, b.fby[q] = fby, b.fbz[q] = fbz;
    b.tbx[q] = tbx, b.tby[q] = tby, b.tbz[q] = tbz, b.tax[q] = tax, b.tay[q] = tay, b.taz[q] = taz;
  }
}

} // namespace interlock::solver::contact
