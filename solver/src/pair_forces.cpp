// Sphere-sphere contact forces over the half neighbour list, in batches: the rows are scanned for
// touching pairs, a batch of them is gathered into arrays, the contact law runs over the arrays
// (the compiler vectorises it: no branches, contact/linear.hpp's component forms), and the loads
// are scattered back. Threads own contiguous blocks of rows and spheres (the step's ranges); a
// sphere's loads are summed in the one-thread order whatever the blocks (below), so the result
// is the same bit for bit for any thread count and any cut between the blocks.
#include "interlock/solver/interactions.hpp"

#include "interlock/solver/contact/rolling.hpp"
#include "simd_columns.hpp"

#include <algorithm>
#include <atomic>
#include <functional>
#include <omp.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace interlock::solver {
namespace {

constexpr int kBatch = 64;

// State beyond the caches (far_state_bytes): the scan prefetches what the gather and later
// entries read, and the loads are cleared with stores that do not first read the lines
// (docs/performance.md, 2026-12-25 afternoon).
bool far(const Particles& P) { return P.size() * sizeof(V4) > far_state_bytes; }
// Entries ahead, beyond the caches: the partner's position, and the history (a stream the
// hardware prefetcher does not keep up with: +8 % at 10^6 for 128 entries, 4 KB, ahead).
constexpr int kAhead = 32, kHistoryAhead = 128;

// After streaming stores (far states): they are seen before what follows.
void clear_fence(const Particles& P) {
#if defined(__AVX2__)
  if (far(P))
    _mm_sfence();
#endif
}

// Force and torque of [lo, hi) to zero (`fence`: then clear_fence; without, the caller's).
void clear_loads(Particles& P, int lo, int hi, bool fence = true) {
#if defined(__AVX2__)
  if (far(P)) {
    const __m256d z = _mm256_setzero_pd();
    for (int i = lo; i < hi; ++i) {
      _mm256_stream_pd(&P.force[i].x, z);
      _mm256_stream_pd(&P.torque[i].x, z);
    }
    if (fence)
      clear_fence(P);
    return;
  }
#endif
  std::fill(P.force.begin() + lo, P.force.begin() + hi, V4{});
  std::fill(P.torque.begin() + lo, P.torque.begin() + hi, V4{});
}

// One batch of touching pairs as arrays: inputs, then outputs.
struct PairBatch {
  int n = 0;
  struct alignas(16) Pair {
    std::int32_t i, j, k; // the spheres and the list entry
  } ij[kBatch];
  // One parameter set for the whole batch (one material), else one a pair in prm and the
  // parameter arrays below.
  const contact::LinearParams* uniform = nullptr;
  const contact::LinearParams* prm[kBatch];
  alignas(64) V4 sep[kBatch]; // the scan's: separation (j's centre minus i's) and ri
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
// kParams: the pair's parameters from the batch's arrays (kPerPair) or from the one set of the
// batch, its stiffness given (kDirect) or from the radii (kDeformability).
enum LawParams { kPerPair, kDirect, kDeformability };
template <LawParams kParams>
void batch_law(PairBatch& b, double dt) {
  const int n = b.n;
  const contact::LinearParams u = kParams == kPerPair ? contact::LinearParams{} : *b.uniform;
  const double ukn = u.kn, uks = u.ks, emod = u.emod, kappa = u.kappa, ugn = u.gamma_n, umu = u.mu;
#pragma omp simd
  for (int q = 0; q < n; ++q) {
    double kn, ks, gn = ugn, mu = umu;
    if constexpr (kParams == kPerPair) {
      kn = b.kn[q], ks = b.ks[q], gn = b.gn[q], mu = b.mu[q];
    } else if constexpr (kParams == kDirect) {
      kn = ukn, ks = uks;
    } else {
      const double ri = b.ri[q], rj = b.rj[q];
      const auto s = contact::deformability_stiffness(emod, kappa, std::min(ri, rj), ri + rj);
      kn = s.kn, ks = s.ks;
    }
    if constexpr (kParams != kPerPair)
      b.kn[q] = kn; // the rolling moment's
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
    const double fn = contact::normal_force(kn, gn, ov, vn, meff);
    const double spin = 0.5 * ((b.wix[q] + b.wjx[q]) * nx + (b.wiy[q] + b.wjy[q]) * ny +
                               (b.wiz[q] + b.wjz[q]) * nz);
    double sx = b.fsx[q], sy = b.fsy[q], sz = b.fsz[q];
    contact::tangential_update(nx, ny, nz, vx - vn * nx, vy - vn * ny, vz - vn * nz, spin * dt,
                               ks * dt, mu * std::max(fn, 0.0), sx, sy, sz);
    b.fsx[q] = sx, b.fsy[q] = sy, b.fsz[q] = sz;
    b.fx[q] = fn * nx + sx, b.fy[q] = fn * ny + sy, b.fz[q] = fn * nz + sz;
    b.nx[q] = nx, b.ny[q] = ny, b.nz[q] = nz, b.fn[q] = fn;
    // n x fs, the shear force's lever arm on each side.
    const double mx = ny * sz - nz * sy, my = nz * sx - nx * sz, mz = nx * sy - ny * sx;
    b.tjx[q] = -aj * mx, b.tjy[q] = -aj * my, b.tjz[q] = -aj * mz;
    b.tix[q] = -ai * mx, b.tiy[q] = -ai * my, b.tiz[q] = -ai * mz;
  }
}

void law(PairBatch& b, double dt) {
  if (!b.uniform)
    batch_law<kPerPair>(b, dt);
  else if (b.uniform->deformability)
    batch_law<kDeformability>(b, dt);
  else
    batch_law<kDirect>(b, dt);
}

// The batch's pairs' states into its arrays (the separation and radii are there already: the
// scan that found the pair wrote them): the velocities, spins and histories four pairs at a time
// where the machine has AVX2 (the padded vectors turned into columns; the same subtractions as
// the one-pair code, so the same numbers), then the material's parameters.
void gather(const Particles& P, const NeighborList& nl, const ContactTable& t, PairBatch& b) {
  int q0 = 0;
#if defined(__AVX2__)
  for (; q0 + 4 <= b.n; q0 += 4) {
    __m256d dv[4], wi[4], wj[4], h[4];
    columns(load(b.sep[q0]), load(b.sep[q0 + 1]), load(b.sep[q0 + 2]), load(b.sep[q0 + 3]),
            b.dx + q0, b.dy + q0, b.dz + q0, b.ri + q0);
    for (int u = 0; u < 4; ++u) {
      const auto [i, j, k] = b.ij[q0 + u];
      dv[u] = _mm256_sub_pd(load(P.vel[j]), load(P.vel[i]));
      wi[u] = load(P.omega[i]);
      wj[u] = load(P.omega[j]);
      // What the scatter will add to, on its way while the law runs.
      __builtin_prefetch(&P.force[j], 1);
      __builtin_prefetch(&P.torque[j], 1);
      h[u] = load(nl.fs[k]);
      b.im[q0 + u] = P.inv_mass_c[i] + P.inv_mass_c[j];
    }
    columns(dv[0], dv[1], dv[2], dv[3], b.dvx + q0, b.dvy + q0, b.dvz + q0);
    columns(wi[0], wi[1], wi[2], wi[3], b.wix + q0, b.wiy + q0, b.wiz + q0);
    columns(wj[0], wj[1], wj[2], wj[3], b.wjx + q0, b.wjy + q0, b.wjz + q0);
    columns(h[0], h[1], h[2], h[3], b.fsx + q0, b.fsy + q0, b.fsz + q0);
  }
#endif
  for (int q = q0; q < b.n; ++q) {
    const auto [i, j, k] = b.ij[q];
    const V4& d = b.sep[q];
    b.dx[q] = d.x, b.dy[q] = d.y, b.dz[q] = d.z, b.ri[q] = d.w;
    const V4 &vi = P.vel[i], &vj = P.vel[j];
    b.dvx[q] = vj.x - vi.x, b.dvy[q] = vj.y - vi.y, b.dvz[q] = vj.z - vi.z;
    const V4 &wi = P.omega[i], &wj = P.omega[j];
    b.wix[q] = wi.x, b.wiy[q] = wi.y, b.wiz[q] = wi.z;
    b.wjx[q] = wj.x, b.wjy[q] = wj.y, b.wjz[q] = wj.z;
    const V4& h = nl.fs[k];
    b.fsx[q] = h.x, b.fsy[q] = h.y, b.fsz[q] = h.z;
    b.im[q] = P.inv_mass_c[i] + P.inv_mass_c[j];
  }
  b.uniform = t.n == 1 ? &t.p[0] : nullptr; // one material: one parameter set, in the law
  if (b.uniform)
    return;
  for (int q = 0; q < b.n; ++q) {
    const int i = b.ij[q].i, j = b.ij[q].j;
    b.prm[q] = &t.get(P.material[i], P.material[j]);
    const auto& prm = *b.prm[q];
    const auto s = contact::stiffness(prm, std::min(b.ri[q], b.rj[q]), b.ri[q] + b.rj[q]);
    b.kn[q] = s.kn, b.ks[q] = s.ks, b.gn[q] = prm.gamma_n, b.mu[q] = prm.mu;
  }
}

// A pair's loads into the state: i's always, j's if below `own_end` (the thread's block; a
// partner beyond it is loaded by its own block's thread). With AVX2 as whole vectors (the loads'
// w are 0, so the state's w stay as they are).
#if defined(__AVX2__)
inline void put(Particles& P, int i, int j, __m256d f, __m256d ti, __m256d tj, int own_end) {
  _mm256_store_pd(&P.force[i].x, _mm256_sub_pd(load(P.force[i]), f));
  _mm256_store_pd(&P.torque[i].x, _mm256_add_pd(load(P.torque[i]), ti));
  if (j < own_end) {
    _mm256_store_pd(&P.force[j].x, _mm256_add_pd(load(P.force[j]), f));
    _mm256_store_pd(&P.torque[j].x, _mm256_add_pd(load(P.torque[j]), tj));
  }
}
inline void put(Particles& P, int i, int j, const V4& f, const V4& ti, const V4& tj, int own_end) {
  put(P, i, j, load(f), load(ti), load(tj), own_end);
}
#else
inline void put(Particles& P, int i, int j, const V4& f, const V4& ti, const V4& tj, int own_end) {
  sub(P.force[i], f);
  add(P.torque[i], ti);
  if (j < own_end) {
    add(P.force[j], f);
    add(P.torque[j], tj);
  }
}
#endif

// Loads of the batch into the state and the histories into the list: four pairs at a time
// where the machine has AVX2 and none of the four rolls (columns turned back into padded
// vectors), one at a time otherwise.
void scatter(Particles& P, NeighborList& nl, PairBatch& b, double dt, int own_end) {
  int q0 = 0;
#if defined(__AVX2__)
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  for (; q0 + 4 <= b.n; q0 += 4) {
    if (b.uniform ? b.uniform->rolling
                  : b.prm[q0]->rolling | b.prm[q0 + 1]->rolling | b.prm[q0 + 2]->rolling |
                        b.prm[q0 + 3]->rolling)
      break;
    __m256d f[4], ti[4], tj[4], h[4];
    from_columns(b.fx + q0, b.fy + q0, b.fz + q0, zero, f);
    from_columns(b.tix + q0, b.tiy + q0, b.tiz + q0, zero, ti);
    from_columns(b.tjx + q0, b.tjy + q0, b.tjz + q0, zero, tj);
    from_columns(b.fsx + q0, b.fsy + q0, b.fsz + q0, one, h);
    for (int u = 0; u < 4; ++u) {
      const auto& e = b.ij[q0 + u];
      _mm256_store_pd(&nl.fs[e.k].x, h[u]);
      put(P, e.i, e.j, f[u], ti[u], tj[u], own_end);
    }
  }
#endif
  for (int q = q0; q < b.n; ++q) {
    const auto [i, j, k] = b.ij[q];
    nl.fs[k] = V4{b.fsx[q], b.fsy[q], b.fsz[q], 1};
    const V4 f{b.fx[q], b.fy[q], b.fz[q], 0};
    V4 ti{b.tix[q], b.tiy[q], b.tiz[q], 0}, tj{b.tjx[q], b.tjy[q], b.tjz[q], 0};
    const auto& prm = b.uniform ? *b.uniform : *b.prm[q];
    if (prm.rolling == 1) {
      const V4 n{b.nx[q], b.ny[q], b.nz[q], 0};
      const double rs = b.ri[q] + b.rj[q];
      contact::rolling_moment(prm.mu_r, b.kn[q], b.ri[q] * b.rj[q] / rs, n,
                              dt * (P.omega[j] - P.omega[i]), b.fn[q], nl.mr[k]);
      add(tj, nl.mr[k]);
      sub(ti, nl.mr[k]);
    }
    put(P, i, j, f, ti, tj, own_end);
  }
  b.n = 0;
}

// The partner's side only (the boundary pass, below): force and torque on j, histories only
// read (the rolling moment's update on a copy).
void scatter_partner(Particles& P, const NeighborList& nl, PairBatch& b, double dt) {
  for (int q = 0; q < b.n; ++q) {
    const auto [i, j, k] = b.ij[q];
    const V4 f{b.fx[q], b.fy[q], b.fz[q], 0};
    V4 tj{b.tjx[q], b.tjy[q], b.tjz[q], 0};
    const auto& prm = b.uniform ? *b.uniform : *b.prm[q];
    if (prm.rolling == 1) {
      const V4 n{b.nx[q], b.ny[q], b.nz[q], 0};
      const double rs = b.ri[q] + b.rj[q];
      V4 m = nl.mr[k];
      contact::rolling_moment(prm.mu_r, b.kn[q], b.ri[q] * b.rj[q] / rs, n,
                              dt * (P.omega[j] - P.omega[i]), b.fn[q], m);
      add(tj, m);
    }
    add(P.force[j], f);
    add(P.torque[j], tj);
  }
  b.n = 0;
}

// Entries [k, kend) into the batch from slot n on; returns the new count. Each entry's
// separation and its row sphere's radius go in as one padded vector (sep), its partner's radius
// beside it; branch-free (whether a pair touches is a coin toss for the predictor): every entry
// is written, then counted, so that the batch's stores do not wait on the test. A pair that
// comes apart (rare, so the branch is foreseen) loses its history. Few memory operations an entry
// (this loop is bound by them): the positions loaded whole, the list's arrays through pointers
// the batch's stores cannot alias (a function of its own, so that they stay in registers).
// kPartnerOnly (the boundary pass): only the pairs whose partner is in [jlo, jhi) count, and
// the histories are only read. kFar (far(P)): the partner's contact mass, the position of the
// partner kAhead entries on and the history kHistoryAhead entries on (up to entry klast)
// prefetched too.
template <bool kPartnerOnly, bool kFar>
__attribute__((noinline)) int scan_into(const std::int32_t* __restrict row,
                                        const std::int32_t* __restrict partner,
                                        const V4* __restrict pos, const V4* __restrict vel,
                                        const V4* __restrict omega, const double* __restrict imc,
                                        V4* __restrict fs, V4* __restrict mr, int k, int kend,
                                        int klast, PairBatch* __restrict b, int n, int jlo,
                                        int jhi) {
  for (; k < kend; ++k) {
    const int i = row[k], j = partner[k];
    // What the gather will read, on its way while the batch fills.
    __builtin_prefetch(&vel[j]);
    __builtin_prefetch(&omega[j]);
    if constexpr (kFar) {
      __builtin_prefetch(&imc[j]);
      __builtin_prefetch(&pos[partner[std::min(k + kAhead, klast)]]);
      __builtin_prefetch(&fs[std::min(k + kHistoryAhead, klast)]);
    }
#if defined(__AVX2__)
    const __m256d pi = load(pos[i]), pj = load(pos[j]);
    // dx, dy, dz and rj - ri; the same subtractions as the components', so the same numbers.
    const __m256d d = _mm256_sub_pd(pj, pi);
    const __m256d sq = _mm256_mul_pd(d, d);
    const __m128d sxy = _mm256_castpd256_pd128(sq), szw = _mm256_extractf128_pd(sq, 1);
    // (dx^2 + dy^2) + dz^2, in the components' order.
    const __m128d r2 = _mm_add_sd(_mm_add_sd(sxy, _mm_unpackhi_pd(sxy, sxy)), szw);
    const double rj = pos[j].w, rs = pos[i].w + rj; // from memory: this loop has few shuffles
    int touch = _mm_comilt_sd(r2, _mm_set_sd(rs * rs));
    _mm256_store_pd(&b->sep[n].x, _mm256_blend_pd(d, pi, 0x8)); // dx, dy, dz, ri
    b->rj[n] = rj;
#else
    const V4 &pi = pos[i], &pj = pos[j];
    const double dx = pj.x - pi.x, dy = pj.y - pi.y, dz = pj.z - pi.z, rs = pi.w + pj.w;
    int touch = dx * dx + dy * dy + dz * dz < rs * rs;
    b->sep[n] = V4{dx, dy, dz, pi.w};
    b->rj[n] = pj.w;
#endif
    auto& e = b->ij[n]; // written whether or not the pair touches; kept only if it does
    e.i = i, e.j = j, e.k = k;
    if constexpr (kPartnerOnly) {
      n += touch & (j >= jlo) & (j < jhi);
    } else {
      n += touch;
      const int held = fs[k].w != 0; // bitwise, not &&: no branch on the touch
      if (__builtin_expect(held & (touch ^ 1), 0)) {
        fs[k] = V4{};
        mr[k] = V4{};
      }
    }
  }
  return n;
}

// Entries [k, k1) through scan_into, at most a batch at a time, `flush` on each full batch.
template <bool kPartnerOnly, class Flush>
void scan(Particles& P, NeighborList& nl, int k, int k1, PairBatch& b, int& c, Flush&& flush,
          int jlo = 0, int jhi = 0) {
  const auto into = far(P) ? scan_into<kPartnerOnly, true> : scan_into<kPartnerOnly, false>;
  const int klast = static_cast<int>(nl.j.size()) - 1;
  while (k < k1) {
    const int kend = std::min(k1, k + (kBatch - c)); // so the batch cannot overflow
    c = into(nl.row.data(), nl.j.data(), P.pos.data(), P.vel.data(), P.omega.data(),
             P.inv_mass_c.data(), nl.fs.data(), nl.mr.data(), k, kend, klast, &b, c, jlo, jhi);
    k = kend;
    if (c == kBatch)
      flush();
  }
}

// Rows [lo, hi): touching pairs into batches; pairs apart lose their history. One loop over the
// rows' entries (each entry's row from nl.row, so no branch at each row's end) and branch-free
// (whether a pair touches is a coin toss for the predictor): indices are written, then counted.
// Partners from `own_end` on get no loads here. Before row `wait_row` the histories may be being
// read by other threads' boundary passes: wait until `ready` says they are done.
void rows(Particles& P, NeighborList& nl, const ContactTable& t, double dt, int lo, int hi,
          int own_end, PairBatch& b, int wait_row = -1, const std::function<void()>& ready = {}) {
  int c = 0;
  auto flush = [&] {
    b.n = c;
    gather(P, nl, t, b);
    law(b, dt);
    scatter(P, nl, b, dt, own_end);
    c = 0;
  };
  if (lo <= wait_row && wait_row < hi) {
    scan<false>(P, nl, nl.start[lo], nl.start[wait_row], b, c, flush);
    ready();
    scan<false>(P, nl, nl.start[wait_row], nl.start[hi], b, c, flush);
  } else {
    scan<false>(P, nl, nl.start[lo], nl.start[hi], b, c, flush);
  }
  if (c > 0)
    flush();
}

// The boundary pass of the block [lo, hi): the touching pairs of earlier rows [from, lo) whose
// partner is in the block, in row order, loading the partner only (their row's thread loads the
// other side and keeps the histories). A sphere's loads thus come in the one-thread order: the
// rows before it (these first, then its block's), then its own row.
void boundary(Particles& P, NeighborList& nl, const ContactTable& t, double dt, int from,
              int lo, int hi, PairBatch& b) {
  int c = 0;
  auto flush = [&] {
    b.n = c;
    gather(P, nl, t, b);
    law(b, dt);
    scatter_partner(P, nl, b, dt);
    c = 0;
  };
  scan<true>(P, nl, nl.start[from], nl.start[lo], b, c, flush, lo, hi);
  if (c > 0)
    flush();
}

// The list's derived arrays, made once a build: row[k], the row of entry k (the scan's), and
// reach[i], the last partner of rows 0..i (the rows from the first whose reach gets into a block
// are those the block's boundary pass reads).
void derive(NeighborList& nl, int n) {
  if (nl.row.size() != nl.j.size()) {
    nl.row.resize(nl.j.size());
    for (int i = 0; i < n; ++i)
      std::fill(nl.row.begin() + nl.start[i], nl.row.begin() + nl.start[i + 1], i);
  }
  if (nl.reach.size() != static_cast<size_t>(n)) {
    nl.reach.resize(n);
    std::int32_t m = -1;
    for (int i = 0; i < n; ++i) {
      if (nl.start[i + 1] > nl.start[i])
        m = std::max(m, nl.j[nl.start[i + 1] - 1]);
      nl.reach[i] = m;
    }
  }
}

// Each thread's batch scratch (25 KB), kept between steps.
PairBatch& thread_batch() {
  static thread_local PairBatch batch;
  return batch;
}

} // namespace

PairTeam::PairTeam(Particles& P, NeighborList& nl, const ContactTable& t, double dt, const ThreadRanges& r)
    : P_(P), nl_(nl), t_(t), dt_(dt), cut_(r.cut), rows_done_(r.cut.size() - 1) {
  derive(nl, static_cast<int>(P.size()));
}

int PairTeam::first_reaching(int c) const {
  return static_cast<int>(std::lower_bound(nl_.reach.begin(), nl_.reach.begin() + c, c) - nl_.reach.begin());
}

// Block q: its loads cleared, then (q > 0) its boundary pass. The pass reads the earlier rows'
// spheres and histories, which the other core wrote last: they are asked for while the loads
// are cleared, a few lines after each chunk of 32 spheres (docs/performance.md, 2026-12-25
// evening; asking the first block for the later block's spheres its last rows reach cost more
// than it gave).
void PairTeam::open(int q) {
  const int lo = cut_[q], hi = cut_[q + 1];
  if (q == 0) {
    clear_loads(P_, lo, hi);
    return;
  }
  const int from = first_reaching(lo);
  const int k0 = nl_.start[from], k1 = nl_.start[lo];
  const int sphere_lines = (lo - from + 1) / 2, history_lines = (k1 - k0 + 1) / 2;
  const int total = sphere_lines + history_lines, span = hi - lo;
  int asked = 0;
  constexpr int kChunk = 32;
  for (int c = lo; c < hi; c += kChunk) {
    clear_loads(P_, c, std::min(hi, c + kChunk), false);
    // As many lines as keep pace with the clear.
    const int until = static_cast<int>(static_cast<long>(total) * std::min(span, c - lo + kChunk) / span);
    for (; asked < until; ++asked) {
      if (asked < sphere_lines) {
        const int i = from + 2 * asked;
        __builtin_prefetch(&P_.pos[i]);
        __builtin_prefetch(&P_.vel[i]);
        __builtin_prefetch(&P_.omega[i]);
      } else {
        __builtin_prefetch(&nl_.fs[k0 + 2 * (asked - sphere_lines)]);
      }
    }
  }
  clear_fence(P_);
  boundary(P_, nl_, t_, dt_, from, lo, hi, thread_batch());
}

void PairTeam::block(int q) {
  const int threads = static_cast<int>(cut_.size()) - 1;
  open(q);
  passes_.fetch_add(1, std::memory_order_release);
  // The rows that later blocks' boundary passes read are changed only after those passes.
  const int lo = cut_[q], hi = cut_[q + 1];
  const int wait_row = q + 1 < threads ? std::max(lo, first_reaching(hi)) : -1;
  auto ready = [&] { wait_for(passes_, threads); };
  rows(P_, nl_, t_, dt_, lo, hi, hi, thread_batch(), wait_row, ready);
  rows_done_[q].store(1, std::memory_order_release);
}

void PairTeam::wait_to_move(int q) const {
  wait_for(passes_, static_cast<int>(cut_.size()) - 1);
  for (int p = 0; p < q; ++p)
    wait_for(rows_done_[p], 1);
}

void PairTeam::shared(int q, int& below, int& above) const {
  const int lo = cut_[q], hi = cut_[q + 1], threads = static_cast<int>(cut_.size()) - 1;
  below = q > 0 && lo > 0 ? std::clamp(nl_.reach[lo - 1] + 1, lo, hi) : lo;
  above = q + 1 < threads ? std::clamp(first_reaching(hi), lo, hi) : hi;
}

void PairTeam::all() { // every boundary pass before any row changes a history
  const int threads = static_cast<int>(cut_.size()) - 1;
  for (int q = 0; q < threads; ++q)
    open(q);
  for (int q = 0; q < threads; ++q)
    rows(P_, nl_, t_, dt_, cut_[q], cut_[q + 1], cut_[q + 1], thread_batch());
}

void pair_forces(Particles& P, NeighborList& nl, const ContactTable& t, double dt, ThreadRanges& r) {
  const int n = static_cast<int>(P.size());
  if (n == 0)
    return;
  const int threads = r.size() == n ? r.threads() : 1;
  if (threads == 1) { // small scenes take many cheap steps: no team, no allocation
    derive(nl, n);
    clear_loads(P, 0, n);
    rows(P, nl, t, dt, 0, n, n, thread_batch());
    return;
  }
  PairTeam team(P, nl, t, dt, r);
  r.busy.assign(threads, 0.0);
  r.work.assign(threads, 0.0);
#pragma omp parallel num_threads(threads)
  {
    if (omp_get_num_threads() != threads) {
#pragma omp single
      team.all();
    } else {
      const int q = omp_get_thread_num();
      const double t0 = omp_get_wtime();
      team.block(q);
      r.record(q, omp_get_wtime() - t0, nl.start[r.cut[q + 1]] - nl.start[r.cut[q]]);
    }
  }
}

} // namespace interlock::solver
