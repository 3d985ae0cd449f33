// Sphere-sphere contact forces over the half neighbour list, in batches: the rows are scanned for
// touching pairs, a batch of them is gathered into arrays, the contact law runs over the arrays
// (the compiler vectorises it: no branches, contact/linear.hpp's component forms), and the loads
// are scattered back. Threads own contiguous blocks of rows (balanced by entries); a pair's loads
// go straight into the state when both spheres are in the thread's block, else to a short spill
// list applied afterwards in a fixed order (same result for the same thread count).
#include "interlock/solver/interactions.hpp"

#include "interlock/solver/contact/rolling.hpp"

#include <algorithm>
#include <omp.h>

namespace interlock::solver {
namespace {

constexpr int kBatch = 64;

// One batch of touching pairs as arrays: inputs, then outputs.
struct PairBatch {
  int n = 0;
  std::int32_t i[kBatch], k[kBatch];
  const contact::LinearParams* prm[kBatch];
  alignas(64) double dx[kBatch], dy[kBatch], dz[kBatch], ri[kBatch], rj[kBatch];
  alignas(64) double dvx[kBatch], dvy[kBatch], dvz[kBatch];
  alignas(64) double wix[kBatch], wiy[kBatch], wiz[kBatch], wjx[kBatch], wjy[kBatch], wjz[kBatch];
  alignas(64) double im[kBatch], kn[kBatch], ks[kBatch], gn[kBatch], mu[kBatch];
  alignas(64) double fsx[kBatch], fsy[kBatch], fsz[kBatch];
  alignas(64) double fx[kBatch], fy[kBatch], fz[kBatch], nx[kBatch], ny[kBatch], nz[kBatch], fn[kBatch];
  alignas(64) double tix[kBatch], tiy[kBatch], tiz[kBatch], tjx[kBatch], tjy[kBatch], tjz[kBatch];
};

// The linear contact over the batch (PHYSICS.md "Linear contact"): normal spring and dashpot,
// tangential spring with Coulomb slip; loads on j (force f, torque tj) and i (-f, ti).
void batch_law(PairBatch& b, double dt) {
  const int n = b.n;
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    const double r2 = b.dx[q] * b.dx[q] + b.dy[q] * b.dy[q] + b.dz[q] * b.dz[q];
    const double dist = std::sqrt(r2), inv = 1.0 / dist;
    const double nx = b.dx[q] * inv, ny = b.dy[q] * inv, nz = b.dz[q] * inv;
    const double ov = b.ri[q] + b.rj[q] - dist;
    const double ai = b.ri[q] - 0.5 * ov, aj = b.rj[q] - 0.5 * ov;
    // Contact-point velocity of j relative to i: dv - aj wj x n - ai wi x n.
    const double cix = b.wiy[q] * nz - b.wiz[q] * ny, ciy = b.wiz[q] * nx - b.wix[q] * nz,
                 ciz = b.wix[q] * ny - b.wiy[q] * nx;
    const double cjx = b.wjy[q] * nz - b.wjz[q] * ny, cjy = b.wjz[q] * nx - b.wjx[q] * nz,
                 cjz = b.wjx[q] * ny - b.wjy[q] * nx;
    const double vx = b.dvx[q] - aj * cjx - ai * cix, vy = b.dvy[q] - aj * cjy - ai * ciy,
                 vz = b.dvz[q] - aj * cjz - ai * ciz;
    const double vn = vx * nx + vy * ny + vz * nz;
    const double im = b.im[q];
    const double meff = (im != 0 ? 1.0 : 0.0) / (im + (im == 0 ? 1.0 : 0.0));
    const double fn = contact::normal_force(b.kn[q], b.gn[q], ov, vn, meff);
    const double spin = 0.5 * ((b.wix[q] + b.wjx[q]) * nx + (b.wiy[q] + b.wjy[q]) * ny +
                               (b.wiz[q] + b.wjz[q]) * nz);
    double sx = b.fsx[q], sy = b.fsy[q], sz = b.fsz[q];
    contact::tangential_update(nx, ny, nz, vx - vn * nx, vy - vn * ny, vz - vn * nz, spin * dt,
                               b.ks[q] * dt, b.mu[q] * std::max(fn, 0.0), sx, sy, sz);
    b.fsx[q] = sx, b.fsy[q] = sy, b.fsz[q] = sz;
    b.fx[q] = fn * nx + sx, b.fy[q] = fn * ny + sy, b.fz[q] = fn * nz + sz;
    b.nx[q] = nx, b.ny[q] = ny, b.nz[q] = nz, b.fn[q] = fn;
    // n x fs, the shear force's lever arm on each side.
    const double mx = ny * sz - nz * sy, my = nz * sx - nx * sz, mz = nx * sy - ny * sx;
    b.tjx[q] = -aj * mx, b.tjy[q] = -aj * my, b.tjz[q] = -aj * mz;
    b.tix[q] = -ai * mx, b.tiy[q] = -ai * my, b.tiz[q] = -ai * mz;
  }
}

void gather(const Particles& P, const NeighborList& nl, const ContactTable& t, PairBatch& b) {
  for (int q = 0; q < b.n; ++q) {
    const int i = b.i[q], k = b.k[q], j = nl.j[k];
    const V4 &pi = P.pos[i], &pj = P.pos[j];
    b.dx[q] = pj.x - pi.x, b.dy[q] = pj.y - pi.y, b.dz[q] = pj.z - pi.z;
    b.ri[q] = pi.w, b.rj[q] = pj.w;
    const V4 &vi = P.vel[i], &vj = P.vel[j];
    b.dvx[q] = vj.x - vi.x, b.dvy[q] = vj.y - vi.y, b.dvz[q] = vj.z - vi.z;
    const V4 &wi = P.omega[i], &wj = P.omega[j];
    b.wix[q] = wi.x, b.wiy[q] = wi.y, b.wiz[q] = wi.z;
    b.wjx[q] = wj.x, b.wjy[q] = wj.y, b.wjz[q] = wj.z;
    b.im[q] = P.inv_mass_c[i] + P.inv_mass_c[j];
    b.prm[q] = &t.get(P.material[i], P.material[j]);
    const auto& prm = *b.prm[q];
    const auto s = contact::stiffness(prm, std::min(pi.w, pj.w), pi.w + pj.w);
    b.kn[q] = s.kn, b.ks[q] = s.ks, b.gn[q] = prm.gamma_n, b.mu[q] = prm.mu;
    const V4& h = nl.fs[k];
    b.fsx[q] = h.x, b.fsy[q] = h.y, b.fsz[q] = h.z;
  }
}

// Loads of the batch into (F, T) for spheres below `own_end` (the thread's block), else spills.
void scatter(const Particles& P, NeighborList& nl, PairBatch& b, double dt, int own_end,
             std::vector<V4>& F, std::vector<V4>& T, std::vector<PairSpill>& spill) {
  for (int q = 0; q < b.n; ++q) {
    const int i = b.i[q], k = b.k[q], j = nl.j[k];
    nl.fs[k] = V4{b.fsx[q], b.fsy[q], b.fsz[q], 1};
    const V4 f{b.fx[q], b.fy[q], b.fz[q], 0};
    V4 ti{b.tix[q], b.tiy[q], b.tiz[q], 0}, tj{b.tjx[q], b.tjy[q], b.tjz[q], 0};
    const auto& prm = *b.prm[q];
    if (prm.rolling == 1) {
      const V4 n{b.nx[q], b.ny[q], b.nz[q], 0};
      const double rs = b.ri[q] + b.rj[q];
      contact::rolling_moment(prm.mu_r, b.kn[q], b.ri[q] * b.rj[q] / rs, n,
                              dt * (P.omega[j] - P.omega[i]), b.fn[q], nl.mr[k]);
      add(tj, nl.mr[k]);
      sub(ti, nl.mr[k]);
    }
    sub(F[i], f);
    add(T[i], ti);
    if (j < own_end) {
      add(F[j], f);
      add(T[j], tj);
    } else {
      spill.push_back({j, f, tj});
    }
  }
  b.n = 0;
}

// Rows [lo, hi): touching pairs into batches; pairs apart lose their history. Branch-free
// (whether a pair touches is a coin toss for the predictor): indices are written, then counted.
void rows(Particles& P, NeighborList& nl, const ContactTable& t, double dt, int lo, int hi,
          PairBatch& b, std::vector<PairSpill>& spill) {
  int c = 0;
  auto flush = [&] {
    b.n = c;
    gather(P, nl, t, b);
    batch_law(b, dt);
    scatter(P, nl, b, dt, hi, P.force, P.torque, spill);
    c = 0;
  };
  std::int32_t apart[kBatch];
  for (int i = lo; i < hi; ++i) {
    const V4 pi = P.pos[i];
    const int k0 = nl.start[i], k1 = nl.start[i + 1];
    for (int k = k0; k < k1;) {
      // At most kBatch entries at a time, so neither list can overflow.
      const int kend = std::min(k1, k + (kBatch - c));
      int a = 0;
      for (; k < kend; ++k) {
        const int j = nl.j[k];
        const V4& pj = P.pos[j];
        // What the gather will read, on its way while the batch fills.
        __builtin_prefetch(&P.vel[j]);
        __builtin_prefetch(&P.omega[j]);
        // What the gather and the scatter will read, on its way while the batch fills.
        const double dx = pj.x - pi.x, dy = pj.y - pi.y, dz = pj.z - pi.z, rs = pi.w + pj.w;
        const bool touch = dx * dx + dy * dy + dz * dz < rs * rs;
        b.i[c] = i;
        b.k[c] = k;
        c += touch;
        apart[a] = k;
        a += !touch & (nl.fs[k].w != 0);
      }
      for (int q = 0; q < a; ++q) {
        nl.fs[apart[q]] = V4{};
        nl.mr[apart[q]] = V4{};
      }
      if (c == kBatch)
        flush();
    }
  }
  if (c > 0)
    flush();
}

} // namespace

