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

// The batch's pairs' states into its arrays (the separation and radii are there already: the
// scan that found the pair wrote them): the velocities, spins and histories four pairs at a time
// where the machine has AVX2 (the padded vectors turned into columns; the same subtractions as
// the one-pair code, so the same numbers), then the material's parameters.
void gather(const Particles& P, const NeighborList& nl, const ContactTable& t, PairBatch& b) {
  int q0 = 0;
#if defined(__AVX2__)
  alignas(32) double spare[4];
  for (; q0 + 4 <= b.n; q0 += 4) {
    __m256d dv[4], wi[4], wj[4], h[4];
    for (int u = 0; u < 4; ++u) {
      const int i = b.i[q0 + u], k = b.k[q0 + u], j = nl.j[k];
      dv[u] = _mm256_sub_pd(load(P.vel[j]), load(P.vel[i]));
      wi[u] = load(P.omega[i]);
      wj[u] = load(P.omega[j]);
      // What the scatter will add to, on its way while the law runs.
      __builtin_prefetch(&P.force[j], 1);
      __builtin_prefetch(&P.torque[j], 1);
      h[u] = load(nl.fs[k]);
    }
    columns(dv[0], dv[1], dv[2], dv[3], b.dvx + q0, b.dvy + q0, b.dvz + q0, spare);
    columns(wi[0], wi[1], wi[2], wi[3], b.wix + q0, b.wiy + q0, b.wiz + q0, spare);
    columns(wj[0], wj[1], wj[2], wj[3], b.wjx + q0, b.wjy + q0, b.wjz + q0, spare);
    columns(h[0], h[1], h[2], h[3], b.fsx + q0, b.fsy + q0, b.fsz + q0, spare);
  }
#endif
  for (int q = q0; q < b.n; ++q) {
    const int i = b.i[q], k = b.k[q], j = nl.j[k];
    const V4 &vi = P.vel[i], &vj = P.vel[j];
    b.dvx[q] = vj.x - vi.x, b.dvy[q] = vj.y - vi.y, b.dvz[q] = vj.z - vi.z;
    const V4 &wi = P.omega[i], &wj = P.omega[j];
    b.wix[q] = wi.x, b.wiy[q] = wi.y, b.wiz[q] = wi.z;
    b.wjx[q] = wj.x, b.wjy[q] = wj.y, b.wjz[q] = wj.z;
    const V4& h = nl.fs[k];
    b.fsx[q] = h.x, b.fsy[q] = h.y, b.fsz[q] = h.z;
  }
  const bool one = t.n == 1; // one material: one parameter set
  for (int q = 0; q < b.n; ++q) {
    const int i = b.i[q], j = nl.j[b.k[q]];
    b.im[q] = P.inv_mass_c[i] + P.inv_mass_c[j];
    b.prm[q] = one ? &t.p[0] : &t.get(P.material[i], P.material[j]);
    const auto& prm = *b.prm[q];
    const auto s = contact::stiffness(prm, std::min(b.ri[q], b.rj[q]), b.ri[q] + b.rj[q]);
    b.kn[q] = s.kn, b.ks[q] = s.ks, b.gn[q] = prm.gamma_n, b.mu[q] = prm.mu;
  }
}

// A pair's loads into the state: i's always, j's if below `own_end` (the thread's block; a
// partner beyond it is loaded by its own block's thread). With AVX2 as whole vectors (the loads'
// w are 0, so the state's w stay as they are).
inline void put(Particles& P, int i, int j, const V4& f, const V4& ti, const V4& tj, int own_end) {
#if defined(__AVX2__)
  const __m256d fv = load(f);
  _mm256_store_pd(&P.force[i].x, _mm256_sub_pd(load(P.force[i]), fv));
  _mm256_store_pd(&P.torque[i].x, _mm256_add_pd(load(P.torque[i]), load(ti)));
  if (j < own_end) {
    _mm256_store_pd(&P.force[j].x, _mm256_add_pd(load(P.force[j]), fv));
    _mm256_store_pd(&P.torque[j].x, _mm256_add_pd(load(P.torque[j]), load(tj)));
  }
#else
  sub(P.force[i], f);
  add(P.torque[i], ti);
  if (j < own_end) {
    add(P.force[j], f);
    add(P.torque[j], tj);
  }
#endif
}

