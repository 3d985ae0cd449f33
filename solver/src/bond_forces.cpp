// Parallel bonds over the bond list, in batches like the pair loop (pair_forces.cpp): the intact
// bonds' kinematics, constants and state are gathered into arrays, the bond law runs over them
// (contact::bond_batch_law, vectorised), and the state and loads are written back in bond order.
// With threads, each takes a range of bonds and keeps their loads; then each thread adds to its
// own spheres their bonds' loads in bond order (BondIndex): the one-thread sums, bit for bit.
#include "interlock/solver/interactions.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace interlock::solver {
namespace {

using contact::BondBatch;

// Bond k into the batch (an intact one).
void gather(const Particles& P, const contact::Bond& bd, long k, const ContactTable& t, double dt, BondBatch& b) {
  const int q = b.n++;
  const int i = P.index_of[bd.a], j = P.index_of[bd.b];
  b.k[q] = static_cast<std::int32_t>(k), b.i[q] = i, b.j[q] = j;
  const V4 &pi = P.pos[i], &pj = P.pos[j], &vi = P.vel[i], &vj = P.vel[j], &wi = P.omega[i], &wj = P.omega[j];
  b.dx[q] = pj.x - pi.x, b.dy[q] = pj.y - pi.y, b.dz[q] = pj.z - pi.z, b.ra[q] = pi.w, b.rb[q] = pj.w;
  b.vax[q] = vi.x, b.vay[q] = vi.y, b.vaz[q] = vi.z, b.vbx[q] = vj.x, b.vby[q] = vj.y, b.vbz[q] = vj.z;
  b.wax[q] = wi.x, b.way[q] = wi.y, b.waz[q] = wi.z, b.wbx[q] = wj.x, b.wby[q] = wj.y, b.wbz[q] = wj.z;
  const auto& law = bd.law;
  b.d0[q] = bd.d0, b.kn[q] = bd.kn, b.ks[q] = bd.ks, b.area[q] = bd.area, b.inertia[q] = bd.inertia;
  b.polar[q] = bd.polar, b.rbar[q] = bd.rbar;
  b.eps1[q] = law.eps1, b.eps2[q] = law.eps2, b.l1[q] = law.l1, b.l2[q] = law.l2, b.l3[q] = law.l3;
  b.viscous[q] = law.tau_v > 0 ? 1.0 : 0.0;
  b.relax[q] = law.tau_v > 0 ? std::exp(-dt / law.tau_v) : 1.0;
  b.sigma_c[q] = law.sigma_c, b.tau_c[q] = law.tau_c;
  const auto& prm = t.get(P.material[i], P.material[j]);
  const auto s = contact::stiffness(prm, std::min(pi.w, pj.w), pi.w + pj.w);
  b.ckn[q] = s.kn, b.cks[q] = s.ks, b.cgn[q] = prm.gamma_n, b.cmu[q] = prm.mu;
  b.im[q] = P.inv_mass_c[i] + P.inv_mass_c[j];
  b.last[q] = bd.last_distance, b.fn[q] = bd.fn, b.mt[q] = bd.mt, b.fv[q] = bd.fv;
  b.fsx[q] = bd.fs.x, b.fsy[q] = bd.fs.y, b.fsz[q] = bd.fs.z;
  b.mbx[q] = bd.mb.x, b.mby[q] = bd.mb.y, b.mbz[q] = bd.mb.z;
  b.cfx[q] = bd.contact_fs.x, b.cfy[q] = bd.contact_fs.y, b.cfz[q] = bd.contact_fs.z;
}

// The batch's state back into the bonds, and its loads into `force` / `torque` (the state's)
// or, with `load`, into load[3k ..] (force on b with w = 1, torque on a, torque on b; a bond
// that broke gets w = 0); returns how many bonds broke. A broken bond keeps no force or moment.
int scatter(std::vector<contact::Bond>& bonds, BondBatch& b, std::vector<V4>& force, std::vector<V4>& torque,
            V4* load) {
  int broke = 0;
  for (int q = 0; q < b.n; ++q) {
    auto& bd = bonds[b.k[q]];
    bd.last_distance = b.last[q];
    if (b.broke[q] != 0) {
      bd.broken = true;
      bd.fn = bd.mt = bd.fv = 0;
      bd.fs = bd.mb = V4{};
      if (load)
        load[3 * b.k[q]].w = 0;
      ++broke;
      continue;
    }
    bd.fn = b.fn[q], bd.mt = b.mt[q], bd.fv = b.fv[q];
    bd.fs.x = b.fsx[q], bd.fs.y = b.fsy[q], bd.fs.z = b.fsz[q];
    bd.mb.x = b.mbx[q], bd.mb.y = b.mby[q], bd.mb.z = b.mbz[q];
    bd.contact_fs.x = b.cfx[q], bd.contact_fs.y = b.cfy[q], bd.contact_fs.z = b.cfz[q];
    const V4 fb{b.fbx[q], b.fby[q], b.fbz[q], 0};
    const V4 ta{b.tax[q], b.tay[q], b.taz[q], 0}, tb{b.tbx[q], b.tby[q], b.tbz[q], 0};
    if (load) {
      V4* l = load + 3 * b.k[q];
      l[0] = V4{fb.x, fb.y, fb.z, 1}, l[1] = ta, l[2] = tb;
      continue;
    }
    const int i = b.i[q], j = b.j[q];
    add(force[j], fb);
    sub(force[i], fb);
    add(torque[j], tb);
    add(torque[i], ta);
  }
  b.n = 0;
  return broke;
}

// Bonds [lo, hi) through the batch.
int bond_range(const Particles& P, std::vector<contact::Bond>& bonds, long lo, long hi, const ContactTable& t,
               double dt, BondBatch& b, std::vector<V4>& force, std::vector<V4>& torque, V4* load) {
  int broke = 0;
  for (long k = lo; k < hi; ++k) {
    if (k + 4 < hi) { // a bond is five cache lines: on their way a few bonds ahead
      const char* ahead = reinterpret_cast<const char*>(&bonds[k + 4]);
      for (size_t o = 0; o < sizeof(contact::Bond); o += 64)
        __builtin_prefetch(ahead + o);
    }
    if (bonds[k].broken) {
      if (load)
        load[3 * k].w = 0;
      continue;
    }
    gather(P, bonds[k], k, t, dt, b);
    if (b.n == contact::kBondBatch) {
      contact::bond_batch_law(b, dt);
      broke += scatter(bonds, b, force, torque, load);
    }
  }
  if (b.n > 0) {
    contact::bond_batch_law(b, dt);
    broke += scatter(bonds, b, force, torque, load);
  }
  return broke;
}

// Each thread's batch scratch, kept between steps.
BondBatch& thread_batch() {
  static thread_local BondBatch batch;
  return batch;
}

} // namespace

