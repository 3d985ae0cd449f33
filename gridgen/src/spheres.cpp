#include "interlock/gridgen/generate.hpp"

#include <algorithm>
#include <cmath>

namespace interlock::gridgen {
namespace {

constexpr double kPi = 3.14159265358979323846;

// z of layer q of n spanning thickness t with spheres of radius r: outer spheres flush with the
// faces; two layers never closer than r/2 (a rib thinner than its spheres).
double layer_z(int q, int n, double t, double r) {
  if (n == 1)
    return 0.0;
  const double off = std::max(t / 2 - r, r / 4);
  return -off + q * (2 * off) / (n - 1);
}

Layer layer_tag(int q, int n) {
  if (n == 1)
    return Layer::Single;
  return q == 0 ? Layer::Bottom : q == n - 1 ? Layer::Top : Layer::Single;
}

int junction_layers(const GridSpec& g, double r) {
  const int by_thickness = static_cast<int>(std::ceil(g.junction_t / (2 * r) - 1e-9));
  return std::max(g.layers, by_thickness);
}

// In-plane offsets of the spheres of one junction layer.
std::vector<std::array<double, 2>> junction_plan(const GridSpec& g, double* r_out) {
  std::vector<std::array<double, 2>> pts;
  const double r0 = g.rib_w_junction / (2 * g.across);
  const double S = g.junction_size;
  if (g.type == GridType::Biaxial) {
    const int n = std::max(1, static_cast<int>(std::lround(S / (2 * r0))));
    const double r = S / (2 * n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        pts.push_back({-S / 2 + r + 2 * r * a, -S / 2 + r + 2 * r * b});
    *r_out = r;
    return pts;
  }
  // Triaxial node: concentric rings, the outer one flush with the node's rim; ring counts are
  // multiples of six starting at 30 degrees so that a sphere sits on each of the six rib axes.
  const double r = std::min(r0, S / 2);
  const double rho = S / 2 - r;
  const int K = static_cast<int>(std::lround(rho / (2 * r)));
  pts.push_back({0.0, 0.0});
  for (int k = 1; k <= K; ++k) {
    const double rk = rho * k / K;
    const int m = 6 * std::max(1, static_cast<int>(std::lround(2 * kPi * rk / (2 * r) / 6)));
    for (int q = 0; q < m; ++q) {
      const double th = kPi / 6 + 2 * kPi * q / m;
      pts.push_back({rk * std::cos(th), rk * std::sin(th)});
    }
  }
  *r_out = r;
  return pts;
}

void add_junction(const GridSpec& g, const Layout& l, int j, Spheres& s) {
  double r = 0;
  const auto plan = junction_plan(g, &r);
  const int nl = junction_layers(g, r);
  const Vec3 c = l.junctions[j].centre;
  const bool clamp = g.clamp_length > 0 && l.node_ij[j][0] == 0;
  const size_t first = s.size();
  for (int q = 0; q < nl; ++q)
    for (const auto& p : plan) {
      SphereTags t;
      t.element = j;
      t.kind = ElementKind::Junction;
      t.lateral = -1;
      t.layer = layer_tag(q, nl);
      t.clamp = clamp;
      s.add({c[0] + p[0], c[1] + p[1], c[2] + layer_z(q, nl, g.junction_t, r)}, r, t);
    }
  if (g.junction_extra == 0)
    return;
  // Extra spheres at interstitial sites: midpoints of neighbouring junction spheres, nearest
  // to the centre first, none closer than r/2 to another sphere.
  std::vector<Vec3> sites;
  for (size_t a = first; a < s.size(); ++a)
    for (size_t b = a + 1; b < s.size(); ++b) {
      const auto& pa = s.pos[a];
      const auto& pb = s.pos[b];
      const double d = std::hypot(pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]);
      if (d < 2.2 * r)
        sites.push_back({(pa[0] + pb[0]) / 2, (pa[1] + pb[1]) / 2, (pa[2] + pb[2]) / 2});
    }
  auto dist_c = [&](const Vec3& p) { return std::hypot(p[0] - c[0], p[1] - c[1], p[2] - c[2]); };
  std::stable_sort(sites.begin(), sites.end(), [&](const Vec3& a, const Vec3& b) {
    const double da = dist_c(a), db = dist_c(b);
    if (std::abs(da - db) > 1e-12)
      return da < db;
    return a < b;
  });
  const size_t end_regular = s.size();
  int added = 0;
  for (const auto& p : sites) {
    if (added == g.junction_extra)
      break;
    bool clear = true;
    for (size_t k = first; k < s.size() && clear; ++k) {
      const auto& q = s.pos[k];
      clear = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) > (k < end_regular ? 0.5 : 1.0) * r;
    }
    if (!clear)
      continue;
    SphereTags t;
    t.element = j;
    t.kind = ElementKind::Junction;
    t.lateral = -1;
    t.layer = Layer::Extra;
    t.clamp = clamp;
    s.add(p, 0.6 * r, t);
    ++added;
  }
}

void add_rib(const GridSpec& g, const Layout& l, int rib_id, Spheres& s) {
  const Rib& rib = l.ribs[rib_id];
  const Vec3 d{rib.end[0] - rib.start[0], rib.end[1] - rib.start[1], rib.end[2] - rib.start[2]};
  const double Lc = std::hypot(d[0], d[1], d[2]);
  const Vec3 e{d[0] / Lc, d[1] / Lc, d[2] / Lc};
  const Vec3 lat{-e[1], e[0], 0.0}; // z x e: in plane, perpendicular to the rib
  const bool stub = rib.junction_a < 0;
  const double s0 = stub ? 0.0 : junction_half(g);
  const double s1 = Lc - (rib.junction_b >= 0 ? junction_half(g) : 0.0);
  const double Lf = s1 - s0;
  auto width = [&](double xi) { return stub ? g.rib_w_junction : rib_width(g, xi); };
  // Station coordinate tau(xi) = integral of ds / (2 r): stations at equal tau steps are spaced
  // about one sphere diameter apart wherever the rib tapers.
  constexpr int K = 512;
  std::vector<double> tau(K + 1, 0.0);
  for (int k = 0; k < K; ++k) {
    const double xm = (k + 0.5) / K;
    tau[k + 1] = tau[k] + (Lf / K) / (2 * width(xm) / (2 * g.across));
  }
  const int ns = std::max(1, static_cast<int>(std::lround(tau[K])));
  const double step = tau[K] / ns;
  for (int k = 0; k < ns; ++k) {
    const double target = (k + 0.5) * step;
    const auto it = std::lower_bound(tau.begin(), tau.end(), target);
    const int hi = std::clamp(static_cast<int>(it - tau.begin()), 1, K);
    const double f = (target - tau[hi - 1]) / (tau[hi] - tau[hi - 1]);
    const double xi = (hi - 1 + f) / K;
    const double w = width(xi);
    const double r = w / (2 * g.across);
    const double sx = s0 + xi * Lf;
    for (int q = 0; q < g.layers; ++q)
      for (int m = 0; m < g.across; ++m) {
        const double y = -(w / 2 - r) + 2 * r * m;
        const double z = layer_z(q, g.layers, g.rib_t, r);
        SphereTags t;
        t.element = rib_id;
        t.kind = ElementKind::Rib;
        t.family = rib.family;
        t.u = sx / Lc;
        t.lateral = static_cast<std::int8_t>(m);
        t.edge = g.across >= 2 && (m == 0 || m == g.across - 1);
        t.layer = layer_tag(q, g.layers);
        t.clamp = stub;
        s.add({rib.start[0] + sx * e[0] + y * lat[0], rib.start[1] + sx * e[1] + y * lat[1],
               rib.start[2] + sx * e[2] + z},
              r, t);
      }
  }
}

} // namespace

Spheres place_spheres(const GridSpec& g, const Layout& l) {
  Spheres s;
  for (int j = 0; j < static_cast<int>(l.junctions.size()); ++j)
    add_junction(g, l, j, s);
  for (int r = 0; r < static_cast<int>(l.ribs.size()); ++r)
    add_rib(g, l, r, s);
  return s;
}

} // namespace interlock::gridgen
