#pragma once
// Unit quaternions (w, x, y, z) as rotations: the one definition of q v q* and of the product,
// on components so that the clump integration can run them over arrays of bodies as vector
// loops (the same operations in the same order as on one body, so the same numbers).
#include "interlock/solver/vec.hpp"

#include <array>

namespace interlock::solver {

using Quat = std::array<double, 4>;

// r = q v q* for q = (q0, u): v + q0 t + u x t with t = 2 u x v.
inline void rotate_components(double q0, double u1, double u2, double u3, double vx, double vy, double vz,
                              double& rx, double& ry, double& rz) {
  const double tx = 2.0 * (u2 * vz - u3 * vy), ty = 2.0 * (u3 * vx - u1 * vz), tz = 2.0 * (u1 * vy - u2 * vx);
  rx = (vx + q0 * tx) + (u2 * tz - u3 * ty);
  ry = (vy + q0 * ty) + (u3 * tx - u1 * tz);
  rz = (vz + q0 * tz) + (u1 * ty - u2 * tx);
}

// q v q* (the result's w is v's).
inline V4 rotate(const Quat& q, const V4& v) {
  V4 r{0, 0, 0, v.w};
  rotate_components(q[0], q[1], q[2], q[3], v.x, v.y, v.z, r.x, r.y, r.z);
  return r;
}

// q* v q, the inverse rotation.
inline V4 rotate_inv(const Quat& q, const V4& v) { return rotate({q[0], -q[1], -q[2], -q[3]}, v); }

// a b, on components (a and b overwritten by nothing: the result into c).
inline void multiply_components(double a0, double a1, double a2, double a3, double b0, double b1, double b2,
                                double b3, double& c0, double& c1, double& c2, double& c3) {
  c0 = a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3;
  c1 = a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2;
  c2 = a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1;
  c3 = a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0;
}

} // namespace interlock::solver
