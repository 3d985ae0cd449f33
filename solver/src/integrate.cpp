#include "interlock/solver/integrate.hpp"

#include "simd_columns.hpp"

#include <algorithm>

namespace interlock::solver {
namespace {

inline double damp(double f, double v, double alpha) {
  return f - alpha * (f >= 0 ? f : -f) * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0);
}

#if defined(__AVX2__)
// x, y, z of u into a, its w left.
inline void keep_w(V4& a, __m256d u) { _mm256_store_pd(&a.x, _mm256_blend_pd(u, load(a), 0x8)); }
// damp() on each slot: |f| as f >= 0 ? f : -f, sign(v) as 1, -1 or +0, f - (alpha |f|) sign(v).
inline __m256d damp4(__m256d f, __m256d v, __m256d alpha) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d neg = _mm256_xor_pd(f, _mm256_set1_pd(-0.0));
  const __m256d a = _mm256_blendv_pd(neg, f, _mm256_cmp_pd(f, zero, _CMP_GE_OQ));
  const __m256d s = _mm256_sub_pd(_mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_GT_OQ), one),
                                  _mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_LT_OQ), one));
  return _mm256_sub_pd(f, _mm256_mul_pd(_mm256_mul_pd(alpha, a), s));
}
#endif

// One sphere's step; a fixed or velocity-controlled sphere (inverse mass 0) moves at its set
// velocity, a clump member is left to its clump.
// Returns the squared distance from pos0[i] (0 without pos0).
inline double integrate_one(Particles& p, int i, const V4& g, double dt, double alpha, const V4* pos0) {
  V4& v = p.vel[i];
  if (v.w == 0) {
    if (p.body[i] < 0) {
      p.pos[i].x += dt * v.x;
      p.pos[i].y += dt * v.y;
      p.pos[i].z += dt * v.z;
    }
    if (!pos0)
      return 0;
    const V4 d = p.pos[i] - pos0[i];
    return dot(d, d);
  }
  const double m = 1.0 / v.w;
#if defined(__AVX2__)
  // x, y, z in one vector (the w slots, radius and inverse mass or inertia, kept): the same
  // operations as the components below, without their sign branches.
  const __m256d dt4 = _mm256_set1_pd(dt);
  __m256d f =
      _mm256_add_pd(_mm256_add_pd(load(p.force[i]), load(p.fext[i])), _mm256_mul_pd(_mm256_set1_pd(m), load(g)));
  __m256d t = load(p.torque[i]);
  __m256d vv = load(v), ww = load(p.omega[i]);
  if (alpha > 0) {
    const __m256d a4 = _mm256_set1_pd(alpha);
    f = damp4(f, vv, a4), t = damp4(t, ww, a4);
  }
  vv = _mm256_add_pd(vv, _mm256_mul_pd(_mm256_mul_pd(dt4, f), _mm256_set1_pd(v.w)));
  ww = _mm256_add_pd(ww, _mm256_mul_pd(_mm256_mul_pd(dt4, t), _mm256_set1_pd(p.omega[i].w)));
  keep_w(v, vv);
  const __m256d x0 = load(p.pos[i]);
  const __m256d x1 = _mm256_blend_pd(_mm256_add_pd(x0, _mm256_mul_pd(dt4, vv)), x0, 0x8);
  _mm256_store_pd(&p.pos[i].x, x1);
  keep_w(p.omega[i], ww);
  keep_w(p.rot[i], _mm256_add_pd(load(p.rot[i]), _mm256_mul_pd(dt4, ww)));
  if (!pos0)
    return 0;
  const __m256d d = _mm256_sub_pd(x1, load(pos0[i])), d2 = _mm256_mul_pd(d, d); // w: 0 (the radius twice)
  const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(d2), _mm256_extractf128_pd(d2, 1));
  return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
#else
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
  if (!pos0)
    return 0;
  const V4 d = x - pos0[i];
  return dot(d, d);
#endif
}

} // namespace

bool integrate_range(Particles& p, const V4& g, double dt, double alpha, int lo, int hi, const V4* pos0,
                     double lim2) {
  double far = 0;
  for (int i = lo; i < hi; ++i)
    far = std::max(far, integrate_one(p, i, g, dt, alpha, pos0));
  return far > lim2;
}

// Asks for the cache line at `a` to be this core's alone (x86: prefetchw; elsewhere a prefetch
// for writing, where the compiler has one).
inline void claim_line(const void* a) {
#if defined(__x86_64__)
  asm volatile("prefetchw %0" ::"m"(*static_cast<const char*>(a)));
#else
  __builtin_prefetch(a, 1, 3);
#endif
}

bool integrate_claiming(Particles& p, const V4& g, double dt, double alpha, int lo, int hi, int clo, int chi,
                        const V4* pos0, double lim2) {
  constexpr int chunk = 64, per_line = 64 / sizeof(V4); // spheres; spheres in a 64-byte line
  const int chunks = std::max(1, (hi - lo + chunk - 1) / chunk);
  const int lines = (std::max(0, chi - clo) + per_line - 1) / per_line;
  const int each = (lines + chunks - 1) / chunks; // lines of each array claimed after a chunk
  bool far = false;
  int c = clo;
  for (int a = lo; a < hi; a += chunk) {
    far |= integrate_range(p, g, dt, alpha, a, std::min(hi, a + chunk), pos0, lim2);
    for (int k = 0; k < each && c < chi; ++k, c += per_line) {
      claim_line(&p.pos[c]);
      claim_line(&p.vel[c]);
      claim_line(&p.omega[c]);
    }
  }
  return far;
}

bool integrate_spheres(Particles& p, const V4& g, double dt, double alpha, const ThreadRanges& r, const V4* pos0,
                       double lim2) {
  int moved = 0;
  on_ranges(r, static_cast<int>(p.size()), [&](int, int lo, int hi) {
    if (integrate_range(p, g, dt, alpha, lo, hi, pos0, lim2)) {
#pragma omp atomic write
      moved = 1;
    }
  });
  return moved != 0;
}

} // namespace interlock::solver
