#include "interlock/clumpgen/fidelity.hpp"

#include <algorithm>
#include <cmath>

namespace interlock::clumpgen {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Intervals = std::vector<std::pair<double, double>>;

double length(const Intervals& v) {
  double s = 0;
  for (const auto& [a, b] : v)
    s += b - a;
  return s;
}

Intervals merge(Intervals v) {
  std::sort(v.begin(), v.end());
  Intervals out;
  for (const auto& iv : v) {
    if (!out.empty() && iv.first <= out.back().second)
      out.back().second = std::max(out.back().second, iv.second);
    else
      out.push_back(iv);
  }
  return out;
}

double overlap(const Intervals& a, const Intervals& b) {
  double s = 0;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double lo = std::max(a[i].first, b[j].first), hi = std::min(a[i].second, b[j].second);
    if (hi > lo)
      s += hi - lo;
    (a[i].second < b[j].second) ? ++i : ++j;
  }
  return s;
}

struct Box {
  double y0, y1, z0, z1;
};

Box bounds(const std::vector<Sphere>& s, const Vec3* lo, const Vec3* hi) {
  Box b{1e300, -1e300, 1e300, -1e300};
  if (lo) {
    b = {(*lo)[1], (*hi)[1], (*lo)[2], (*hi)[2]};
  }
  for (const auto& q : s) {
    b.y0 = std::min(b.y0, q[1] - q[3]);
    b.y1 = std::max(b.y1, q[1] + q[3]);
    b.z0 = std::min(b.z0, q[2] - q[3]);
    b.z1 = std::max(b.z1, q[2] + q[3]);
  }
  return b;
}

struct Sums {
  double mesh = 0, spheres_sum = 0, uni = 0, both = 0;
};

// Rows at cell centres, shifted by an irrational fraction of a cell so that no row runs
// exactly through a mesh edge or a sphere's pole.
template <class MeshRow>
Sums integrate(const Box& b, int n, const std::vector<Sphere>& s, MeshRow mesh_row) {
  const double hy = (b.y1 - b.y0) / n, hz = (b.z1 - b.z0) / n;
  Sums t;
  Intervals chords;
  for (int j = 0; j < n; ++j) {
    const double y = b.y0 + (j + 0.5 + 1.3e-7 * 0.6180339887) * hy;
    for (int k = 0; k < n; ++k) {
      const double z = b.z0 + (k + 0.5 + 1.1e-7 * 0.4142135623) * hz;
      chords.clear();
      double sum = 0;
      for (const auto& q : s) {
        const double d2 = (y - q[1]) * (y - q[1]) + (z - q[2]) * (z - q[2]);
        if (d2 >= q[3] * q[3])
          continue;
        const double h = std::sqrt(q[3] * q[3] - d2);
        chords.emplace_back(q[0] - h, q[0] + h);
        sum += 2 * h;
      }
      const Intervals u = merge(chords);
      const Intervals m = mesh_row(y, z);
      t.mesh += length(m);
      t.spheres_sum += sum;
      t.uni += length(u);
      t.both += overlap(m, u);
    }
  }
  const double cell = hy * hz;
  t.mesh *= cell;
  t.spheres_sum *= cell;
  t.uni *= cell;
  t.both *= cell;
  return t;
}

double sphere_sum(const std::vector<Sphere>& s) {
  double v = 0;
  for (const auto& q : s)
    v += 4.0 / 3.0 * kPi * q[3] * q[3] * q[3];
  return v;
}

} // namespace

double union_volume(const std::vector<Sphere>& s, int n) {
  const Box b = bounds(s, nullptr, nullptr);
  return integrate(b, n, s, [](double, double) { return Intervals{}; }).uni;
}

Fidelity measure_fidelity(const MeshQuery& q, double vs, const std::vector<Sphere>& s,
                          double tolerance) {
  const Box b = bounds(s, &q.lo(), &q.hi());
  const double vsum = sphere_sum(s);
  Fidelity f;
  f.mesh_volume = vs;
  for (int n = 96;; n *= 2) {
    const Sums t = integrate(b, n, s, [&](double y, double z) { return q.inside_along_x(y, z); });
    const double err = std::max(std::abs(t.mesh - vs), std::abs(t.spheres_sum - vsum)) / vs;
    // The union and the intersection are measured on the same lines as the two checks.
    f.clump_volume = t.uni;
    f.outside = std::max(0.0, t.uni - t.both);
    f.uncovered = std::max(0.0, vs - t.both);
    f.error_estimate = err;
    if (2 * err < tolerance || n >= 1536)
      break;
  }
  f.ev = std::abs(vs - f.clump_volume) / vs;
  f.symdiff = f.outside + f.uncovered;
  for (const auto& sp : s) {
    const Vec3 c{sp[0], sp[1], sp[2]};
    const double d = q.distance(c);
    const double p = q.inside(c) ? sp[3] - d : sp[3] + d;
    f.max_protrusion = std::max(f.max_protrusion, p);
  }
  return f;
}

} // namespace interlock::clumpgen
