#pragma once
#include "interlock/solver/engine.hpp"

#include <cmath>

namespace vh {
using namespace interlock::solver;
constexpr double kPi = 3.14159265358979323846;

inline double sphere_mass(double r, double rho = 2650) { return rho * 4.0 / 3.0 * kPi * r * r * r; }

// An engine with one material of direct-form stiffness, no gravity, no local damping.
inline Engine engine(double kn, double ks, double gamma_n, double mu, double dt) {
  Engine e;
  contact::LinearParams c;
  c.kn = kn;
  c.ks = ks;
  c.gamma_n = gamma_n;
  c.mu = mu;
  e.table.set(0, 0, c);
  e.gravity = V4{};
  e.dt = dt;
  e.nl.skin = 1e-4;
  e.sort = false;
  return e;
}

inline Wall plane(V4 point, V4 normal) {
  Wall w;
  w.point = point;
  w.normal = normal;
  return w;
}

inline int index_of(const Engine& e, int id) {
  for (size_t i = 0; i < e.p.size(); ++i)
    if (e.p.id[i] == id)
      return static_cast<int>(i);
  return -1;
}
} // namespace vh
