#include "interlock/solver/walls.hpp"

#include <algorithm>

namespace interlock::solver {

V4 Wall::closest(const V4& x) const {
  const V4 r = x - point;
  if (!finite())
    return x - dot(r, normal) * normal;
  const double a = std::clamp(dot(r, u), -half_u, half_u);
  const double b = std::clamp(dot(r, v), -half_v, half_v);
  return point + a * u + b * v;
}

bool Wall::touch(const V4& x, V4& n, double& ov) const {
  if (finite()) {
    const V4 d = x - closest(x);
    const double dist = norm(d);
    if (dist >= x.w || dist <= 0)
      return false;
    n = (1.0 / dist) * d;
    ov = x.w - dist;
    return true;
  }
  const double dn = dot(x - point, normal);
  if (dn >= x.w)
    return false;
  n = normal;
  ov = x.w - dn;
  return true;
}

} // namespace interlock::solver
