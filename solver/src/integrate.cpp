#include "interlock/solver/integrate.hpp"

namespace interlock::solver {
namespace {

inline double damp(double f, double v, double alpha) {
  return f - alpha * (f >= 0 ? f : -f) * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0);
}

// One sphere's step; a fixed or velocity-controlled sphere (inverse mass 0) moves at its set
// velocity, a clump member is left to its clump.
inline void integrate_one(Particles& p, int i, const V4& g, double dt, double alpha) {
  V4& v = p.vel[i];
  if (v.w == 0) {
    if (p.body[i] < 0) {
      p.pos[i].x += dt * v.x;
      p.pos[i].y += dt * v.y;
      p.pos[i].z += dt * v.z;
    }
    return;
  }
  const double m = 1.0 / v.w;
  double fx = p.force[i].x + p.fext[i].x + m * g.x, fy = p.force[i].y + p.fext[i].y + m * g.y,
         fz = p.force[i].z + p.fext[i].z + m * g.z;
  V4& w = p.omega[i];
  double tx = p.torque[i].x, ty = p.torque[i].y, tz = p.torque[i].z;
  if (alpha > 0) {
    fx = damp(fx, v.x, alpha), fy = damp(fy, v.y, alpha), fz = damp(fz, v.z, alpha);
    tx = damp(tx, w.x, alpha), ty = damp(ty, w.y, alpha), tz = damp(tz, w.z, alpha);
  }
  v.x += dt * fx * v.w;
  v.y += dt * fy * v.w;
  v.z += dt * fz * v.w;
  V4& x = p.pos[i];
  x.x += dt * v.x;
  x.y += dt * v.y;
  x.z += dt * v.z;
  w.x += dt * tx * w.w;
  w.y += dt * ty * w.w;
  w.z += dt * tz * w.w;
  V4& r = p.rot[i];
  r.x += dt * w.x;
  r.y += dt * w.y;
  r.z += dt * w.z;
}

} // namespace

void integrate_range(Particles& p, const V4& g, double dt, double alpha, int lo, int hi) {
  for (int i = lo; i < hi; ++i)
    integrate_one(p, i, g, dt, alpha);
}

void integrate_spheres(Particles& p, const V4& g, double dt, double alpha, const ThreadRanges& r) {
  on_ranges(r, static_cast<int>(p.size()), [&](int, int lo, int hi) { integrate_range(p, g, dt, alpha, lo, hi); });
}

} // namespace interlock::solver