void BondIndex::build(const Particles& P, const std::vector<contact::Bond>& bonds) {
  const size_t n = P.size();
  start.assign(n + 1, 0);
  for (const auto& bd : bonds) {
    ++start[P.index_of[bd.a] + 1];
    ++start[P.index_of[bd.b] + 1];
  }
  for (size_t s = 0; s < n; ++s)
    start[s + 1] += start[s];
  entry.resize(start[n]);
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  for (size_t k = 0; k < bonds.size(); ++k) { // in bond order: each sphere's list ascends
    entry[fill[P.index_of[bonds[k].a]]++] = static_cast<std::int32_t>(2 * k);
    entry[fill[P.index_of[bonds[k].b]]++] = static_cast<std::int32_t>(2 * k + 1);
  }
  spheres = n;
  bond_count = bonds.size();
}

int bond_forces(Particles& P, std::vector<contact::Bond>& bonds, const ContactTable& t, double dt,
                const ThreadRanges& r, const BondIndex& index, ThreadBuffers& buf) {
  const long nb = static_cast<long>(bonds.size());
  const int n = static_cast<int>(P.size());
  const int threads = r.size() == n ? r.threads() : 1;
  if (threads <= 1 || index.spheres != P.size() || index.bond_count != bonds.size())
    return bond_range(P, bonds, 0, nb, t, dt, thread_batch(), P.force, P.torque, nullptr);
  buf.bond_load.resize(3 * static_cast<size_t>(nb));
  V4* load = buf.bond_load.data();
  int broke = 0;
#pragma omp parallel num_threads(threads) reduction(+ : broke)
  {
    if (omp_get_num_threads() != threads) { // a smaller team (nested, limited): one thread
#pragma omp single
      broke += bond_range(P, bonds, 0, nb, t, dt, thread_batch(), P.force, P.torque, nullptr);
    } else {
      const int q = omp_get_thread_num();
      const long lo = nb * q / threads, hi = nb * (q + 1) / threads;
      broke += bond_range(P, bonds, lo, hi, t, dt, thread_batch(), P.force, P.torque, load);
#pragma omp barrier
      // Each sphere of the thread's range takes its bonds' loads in bond order, with the
      // operations of the one-thread loop (on b: +force, +torque b; on a: -force, +torque a).
      for (int s = r.cut[q]; s < r.cut[q + 1]; ++s)
        for (std::int32_t e = index.start[s]; e < index.start[s + 1]; ++e) {
          const V4* l = load + 3 * (index.entry[e] >> 1);
          if (l[0].w == 0)
            continue; // broken
          const V4 f{l[0].x, l[0].y, l[0].z, 0};
          if (index.entry[e] & 1) {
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
