#pragma once
/// Eight balls' x, y, z components (24 doubles, ball after ball) as three 512-bit vectors, for the
/// per-ball loops: component-wise arithmetic runs on the three vectors as they lie in memory, with no
/// shuffles in and out. Lane k of the three (0 .. 23) holds component k % 3 of ball k / 3.
#if defined(__AVX512F__)
#include <immintrin.h>

#include <algorithm>

namespace pressdem::flat {

/// The three vectors covering eight balls' components.
struct Triple {
  __m512d part[3];
};

/// Loads eight balls' components from 24 doubles at `from`.
inline Triple load(const double* from) noexcept {
  return {{_mm512_loadu_pd(from), _mm512_loadu_pd(from + 8), _mm512_loadu_pd(from + 16)}};
}
inline void store(double* to, const Triple& t) noexcept {
  for (int p = 0; p < 3; ++p) _mm512_storeu_pd(to + 8 * p, t.part[p]);
}

/// One value per ball (eight lanes) repeated for each of its three components. (The maskz forms here
/// and in the callers keep g++ 12 from warning about the undefined source of the plain ones.)
inline Triple spread(__m512d per_ball) noexcept {
  return {{_mm512_maskz_permutexvar_pd(0xff, _mm512_setr_epi64(0, 0, 0, 1, 1, 1, 2, 2), per_ball),
           _mm512_maskz_permutexvar_pd(0xff, _mm512_setr_epi64(2, 3, 3, 3, 4, 4, 4, 5), per_ball),
           _mm512_maskz_permutexvar_pd(0xff, _mm512_setr_epi64(5, 5, 6, 6, 6, 7, 7, 7), per_ball)}};
}

/// A vector (x, y, z) repeated for each of the eight balls.
inline Triple repeat(const double v[3]) noexcept {
  return {{_mm512_setr_pd(v[0], v[1], v[2], v[0], v[1], v[2], v[0], v[1]),
           _mm512_setr_pd(v[2], v[0], v[1], v[2], v[0], v[1], v[2], v[0]),
           _mm512_setr_pd(v[1], v[2], v[0], v[1], v[2], v[0], v[1], v[2])}};
}

/// The sum of the eight lanes, in lane order (g++ 12 warns inside _mm512_reduce_add_pd).
inline double sum(__m512d v) noexcept {
  alignas(64) double lane[8];
  _mm512_store_pd(lane, v);
  double total = 0.0;
  for (double x : lane) total += x;
  return total;
}
/// The largest of the eight lanes (NaN lanes are passed over, as by std::max from 0).
inline double largest(__m512d v) noexcept {
  alignas(64) double lane[8];
  _mm512_store_pd(lane, v);
  double most = 0.0;
  for (double x : lane) most = std::max(most, x);
  return most;
}

/// The components sorted by kind: x, y and z of the eight balls, one vector each.
inline Triple by_component(const Triple& t) noexcept {
  const __m512d a = t.part[0], b = t.part[1], c = t.part[2];
  // Lanes from a and b first (indices 8.. pick b), then the rest from c (indices 8.. pick c).
  const __m512d x = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0), b),
                                           _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13), c);
  const __m512d y = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0), b),
                                           _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14), c);
  const __m512d z = _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0), b),
                                           _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15), c);
  return {{x, y, z}};
}

}  // namespace pressdem::flat
#endif
