// Parallel bonds over the bond blocks, in the pair loop's layout (pair_forces.cpp): the intact
// bonds' constants and state stay in blocks of arrays between steps (BondBlocks); each step
// gathers only the spheres' kinematics into a batch, runs the bond law over the block
// (contact::bond_batch_law, vectorised) and adds the loads in bond order. With threads, each
// takes a range of blocks and keeps their loads; then each thread adds to its own spheres their
// bonds' loads in bond order (BondBlocks::start/entry): the one-thread sums, bit for bit.
#include "interlock/solver/interactions.hpp"
#include "simd_columns.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <omp.h>

namespace interlock::solver {
namespace {

using contact::BondBatch;
using contact::BondBlock;
using contact::kBondBatch;

// The spheres' kinematics and the rows' constants of block c into the batch.
void gather(const Particles& P, const BondBlock& c, const contact::BondRows& L, BondBatch& b) {
  auto row = [&](int q0, int q1, int r) {
    for (int q = q0; q < q1; ++q) {
      b.eps1[q] = L.eps1[r], b.eps2[q] = L.eps2[r], b.l1[q] = L.l1[r], b.l2[q] = L.l2[r], b.l3[q] = L.l3[r];
      b.sigma_c[q] = L.sigma_c[r], b.tau_c[q] = L.tau_c[r], b.viscous[q] = L.viscous[r];
      b.relax[q] = L.relax[r], b.cgn[q] = L.cgn[r], b.cmu[q] = L.cmu[r];
    }
  };
  if (c.one_row >= 0 && b.filled_row != c.one_row) { // (the batch still holds it from the last block: kept)
    row(0, kBondBatch, c.one_row);
    b.filled_row = c.one_row;
  } else if (c.one_row < 0) {
    for (int q = 0; q < c.n; ++q)
      row(q, q + 1, c.row[q]);
    b.filled_row = -1;
  }
  int q0 = 0;
#if defined(__AVX2__)
  // Four bonds at a time: the padded vectors turned into columns (the same subtractions as the
  // one-bond code below, so the same numbers).
  for (; q0 + 4 <= c.n; q0 += 4) {
    __m256d d[4], va[4], vb[4], wa[4], wb[4];
    for (int u = 0; u < 4; ++u) {
      const int i = c.i[q0 + u], j = c.j[q0 + u];
      const __m256d pj = load(P.pos[j]);
      d[u] = _mm256_blend_pd(_mm256_sub_pd(pj, load(P.pos[i])), pj, 0x8); // dx dy dz rb
      va[u] = load(P.vel[i]), vb[u] = load(P.vel[j]), wa[u] = load(P.omega[i]), wb[u] = load(P.omega[j]);
      b.ra[q0 + u] = P.pos[i].w;
      b.im[q0 + u] = P.inv_mass_c[i] + P.inv_mass_c[j];
    }
    columns(d[0], d[1], d[2], d[3], b.dx + q0, b.dy + q0, b.dz + q0, b.rb + q0);
    columns(va[0], va[1], va[2], va[3], b.vax + q0, b.vay + q0, b.vaz + q0);
    columns(vb[0], vb[1], vb[2], vb[3], b.vbx + q0, b.vby + q0, b.vbz + q0);
    columns(wa[0], wa[1], wa[2], wa[3], b.wax + q0, b.way + q0, b.waz + q0);
    columns(wb[0], wb[1], wb[2], wb[3], b.wbx + q0, b.wby + q0, b.wbz + q0);
  }
#endif
  for (int q = q0; q < c.n; ++q) {
    const int i = c.i[q], j = c.j[q];
    const V4 &pi = P.pos[i], &pj = P.pos[j], &vi = P.vel[i], &vj = P.vel[j], &wi = P.omega[i], &wj = P.omega[j];
    b.dx[q] = pj.x - pi.x, b.dy[q] = pj.y - pi.y, b.dz[q] = pj.z - pi.z, b.ra[q] = pi.w, b.rb[q] = pj.w;
    b.vax[q] = vi.x, b.vay[q] = vi.y, b.vaz[q] = vi.z, b.vbx[q] = vj.x, b.vby[q] = vj.y, b.vbz[q] = vj.z;
    b.wax[q] = wi.x, b.way[q] = wi.y, b.waz[q] = wi.z, b.wbx[q] = wj.x, b.wby[q] = wj.y, b.wbz[q] = wj.z;
    b.im[q] = P.inv_mass_c[i] + P.inv_mass_c[j];
  }
}

// A bond that broke in this step: its record marked, its force and moments cleared.
void mark_broken(contact::Bond& bd, const BondBlock& c, int q) {
  bd.last_distance = c.last[q];
  bd.broken = true;
  bd.fn = bd.mt = bd.fv = 0;
  bd.fs = bd.mb = bd.contact_fs = V4{};
}

// The batch's loads into `force` / `torque` (the state's) or, with `load`, into load[3g ..] from
// the block's first position g0 (force on b with w = 1, torque on a, torque on b; w = 0 for a
// bond that broke); returns how many bonds broke.
int scatter(std::vector<contact::Bond>& bonds, const std::int32_t* rec, const BondBlock& c, const BondBatch& b,
            StateArray<V4>& force, StateArray<V4>& torque, V4* load, long g0) {
  int broke = 0;
  for (int q = 0; q < c.n; ++q) {
    if (b.broke[q] != 0) {
      mark_broken(bonds[rec[g0 + q]], c, q);
      if (load)
        load[3 * (g0 + q)].w = 0;
      ++broke;
      continue;
    }
    const V4 fb{b.fbx[q], b.fby[q], b.fbz[q], 0};
    const V4 ta{b.tax[q], b.tay[q], b.taz[q], 0}, tb{b.tbx[q], b.tby[q], b.tbz[q], 0};
    if (load) {
      V4* l = load + 3 * (g0 + q);
      l[0] = V4{fb.x, fb.y, fb.z, 1}, l[1] = ta, l[2] = tb;
      continue;
    }
    const int i = c.i[q], j = c.j[q];
    add(force[j], fb);
    sub(force[i], fb);
    add(torque[j], tb);
    add(torque[i], ta);
  }
  return broke;
}

// Blocks [lo, hi).
int block_range(Particles& P, BondBlocks& B, std::vector<contact::Bond>& bonds, long lo, long hi, double dt,
                BondBatch& b, V4* load) {
  int broke = 0;
  b.filled_row = -1; // (the rows may have changed since the last step, or the engine)
  for (long k = lo; k < hi; ++k) {
    BondBlock& c = B.block[k];
    if (k + 1 < hi) { // the next block on its way (about 5 kB)
      const char* ahead = reinterpret_cast<const char*>(&B.block[k + 1]);
      for (size_t o = 0; o < sizeof(BondBlock); o += 64)
        __builtin_prefetch(ahead + o);
    }
    gather(P, c, B.rows, b);
    contact::bond_batch_law(c, b, dt);
    broke += scatter(bonds, B.rec.data(), c, b, P.force, P.torque, load, k * kBondBatch);
  }
  return broke;
}

// Each thread's batch scratch, kept between steps.
BondBatch& thread_batch() {
  static thread_local BondBatch batch;
  return batch;
}

} // namespace

void BondBlocks::build(const Particles& P, const std::vector<contact::Bond>& bonds, const ContactTable& t,
                       double step) {
  const auto intact =
      static_cast<size_t>(std::count_if(bonds.begin(), bonds.end(), [](const auto& bd) { return !bd.broken; }));
  block.clear();
  block.shrink_to_fit();
  block.reserve((intact + kBondBatch - 1) / kBondBatch);
  rec.clear(), id_a.clear(), id_b.clear();
  rec.reserve(intact), id_a.reserve(intact), id_b.reserve(intact);
  rows = {};
  std::map<std::array<double, 10>, int> row_of; // law and material pair -> row
  for (size_t k = 0; k < bonds.size(); ++k) {
    const auto& bd = bonds[k];
    if (bd.broken)
      continue;
    if (block.empty() || block.back().n == kBondBatch)
      block.emplace_back();
    BondBlock& c = block.back();
    const int q = c.n++;
    const auto& law = bd.law;
    rec.push_back(static_cast<std::int32_t>(k)), id_a.push_back(bd.a), id_b.push_back(bd.b);
    const int ma = P.material[P.index_of[bd.a]], mb = P.material[P.index_of[bd.b]];
    const std::array<double, 10> key{law.eps1,    law.eps2,  law.l1,   law.l2, law.l3, law.sigma_c,
                                     law.tau_c,   law.tau_v, double(ma), double(mb)};
    auto [it, fresh] = row_of.try_emplace(key, static_cast<int>(rows.eps1.size()));
    if (fresh) {
      rows.eps1.push_back(law.eps1), rows.eps2.push_back(law.eps2), rows.l1.push_back(law.l1);
      rows.l2.push_back(law.l2), rows.l3.push_back(law.l3), rows.sigma_c.push_back(law.sigma_c);
      rows.tau_c.push_back(law.tau_c), rows.tau_v.push_back(law.tau_v);
      rows.mat_a.push_back(ma), rows.mat_b.push_back(mb);
    }
    c.row[q] = it->second;
    c.d0[q] = bd.d0, c.kn[q] = bd.kn, c.ks[q] = bd.ks, c.rbar[q] = bd.rbar;
    c.last[q] = bd.last_distance, c.fn[q] = bd.fn, c.mt[q] = bd.mt, c.fv[q] = bd.fv;
    c.fsx[q] = bd.fs.x, c.fsy[q] = bd.fs.y, c.fsz[q] = bd.fs.z;
    c.mbx[q] = bd.mb.x, c.mby[q] = bd.mb.y, c.mbz[q] = bd.mb.z;
    c.cfx[q] = bd.contact_fs.x, c.cfy[q] = bd.contact_fs.y, c.cfz[q] = bd.contact_fs.z;
  }
  for (auto& c : block) {
    c.one_row = c.row[0];
    for (int q = 1; q < c.n; ++q)
      c.one_row = c.row[q] == c.one_row ? c.one_row : -1;
  }
  const size_t nr = rows.eps1.size();
  rows.viscous.resize(nr), rows.relax.resize(nr), rows.cgn.resize(nr), rows.cmu.resize(nr);
  place(P);
  constants(P, t, step);
}

void BondBlocks::place(const Particles& P) {
  const size_t n = P.size();
  start.assign(n + 1, 0);
  for (size_t k = 0; k < block.size(); ++k) {
    auto& c = block[k];
    for (int q = 0; q < c.n; ++q) {
      const size_t g = k * kBondBatch + q;
      c.i[q] = P.index_of[id_a[g]], c.j[q] = P.index_of[id_b[g]];
      ++start[c.i[q] + 1];
      ++start[c.j[q] + 1];
    }
  }
  for (size_t s = 0; s < n; ++s)
    start[s + 1] += start[s];
  entry.resize(start[n]);
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < block.size(); ++k) // in bond order: each sphere's list ascends
    for (int q = 0; q < block[k].n; ++q) {
      const auto g = static_cast<std::int32_t>(k * kBondBatch + q);
      entry[fill[block[k].i[q]]++] = 2 * g;
      entry[fill[block[k].j[q]]++] = 2 * g + 1;
    }
}

