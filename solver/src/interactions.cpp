#include "interlock/solver/interactions.hpp"

#include "interlock/solver/contact/rolling.hpp"

#include <algorithm>
#include <omp.h>

namespace interlock::solver {
using contact::normal_force;
using contact::stiffness;
using contact::tangential_force;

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

void build_wall_candidates(const Particles& p, std::vector<Wall>& walls, double skin, int threads) {
  // Each wall on its own (a thread each in turn): its spheres within the skin, in index order,
  // with the histories of those that touched it at the last build (by stable id).
  const int nw = static_cast<int>(walls.size());
#pragma omp parallel num_threads(std::max(1, std::min(threads, nw))) if (threads > 1 && nw > 1)
  {
    std::vector<std::int32_t> slot(p.index_of.size(), -1); // stable id -> old candidate
#pragma omp for schedule(dynamic, 1)
    for (int v = 0; v < nw; ++v) {
      Wall& w = walls[v];
      std::vector<V4> fs, mr;
      std::vector<std::int32_t> ids;
      fs.swap(w.fs);
      mr.swap(w.mr);
      ids.swap(w.cand_id);
      for (size_t c = 0; c < ids.size(); ++c)
        if (fs[c].w != 0 && static_cast<size_t>(ids[c]) < slot.size())
          slot[ids[c]] = static_cast<std::int32_t>(c);
      w.cand.clear();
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
          const std::int32_t c = slot[p.id[i]];
          w.fs.push_back(c < 0 ? V4{} : fs[c]);
          w.mr.push_back(c < 0 || static_cast<size_t>(c) >= mr.size() ? V4{} : mr[c]);
        }
      }
      for (std::int32_t id : ids)
        if (static_cast<size_t>(id) < slot.size())
          slot[id] = -1;
    }
  }
}

} // namespace interlock::solver