void pair_forces(Particles& P, NeighborList& nl, const ContactTable& t, double dt, int threads,
                 ThreadBuffers& tb) {
  const int n = static_cast<int>(P.size());
  if (n == 0)
    return;
  threads = std::max(1, std::min(threads, n));
  tb.spill.resize(threads);
  if (threads == 1) { // small scenes take many cheap steps: no team, no allocation
    static thread_local PairBatch batch;
    tb.spill[0].clear();
    rows(P, nl, t, dt, 0, n, batch, tb.spill[0]);
    return;
  }
  // Blocks of rows with about equal numbers of entries.
  std::vector<int> cut(threads + 1, n);
  cut[0] = 0;
  const long entries = nl.start[n];
  for (int q = 1, i = 0; q < threads; ++q) {
    const long target = entries * q / threads;
    while (i < n && nl.start[i] < target)
      ++i;
    cut[q] = i;
  }
#pragma omp parallel num_threads(threads)
  {
    static thread_local PairBatch batch;
    const int q = omp_get_thread_num();
    auto& mine = tb.spill[q];
    mine.clear();
    rows(P, nl, t, dt, cut[q], cut[q + 1], batch, mine);
#pragma omp barrier
    // Block q takes the spills of the blocks before it, in block order.
    for (int o = 0; o < q; ++o)
      for (const auto& s : tb.spill[o])
        if (s.i >= cut[q] && s.i < cut[q + 1]) {
          add(P.force[s.i], s.f);
          add(P.torque[s.i], s.t);
        }
  }
}

} // namespace interlock::solver
