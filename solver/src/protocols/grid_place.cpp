#include "interlock/solver/protocols/grid_place.hpp"

#include "interlock/core/error.hpp"

#include <algorithm>

namespace interlock::solver {

size_t grid_index(const Setup& st, const std::string& name, const std::string& where) {
  if (st.grids.empty())
    fail(where, "grid", name, "the test needs a [grid.NAME] section naming a grid.h5");
  if (name.empty()) {
    if (st.grids.size() > 1)
      fail(where, "grid", "", "the scene has several grids: name one");
    return 0;
  }
  for (size_t g = 0; g < st.grids.size(); ++g)
    if (st.grids[g].name == name)
      return g;
  fail(where, "grid", name, "no [grid." + name + "] section");
}

GridBox grid_box(const Specimen& s) {
  GridBox b{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
  for (size_t i = 0; i < s.spheres.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], s.spheres.pos[i][k] - s.spheres.radius[i]);
      b.hi[k] = std::max(b.hi[k], s.spheres.pos[i][k] + s.spheres.radius[i]);
    }
  return b;
}

std::vector<int> set_clamp(Specimen& s, const std::function<bool(const Vec3&)>& in_clamp) {
  std::vector<int> c;
  for (size_t i = 0; i < s.spheres.size(); ++i) {
    s.spheres.tag[i].clamp = in_clamp(s.spheres.pos[i]);
    if (s.spheres.tag[i].clamp)
      c.push_back(static_cast<int>(i));
  }
  return c;
}

V4 clamp_force(const Setup& st, size_t g, const std::vector<int>& clamp) {
  V4 f;
  for (int c : clamp)
    f = f + st.engine.p.force[st.engine.p.index_of[st.grids[g].first_id + c]];
  return {f.x, f.y, f.z, 0};
}

V4 clamp_displacement(const Setup& st, size_t g, const std::vector<int>& clamp) {
  const GridRecord& gr = st.grids[g];
  V4 d;
  for (int c : clamp) {
    const V4& x = st.engine.p.pos[st.engine.p.index_of[gr.first_id + c]];
    const auto& x0 = gr.spec.spheres.pos[c];
    d = d + V4{x.x - x0[0] - gr.offset.x, x.y - x0[1] - gr.offset.y, x.z - x0[2] - gr.offset.z, 0};
  }
  return clamp.empty() ? d : (1.0 / static_cast<double>(clamp.size())) * d;
}

void set_clamp_velocity(Setup& st, size_t g, const std::vector<int>& clamp, const V4& v) {
  for (int c : clamp) {
    V4& u = st.engine.p.vel[st.engine.p.index_of[st.grids[g].first_id + c]];
    u = {v.x, v.y, v.z, u.w};
  }
}

double clamp_stiffness(const Setup& st, size_t g, const std::vector<int>& clamp) {
  const int first = st.grids[g].first_id;
  const size_t n = st.grids[g].spec.spheres.size();
  std::vector<char> in(n, 0);
  for (int c : clamp)
    in[static_cast<size_t>(c)] = 1;
  auto of = [&](int id) { return id >= first && id < first + static_cast<int>(n) && in[static_cast<size_t>(id - first)]; };
  double k = 0;
  for (const auto& b : st.engine.bonds())
    if (!b.broken && of(b.a) != of(b.b))
      k += (b.kn + b.ks) * b.area;
  return k;
}

Specimen cut(const Specimen& s, const std::function<bool(size_t)>& keep) {
  Specimen o = s;
  o.spheres = {};
  o.bonds = {};
  std::vector<int> map(s.spheres.size(), -1);
  for (size_t i = 0; i < s.spheres.size(); ++i)
    if (keep(i)) {
      map[i] = static_cast<int>(o.spheres.size());
      o.spheres.add(s.spheres.pos[i], s.spheres.radius[i], s.spheres.tag[i]);
    }
  for (size_t b = 0; b < s.bonds.size(); ++b) {
    const int a = map[s.bonds.pair[b][0]], c = map[s.bonds.pair[b][1]];
    if (a < 0 || c < 0)
      continue;
    o.bonds.pair.push_back({a, c});
    o.bonds.cls.push_back(s.bonds.cls[b]);
    o.bonds.d0.push_back(s.bonds.d0[b]);
  }
  return o;
}

} // namespace interlock::solver