// Loads of the batch into the state and the histories into the list: four pairs at a time
// where the machine has AVX2 and none of the four rolls (columns turned back into padded
// vectors), one at a time otherwise.
void scatter(Particles& P, NeighborList& nl, PairBatch& b, double dt, int own_end) {
  int q0 = 0;
#if defined(__AVX2__)
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  for (; q0 + 4 <= b.n; q0 += 4) {
    if (b.prm[q0]->rolling | b.prm[q0 + 1]->rolling | b.prm[q0 + 2]->rolling | b.prm[q0 + 3]->rolling)
      break;
    alignas(32) V4 f[4], ti[4], tj[4], h[4];
    columns(_mm256_loadu_pd(b.fx + q0), _mm256_loadu_pd(b.fy + q0), _mm256_loadu_pd(b.fz + q0), zero,
            &f[0].x, &f[1].x, &f[2].x, &f[3].x);
    columns(_mm256_loadu_pd(b.tix + q0), _mm256_loadu_pd(b.tiy + q0), _mm256_loadu_pd(b.tiz + q0), zero,
            &ti[0].x, &ti[1].x, &ti[2].x, &ti[3].x);
    columns(_mm256_loadu_pd(b.tjx + q0), _mm256_loadu_pd(b.tjy + q0), _mm256_loadu_pd(b.tjz + q0), zero,
            &tj[0].x, &tj[1].x, &tj[2].x, &tj[3].x);
    columns(_mm256_loadu_pd(b.fsx + q0), _mm256_loadu_pd(b.fsy + q0), _mm256_loadu_pd(b.fsz + q0), one,
            &h[0].x, &h[1].x, &h[2].x, &h[3].x);
    for (int u = 0; u < 4; ++u) {
      const int k = b.k[q0 + u];
      nl.fs[k] = h[u];
      put(P, b.i[q0 + u], nl.j[k], f[u], ti[u], tj[u], own_end);
    }
  }
#endif
  for (int q = q0; q < b.n; ++q) {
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
    put(P, i, j, f, ti, tj, own_end);
  }
  b.n = 0;
}

// The partner's side only (the boundary pass, below): force and torque on j, histories only
// read (the rolling moment's update on a copy).
void scatter_partner(Particles& P, const NeighborList& nl, PairBatch& b, double dt) {
  for (int q = 0; q < b.n; ++q) {
    const int i = b.i[q], k = b.k[q], j = nl.j[k];
    const V4 f{b.fx[q], b.fy[q], b.fz[q], 0};
    V4 tj{b.tjx[q], b.tjy[q], b.tjz[q], 0};
    const auto& prm = *b.prm[q];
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
    batch_law(b, dt);
    scatter(P, nl, b, dt, own_end);
    c = 0;
  };
  std::int32_t apart[kBatch];
  auto scan = [&](int k, int k1) {
    while (k < k1) {
      // At most kBatch entries at a time, so neither list can overflow.
      const int kend = std::min(k1, k + (kBatch - c));
      int a = 0;
      for (; k < kend; ++k) {
        const int i = nl.row[k], j = nl.j[k];
        const V4 &pi = P.pos[i], &pj = P.pos[j];
        // What the gather will read, on its way while the batch fills.
        __builtin_prefetch(&P.vel[j]);
        __builtin_prefetch(&P.omega[j]);
        const double dx = pj.x - pi.x, dy = pj.y - pi.y, dz = pj.z - pi.z, rs = pi.w + pj.w;
        const bool touch = dx * dx + dy * dy + dz * dz < rs * rs;
        b.i[c] = i; // written whether or not the pair touches; kept only if it does
        b.k[c] = k;
        b.dx[c] = dx, b.dy[c] = dy, b.dz[c] = dz, b.ri[c] = pi.w, b.rj[c] = pj.w;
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
  };
  if (lo <= wait_row && wait_row < hi) {
    scan(nl.start[lo], nl.start[wait_row]);
    ready();
    scan(nl.start[wait_row], nl.start[hi]);
  } else {
    scan(nl.start[lo], nl.start[hi]);
  }
  if (c > 0)
    flush();
}

// The boundary pass of the block [lo, hi): the touching pairs of earlier rows [from, lo) whose
// partner is in the block, in row order, loading the partner only (their row's thread loads the
// other side and keeps the histories). A sphere's loads thus come in the one-thread order: the
// rows before it (these first, then its block's), then its own row.
void boundary(Particles& P, const NeighborList& nl, const ContactTable& t, double dt, int from,
              int lo, int hi, PairBatch& b) {
  int c = 0;
  auto flush = [&] {
    b.n = c;
    gather(P, nl, t, b);
    batch_law(b, dt);
    scatter_partner(P, nl, b, dt);
    c = 0;
  };
  for (int i = from; i < lo; ++i) {
    if (nl.start[i + 1] == nl.start[i] || nl.j[nl.start[i + 1] - 1] < lo)
      continue; // no partner in the block (a row's partners are in order): its sphere is not read
    const V4 pi = P.pos[i];
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      const int j = nl.j[k];
      if (j < lo || j >= hi)
        continue;
      const V4& pj = P.pos[j];
      const double dx = pj.x - pi.x, dy = pj.y - pi.y, dz = pj.z - pi.z, rs = pi.w + pj.w;
      if (dx * dx + dy * dy + dz * dz < rs * rs) {
        b.i[c] = i;
        b.k[c] = k;
        b.dx[c] = dx, b.dy[c] = dy, b.dz[c] = dz, b.ri[c] = pi.w, b.rj[c] = pj.w;
        if (++c == kBatch)
          flush();
      }
    }
  }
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

// Block q: its loads cleared, then (q > 0) its boundary pass.
void PairTeam::open(int q) {
  std::fill(P_.force.begin() + cut_[q], P_.force.begin() + cut_[q + 1], V4{});
  std::fill(P_.torque.begin() + cut_[q], P_.torque.begin() + cut_[q + 1], V4{});
  if (q > 0)
    boundary(P_, nl_, t_, dt_, first_reaching(cut_[q]), cut_[q], cut_[q + 1], thread_batch());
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
    std::fill(P.force.begin(), P.force.end(), V4{});
    std::fill(P.torque.begin(), P.torque.end(), V4{});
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
