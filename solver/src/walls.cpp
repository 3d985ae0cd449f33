#include "interlock/solver/walls.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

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
  return touch_plane(x, n, ov);
}

void make_dead_weight(Wall& w, double load, double mass, double density_scaling) {
  constexpr double g_n = 9.80665; // standard gravity: a dead weight's mass from its load
  w.servo = false;
  w.load = load;
  w.mass = (mass > 0 ? mass : load / g_n) * density_scaling;
  w.velocity = V4{};
}

void add_membrane(std::vector<Wall>& walls, const MembraneSpec& m) {
  constexpr double pi = 3.14159265358979323846;
  const double half_w = m.radius * std::tan(pi / m.segments), half_h = m.height / (2 * m.layers);
  for (int l = 0; l < m.layers; ++l)
    for (int k = 0; k < m.segments; ++k) {
      const double th = 2 * pi * (k + 0.5) / m.segments;
      Wall w;
      w.name = fmt::format("{}.{}.{}", m.name, l, k);
      w.normal = {-std::cos(th), -std::sin(th), 0, 0};
      w.point = {m.centre.x + m.radius * std::cos(th), m.centre.y + m.radius * std::sin(th),
                 m.centre.z + (2 * l + 1) * half_h, 0};
      w.u = {-std::sin(th), std::cos(th), 0, 0};
      w.v = cross(w.normal, w.u);
      w.half_u = half_w;
      w.half_v = half_h;
      w.material = m.material;
      w.servo = m.servo_on;
      w.servo_target = m.pressure;
      w.servo_area = 4 * half_w * half_h;
      w.servo_gain = m.gain;
      w.servo_max_speed = m.max_speed;
      walls.push_back(w);
    }
}

} // namespace interlock::solver
