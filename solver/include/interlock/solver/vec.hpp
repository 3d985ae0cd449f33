#pragma once
// A padded 3-vector with a spare fourth slot (radius, inverse mass, ...): one 32-byte load per
// particle field, the layout of the solver's state arrays.
#include <cmath>

namespace interlock::solver {

struct alignas(32) V4 {
  double x = 0, y = 0, z = 0, w = 0;
};

inline V4 operator+(const V4& a, const V4& b) { return {a.x + b.x, a.y + b.y, a.z + b.z, a.w}; }
inline V4 operator-(const V4& a, const V4& b) { return {a.x - b.x, a.y - b.y, a.z - b.z, a.w}; }
inline V4 operator*(double s, const V4& a) { return {s * a.x, s * a.y, s * a.z, a.w}; }
inline double dot(const V4& a, const V4& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V4 cross(const V4& a, const V4& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x, 0};
}
inline double norm(const V4& a) { return std::sqrt(dot(a, a)); }
inline void add(V4& a, const V4& b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
}
inline void sub(V4& a, const V4& b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
}

} // namespace interlock::solver
