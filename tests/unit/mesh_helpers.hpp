#pragma once
#include "interlock/clumpgen/mesh.hpp"

#include <cmath>

// A box [0,a] x [0,b] x [0,c] with outward faces.
inline interlock::clumpgen::Mesh box(double a, double b, double c) {
  interlock::clumpgen::Mesh m;
  m.v = {{0, 0, 0}, {a, 0, 0}, {a, b, 0}, {0, b, 0}, {0, 0, c}, {a, 0, c}, {a, b, c}, {0, b, c}};
  m.f = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
         {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

// Rotates about the unit axis u by angle t, then shifts.
inline void rotate_shift(interlock::clumpgen::Mesh& m, interlock::Vec3 u, double t,
                         interlock::Vec3 s) {
  const double c = std::cos(t), sn = std::sin(t), C = 1 - c;
  const double R[3][3] = {{c + u[0] * u[0] * C, u[0] * u[1] * C - u[2] * sn, u[0] * u[2] * C + u[1] * sn},
                          {u[1] * u[0] * C + u[2] * sn, c + u[1] * u[1] * C, u[1] * u[2] * C - u[0] * sn},
                          {u[2] * u[0] * C - u[1] * sn, u[2] * u[1] * C + u[0] * sn, c + u[2] * u[2] * C}};
  for (auto& p : m.v) {
    const interlock::Vec3 q = p;
    for (int i = 0; i < 3; ++i)
      p[i] = R[i][0] * q[0] + R[i][1] * q[1] + R[i][2] * q[2] + s[i];
  }
}
