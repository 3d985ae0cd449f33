#pragma once
// AVX2 helpers of the batched loops and the integration (pair_forces, bond_forces, integrate):
// padded vectors loaded whole, four of them turned into columns and back.
#include "interlock/solver/vec.hpp"

#if defined(__AVX2__)
#include <immintrin.h>

namespace interlock::solver {
namespace { // each file its own copy: they are compiled for different vector widths

// Four rows of four into their first three columns, stored at x, y and z.
inline void columns(__m256d r0, __m256d r1, __m256d r2, __m256d r3, double* x, double* y,
                    double* z) {
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  _mm256_storeu_pd(x, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm256_storeu_pd(y, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm256_storeu_pd(z, _mm256_permute2f128_pd(t0, t2, 0x31));
}
// All four columns (or back: the transpose), the fourth at w.
inline void columns(__m256d r0, __m256d r1, __m256d r2, __m256d r3, double* x, double* y, double* z,
                    double* w) {
  columns(r0, r1, r2, r3, x, y, z);
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1), t3 = _mm256_unpackhi_pd(r2, r3);
  _mm256_storeu_pd(w, _mm256_permute2f128_pd(t1, t3, 0x31));
}
// Columns x, y, z, w of four back into four padded vectors, kept in registers.
inline void from_columns(const double* x, const double* y, const double* z, __m256d w,
                         __m256d r[4]) {
  const __m256d cx = _mm256_loadu_pd(x), cy = _mm256_loadu_pd(y), cz = _mm256_loadu_pd(z);
  const __m256d t0 = _mm256_unpacklo_pd(cx, cy), t1 = _mm256_unpackhi_pd(cx, cy);
  const __m256d t2 = _mm256_unpacklo_pd(cz, w), t3 = _mm256_unpackhi_pd(cz, w);
  r[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  r[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  r[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  r[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
inline __m256d load(const V4& v) { return _mm256_load_pd(&v.x); }

} // namespace
} // namespace interlock::solver
#endif
