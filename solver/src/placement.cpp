#include "interlock/solver/placement.hpp"

#include <cmath>

namespace interlock::solver {
namespace {
long key3(long a, long b, long c) { return ((a + 1) << 42) | ((b + 1) << 21) | (c + 1); }
} // namespace

Placer::Placer(const V4& lo, const V4& hi, double rmax, std::uint64_t seed)
    : lo_(lo), hi_(hi), cell_(2 * rmax), rng_(seed) {}

bool Placer::in_region(const V4& c, double bound) const {
  if (cyl_r_ <= 0)
    return true;
  return std::hypot(c.x - 0.5 * (lo_.x + hi_.x), c.y - 0.5 * (lo_.y + hi_.y)) + bound <= cyl_r_;
}

bool Placer::place(double r, V4& out, int tries) {
  std::uniform_real_distribution<double> ux(lo_.x + r, hi_.x - r), uy(lo_.y + r, hi_.y - r),
      uz(lo_.z + r, hi_.z - r);
  for (int t = 0; t < tries; ++t) {
    const V4 c{ux(rng_), uy(rng_), uz(rng_), r};
    if (in_region(c, r) && free(c)) {
      cells_[key(c)].push_back(c);
      out = c;
      return true;
    }
  }
  return false;
}

bool Placer::place_group(const std::vector<V4>& members, double bound, V4& centre, std::array<double, 4>& q,
                         int tries) {
  std::uniform_real_distribution<double> ux(lo_.x + bound, hi_.x - bound), uy(lo_.y + bound, hi_.y - bound),
      uz(lo_.z + bound, hi_.z - bound);
  std::vector<V4> world(members.size());
  for (int t = 0; t < tries; ++t) {
    const V4 c{ux(rng_), uy(rng_), uz(rng_), 0};
    q = random_quaternion(rng_);
    if (!in_region(c, bound))
      continue;
    bool ok = true;
    for (size_t m = 0; m < members.size() && ok; ++m) {
      world[m] = c + rotate(q, members[m]);
      world[m].w = members[m].w;
      ok = free(world[m]);
    }
    if (!ok)
      continue;
    for (const auto& w : world)
      insert(w);
    centre = c;
    return true;
  }
  return false;
}

long Placer::key(const V4& c) const { return key3(cx(c.x, lo_.x), cx(c.y, lo_.y), cx(c.z, lo_.z)); }
long Placer::cx(double v, double l) const { return static_cast<long>(std::floor((v - l) / cell_)); }

bool Placer::free(const V4& c) const {
  const long a = cx(c.x, lo_.x), b = cx(c.y, lo_.y), d = cx(c.z, lo_.z);
  for (long i = a - 1; i <= a + 1; ++i)
    for (long j = b - 1; j <= b + 1; ++j)
      for (long k = d - 1; k <= d + 1; ++k) {
        auto it = cells_.find(key3(i, j, k));
        if (it == cells_.end())
          continue;
        for (const auto& o : it->second) {
          const V4 dd = o - c;
          if (dot(dd, dd) < (o.w + c.w) * (o.w + c.w))
            return false;
        }
      }
  return true;
}

std::array<double, 4> random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0, 1);
  std::array<double, 4> q{g(rng), g(rng), g(rng), g(rng)};
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q)
    x /= n;
  return q;
}

double bounding_radius(const ClumpTemplate& t) {
  double b = 0;
  for (const auto& q : t.spheres)
    b = std::max(b, std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) + q[3]);
  return b;
}

double equivalent_diameter(const ClumpTemplate& t) {
  return std::cbrt(6 * t.volume / 3.14159265358979323846);
}

ClumpTemplate scaled(const ClumpTemplate& t, double s) {
  ClumpTemplate c = t;
  for (auto& q : c.spheres)
    for (double& x : q)
      x *= s;
  c.volume *= s * s * s;
  for (double& m : c.principal_moments)
    m *= s * s * s * s * s;
  for (double& x : c.centroid)
    x *= s;
  return c;
}

} // namespace interlock::solver
