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
  // A plane is a thin sheet acting on its front side: a centre behind it is not touched (so
  // planes can stand inside a specimen, as the protective walls around a grid do).
  const double dn = dot(x - point, normal);
  if (dn >= x.w || dn <= 0)
    return false;
  n = normal;
  ov = x.w - dn;
  return true;
}

} // namespace interlock::solver