void BondBlocks::constants(const Particles& P, const ContactTable& t, double step) {
  for (size_t r = 0; r < rows.eps1.size(); ++r) {
    const auto& prm = t.get(rows.mat_a[r], rows.mat_b[r]);
    rows.cgn[r] = prm.gamma_n, rows.cmu[r] = prm.mu;
    rows.viscous[r] = rows.tau_v[r] > 0 ? 1.0 : 0.0;
    rows.relax[r] = rows.tau_v[r] > 0 ? std::exp(-step / rows.tau_v[r]) : 1.0;
  }
  for (auto& c : block)
    for (int q = 0; q < c.n; ++q) {
      const int i = c.i[q], j = c.j[q];
      const double ri = P.pos[i].w, rj = P.pos[j].w;
      const auto s = contact::stiffness(t.get(P.material[i], P.material[j]), std::min(ri, rj), ri + rj);
      c.ckn[q] = s.kn, c.cks[q] = s.ks;
    }
  table = t;
  dt = step;
}

void BondBlocks::store(std::vector<contact::Bond>& bonds) const {
  for (size_t k = 0; k < block.size(); ++k) {
    const auto& c = block[k];
    for (int q = 0; q < c.n; ++q) {
      auto& bd = bonds[rec[k * kBondBatch + q]];
      if (bd.broken)
        continue; // broke in the last step: its record is already final
      bd.last_distance = c.last[q], bd.fn = c.fn[q], bd.mt = c.mt[q], bd.fv = c.fv[q];
      bd.fs.x = c.fsx[q], bd.fs.y = c.fsy[q], bd.fs.z = c.fsz[q];
      bd.mb.x = c.mbx[q], bd.mb.y = c.mby[q], bd.mb.z = c.mbz[q];
      bd.contact_fs.x = c.cfx[q], bd.contact_fs.y = c.cfy[q], bd.contact_fs.z = c.cfz[q];
    }
  }
}

