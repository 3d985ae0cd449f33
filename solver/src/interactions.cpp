#include "interlock/solver/interactions.hpp"

#include "interlock/solver/contact/rolling.hpp"

#include <algorithm>
#include <omp.h>
#include <unordered_map>

namespace interlock::solver {
using contact::normal_force;
using contact::stiffness;
using contact::tangential_force;

namespace {
// One bond: its loads on the two spheres (false when broken or already broken).
inline bool bond_kernel(const Particles& P, contact::Bond& b, const ContactTable& t, double dt,
                        int& i, int& j, contact::BondLoads& L) {
  {
    if (b.broken)
      return false;
    i = P.index_of[b.a];
    j = P.index_of[b.b];
    const V4& pi = P.pos[i];
    const V4& pj = P.pos[j];
    const V4 d = pj - pi;
    const double dist = norm(d);
    contact::BondKinematics k;
    k.n = (1.0 / dist) * d;
    k.ca = dist * pi.w / (pi.w + pj.w);
    k.cb = dist - k.ca;
    const V4 vrel = (P.vel[j] - k.cb * cross(P.omega[j], k.n)) - (P.vel[i] + k.ca * cross(P.omega[i], k.n));
    k.vn = dot(vrel, k.n);
    k.vt = vrel - k.vn * k.n;
    k.dtheta = dt * (P.omega[j] - P.omega[i]);
    L = contact::bond_step(b, k, dist, dt);
    if (b.broken)
      return false;
    // The linear contact beside the bond, from the reference distance d0.
    const double ov = b.d0 - dist;
    if (ov > 0) {
      const auto& prm = t.get(P.material[i], P.material[j]);
      const auto ks = contact::stiffness(prm, std::min(pi.w, pj.w), pi.w + pj.w);
      const double im = P.inv_mass_c[i] + P.inv_mass_c[j];
      const double fn = contact::normal_force(prm, ks, ov, k.vn, im > 0 ? 1.0 / im : 0.0);
      contact::tangential_force(prm, ks, k.n, k.vt, 0.5 * (dot(P.omega[i], k.n) + dot(P.omega[j], k.n)),
                                dt, fn, b.contact_fs);
      const V4 f = fn * k.n + b.contact_fs;
      add(L.fb, f);
      const V4 nxf = cross(k.n, b.contact_fs);
      add(L.tb, (-k.cb) * nxf);
      add(L.ta, (-k.ca) * nxf);
    } else {
      b.contact_fs = V4{};
    }
  }
  return true;
}
} // namespace

int bond_forces(Particles& P, std::vector<contact::Bond>& bonds, const ContactTable& t, double dt,
                int threads, ThreadBuffers& buf) {
  const long nb = static_cast<long>(bonds.size());
  auto was_broken = [&](long k) { return bonds[k].broken; };
  int broke = 0;
  if (threads <= 1) {
    for (long k = 0; k < nb; ++k) {
      const bool before = was_broken(k);
      int i = 0, j = 0;
      contact::BondLoads L;
      if (bond_kernel(P, bonds[k], t, dt, i, j, L)) {
        add(P.force[j], L.fb);
        sub(P.force[i], L.fb);
        add(P.torque[j], L.tb);
        add(P.torque[i], L.ta);
      } else if (!before && bonds[k].broken) {
        ++broke;
      }
    }
    return broke;
  }
  const int n = static_cast<int>(P.size());
  buf.force.resize(threads);
  buf.torque.resize(threads);
#pragma omp parallel num_threads(threads) reduction(+ : broke)
  {
    const int tid = omp_get_thread_num();
    auto& fb = buf.force[tid];
    auto& tb = buf.torque[tid];
    if (fb.size() != static_cast<size_t>(n)) {
      fb.assign(n, V4{});
      tb.assign(n, V4{});
    }
#pragma omp for schedule(static)
    for (long k = 0; k < nb; ++k) {
      const bool before = was_broken(k);
      int i = 0, j = 0;
      contact::BondLoads L;
      if (bond_kernel(P, bonds[k], t, dt, i, j, L)) {
        add(fb[j], L.fb);
        sub(fb[i], L.fb);
        add(tb[j], L.tb);
        add(tb[i], L.ta);
      } else if (!before && bonds[k].broken) {
        ++broke;
      }
    }
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i)
      for (int q = 0; q < threads; ++q) {
        add(P.force[i], buf.force[q][i]);
        add(P.torque[i], buf.torque[q][i]);
        buf.force[q][i] = V4{};
        buf.torque[q][i] = V4{};
      }
  }
  return broke;
}

