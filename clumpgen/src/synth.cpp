#include "interlock/clumpgen/synth.hpp"

#include "cgal_mesh.hpp"
#include "interlock/core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <cmath>
#include <map>
#include <random>

namespace interlock::clumpgen {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SM = CGAL::Surface_mesh<K::Point_3>;
constexpr double kPi = 3.14159265358979323846;

} // namespace

Mesh synth_particle(const SynthOptions& o) {
  if (o.vertices < 4)
    fail("synth", "--vertices", std::to_string(o.vertices), "at least 4 points make a solid");
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = 1, b = o.elongation, c = o.elongation * o.flatness;
  std::vector<K::Point_3> pts;
  for (int i = 0; i < o.vertices; ++i) {
    double x = g(rng), y = g(rng), z = g(rng);
    const double n = std::sqrt(x * x + y * y + z * z);
    const double s = 1 + o.roughness * u(rng);
    pts.emplace_back(a * s * x / n, b * s * y / n, c * s * z / n);
  }
  SM sm;
  CGAL::convex_hull_3(pts.begin(), pts.end(), sm);
  Mesh m = mesh_from_surface_mesh(sm);
  // Scale to the equivalent-sphere diameter (volume by the divergence theorem).
  double v6 = 0;
  for (const auto& t : m.f) {
    const auto &A = m.v[t[0]], &B = m.v[t[1]], &C = m.v[t[2]];
    v6 += A[0] * (B[1] * C[2] - B[2] * C[1]) - A[1] * (B[0] * C[2] - B[2] * C[0]) +
          A[2] * (B[0] * C[1] - B[1] * C[0]);
  }
  const double deq = std::cbrt(6 * (v6 / 6) / kPi);
  transform(m, o.size / deq, {0, 0, 0});
  return m;
}

Mesh icosphere(double radius, int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  Mesh m;
  m.v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  m.f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
         {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
         {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < levels; ++l)
    m = subdivide(m);
  for (auto& p : m.v) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (double& x : p)
      x *= radius / n;
  }
  return m;
}

Mesh subdivide(const Mesh& in) {
  Mesh m;
  m.v = in.v;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end())
      return it->second;
    const auto &p = m.v[a], &q = m.v[b];
    m.v.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
    return mid[key] = static_cast<int>(m.v.size()) - 1;
  };
  for (const auto& t : in.f) {
    const int ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    m.f.push_back({t[0], ab, ca});
    m.f.push_back({t[1], bc, ab});
    m.f.push_back({t[2], ca, bc});
    m.f.push_back({ab, bc, ca});
  }
  return m;
}

} // namespace interlock::clumpgen