int bond_forces(Particles& P, BondBlocks& B, std::vector<contact::Bond>& bonds, const ContactTable& t, double dt,
                const ThreadRanges& r, ThreadBuffers& buf) {
  if (B.dt != dt || !(B.table == t))
    B.constants(P, t, dt);
  const long nb = static_cast<long>(B.block.size());
  const int n = static_cast<int>(P.size());
  const int threads = r.size() == n ? r.threads() : 1;
  if (threads <= 1 || B.start.size() != P.size() + 1)
    return block_range(P, B, bonds, 0, nb, dt, thread_batch(), nullptr);
  buf.bond_load.resize(3 * static_cast<size_t>(nb) * kBondBatch);
  V4* load = buf.bond_load.data();
  int broke = 0;
#pragma omp parallel num_threads(threads) reduction(+ : broke)
  {
    if (omp_get_num_threads() != threads) { // a smaller team (nested, limited): one thread
#pragma omp single
      broke += block_range(P, B, bonds, 0, nb, dt, thread_batch(), nullptr);
    } else {
      const int q = omp_get_thread_num();
      const long lo = nb * q / threads, hi = nb * (q + 1) / threads;
      broke += block_range(P, B, bonds, lo, hi, dt, thread_batch(), load);
#pragma omp barrier
      // Each sphere of the thread's range takes its bonds' loads in bond order, with the
      // operations of the one-thread loop (on b: +force, +torque b; on a: -force, +torque a).
      for (int s = r.cut[q]; s < r.cut[q + 1]; ++s)
        for (std::int32_t e = B.start[s]; e < B.start[s + 1]; ++e) {
          const V4* l = load + 3 * (B.entry[e] >> 1);
          if (l[0].w == 0)
            continue; // broken
          const V4 f{l[0].x, l[0].y, l[0].z, 0};
          if (B.entry[e] & 1) {
            add(P.force[s], f);
            add(P.torque[s], l[2]);
          } else {
            sub(P.force[s], f);
            add(P.torque[s], l[1]);
          }
        }
    }
  }
  return broke;
}

} // namespace interlock::solver