ContactSnapshot contact_snapshot(const Particles& P, const NeighborList& nl,
                                 const std::vector<Wall>& walls, const ContactTable& t) {
  ContactSnapshot c;
  auto push = [&](int a, int b, int kind, const V4& pt, const V4& n, double fn, const V4& fs) {
    c.ids.insert(c.ids.end(), {a, b});
    c.kind.push_back(static_cast<std::int8_t>(kind));
    c.point.insert(c.point.end(), {pt.x, pt.y, pt.z});
    c.normal.insert(c.normal.end(), {n.x, n.y, n.z});
    c.fn.push_back(fn);
    c.fs.insert(c.fs.end(), {fs.x, fs.y, fs.z});
  };
  for (size_t i = 0; i + 1 < nl.start.size(); ++i)
    for (int k = nl.start[i]; k < nl.start[i + 1]; ++k) {
      if (nl.fs[k].w == 0)
        continue;
      const int j = nl.j[k];
      const V4 d = P.pos[j] - P.pos[i];
      const double dist = norm(d), ov = P.pos[i].w + P.pos[j].w - dist;
      if (ov <= 0)
        continue;
      const V4 n = (1.0 / dist) * d;
      const auto& prm = t.get(P.material[i], P.material[j]);
      const auto ks = stiffness(prm, std::min(P.pos[i].w, P.pos[j].w), P.pos[i].w + P.pos[j].w);
      const double vn = dot(P.vel[j] - P.vel[i], n);
      const double im = P.inv_mass_c[i] + P.inv_mass_c[j];
      push(P.id[i], P.id[j], 0, P.pos[i] + (P.pos[i].w - 0.5 * ov) * n, n,
           normal_force(prm, ks, ov, vn, im > 0 ? 1.0 / im : 0.0), nl.fs[k]);
    }
  for (size_t w = 0; w < walls.size(); ++w) {
    const Wall& W = walls[w];
    for (size_t k = 0; k < W.cand.size(); ++k) {
      if (W.fs[k].w == 0)
        continue;
      const int i = W.cand[k];
      const V4& x = P.pos[i];
      V4 n;
      double ov;
      if (!W.touch(x, n, ov))
        continue;
      const auto& prm = t.get(W.material, P.material[i]);
      const auto ks = stiffness(prm, x.w, x.w);
      const double vn = dot(P.vel[i] - W.velocity, n);
      push(P.id[i], static_cast<int>(w), 1, x - (x.w - 0.5 * ov) * n, n,
           normal_force(prm, ks, ov, vn, P.inv_mass_c[i] > 0 ? 1.0 / P.inv_mass_c[i] : 0.0), W.fs[k]);
    }
  }
  return c;
}

void build_wall_candidates(const Particles& p, std::vector<Wall>& walls, double skin) {
  for (auto& w : walls) {
    std::unordered_map<std::int32_t, V4> old;
    for (size_t c = 0; c < w.cand.size(); ++c)
      if (w.fs[c].w != 0)
        old[w.cand_id[c]] = w.fs[c];
    std::unordered_map<std::int32_t, V4> oldm;
    for (size_t c = 0; c < w.cand.size() && c < w.mr.size(); ++c)
      if (w.fs[c].w != 0)
        oldm[w.cand_id[c]] = w.mr[c];
    w.cand.clear();
    w.fs.clear();
    w.mr.clear();
    w.cand_id.clear();
    w.point0 = w.point;
    for (size_t i = 0; w.active && i < p.size(); ++i) {
      const V4& x = p.pos[i];
      double gap;
      if (w.finite()) {
        gap = norm(x - w.closest(x)) - x.w;
      } else {
        const double dn = dot(x - w.point, w.normal);
        gap = dn > -skin ? dn - x.w : 1e300; // behind the sheet: never a candidate
      }
      if (gap < skin) {
        w.cand.push_back(static_cast<std::int32_t>(i));
        w.cand_id.push_back(p.id[i]);
        auto it = old.find(p.id[i]);
        w.fs.push_back(it == old.end() ? V4{} : it->second);
        auto im = oldm.find(p.id[i]);
        w.mr.push_back(im == oldm.end() ? V4{} : im->second);
      }
    }
  }
}

} // namespace interlock::solver
