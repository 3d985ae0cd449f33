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

} // namespace interlock::solver
