#include "interlock/gridgen/generate.hpp"

#include <cmath>
#include <map>

namespace interlock::gridgen {
namespace {

int add_rib(Layout& l, Family f, int a, int b) {
  Rib r;
  r.family = f;
  r.junction_a = a;
  r.junction_b = b;
  r.start = l.junctions[a].centre;
  r.end = l.junctions[b].centre;
  l.ribs.push_back(r);
  return static_cast<int>(l.ribs.size()) - 1;
}

void add_clamp_stubs(const GridSpec& g, Layout& l) {
  if (g.clamp_length <= 0)
    return;
  for (size_t j = 0; j < l.junctions.size(); ++j) {
    if (l.node_ij[j][0] != 0)
      continue;
    Rib r;
    r.family = Family::MD;
    r.junction_a = -1; // free end in the clamp
    r.junction_b = static_cast<int>(j);
    r.end = l.junctions[j].centre;
    r.start = r.end;
    r.start[0] -= g.clamp_length + junction_half(g);
    l.ribs.push_back(r);
  }
}

} // namespace

double junction_half(const GridSpec& g) { return g.junction_size / 2; }

double rib_width(const GridSpec& g, double xi) {
  return g.rib_w_junction + (g.rib_w_mid - g.rib_w_junction) * (1 - std::abs(2 * xi - 1));
}

Layout make_layout(const GridSpec& g) {
  Layout l;
  std::map<std::pair<int, int>, int> id;
  auto node = [&](int i, int j, double x, double y) {
    id[{i, j}] = static_cast<int>(l.junctions.size());
    l.junctions.push_back(Junction{{x, y, 0.0}});
    l.node_ij.push_back({i, j});
  };
  const bool trim_col_front = g.trim == Trim::Front, trim_col_back = g.trim == Trim::Back;
  if (g.type == GridType::Biaxial) {
    for (int i = 0; i <= g.n_md; ++i)
      for (int j = 0; j <= g.n_cmd; ++j)
        node(i, j, i * g.pitch_md, j * g.pitch_cmd);
    for (int j = 0; j <= g.n_cmd; ++j)
      for (int i = 0; i < g.n_md; ++i)
        add_rib(l, Family::MD, id[{i, j}], id[{i + 1, j}]);
    for (int i = 0; i <= g.n_md; ++i) {
      if ((i == 0 && trim_col_front) || (i == g.n_md && trim_col_back))
        continue;
      for (int j = 0; j < g.n_cmd; ++j)
        add_rib(l, Family::CMD, id[{i, j}], id[{i, j + 1}]);
    }
    l.apertures = g.n_md * g.n_cmd - (g.trim == Trim::None ? 0 : g.n_cmd);
    l.plan_area = g.n_md * g.pitch_md * g.n_cmd * g.pitch_cmd;
  } else {
    // Columns of nodes along x at the rib pitch h; even columns at y = j a (j = 0..n_cmd), odd
    // columns at y = (j + 1/2) a (j = 0..n_cmd-1). CMD ribs join nodes of a column; diagonal
    // ribs join neighbouring columns at +-60 degrees from the CMD axis.
    const double a = g.side, h = g.rib_pitch();
    auto rows = [&](int i) { return i % 2 == 0 ? g.n_cmd + 1 : g.n_cmd; };
    auto y_of = [&](int i, int j) { return (i % 2 == 0 ? j : j + 0.5) * a; };
    for (int i = 0; i <= g.n_md; ++i)
      for (int j = 0; j < rows(i); ++j)
        node(i, j, i * h, y_of(i, j));
    for (int i = 0; i <= g.n_md; ++i) {
      if ((i == 0 && trim_col_front) || (i == g.n_md && trim_col_back))
        continue;
      for (int j = 0; j + 1 < rows(i); ++j)
        add_rib(l, Family::CMD, id[{i, j}], id[{i, j + 1}]);
    }
    for (int i = 0; i < g.n_md; ++i)
      for (int j = 0; j < rows(i); ++j) {
        // Neighbours in column i+1 at y -+ a/2.
        const int lo = i % 2 == 0 ? j - 1 : j, hi = i % 2 == 0 ? j : j + 1;
        if (lo >= 0 && lo < rows(i + 1))
          add_rib(l, Family::DiagB, id[{i, j}], id[{i + 1, lo}]);
        if (hi >= 0 && hi < rows(i + 1))
          add_rib(l, Family::DiagA, id[{i, j}], id[{i + 1, hi}]);
      }
    // Triangles: each CMD rib closes one with each neighbouring column that has the node
    // between its ends.
    int tri = 0;
    for (int i = 0; i <= g.n_md; ++i) {
      if ((i == 0 && trim_col_front) || (i == g.n_md && trim_col_back))
        continue;
      for (int j = 0; j + 1 < rows(i); ++j)
        for (int di : {-1, 1}) {
          const int k = i + di;
          if (k < 0 || k > g.n_md)
            continue;
          const int mid = i % 2 == 0 ? j : j + 1; // node of column k between y_j and y_j+1
          if (mid >= 0 && mid < rows(k))
            ++tri;
        }
    }
    l.apertures = tri;
    l.plan_area = g.n_md * h * g.n_cmd * a;
  }
  add_clamp_stubs(g, l);
  return l;
}

} // namespace interlock::gridgen
