#pragma once
/// Four lanes per 256-bit vector, for the pair filter, the batch completion and the per-ball loops on
/// targets with AVX2 but without AVX-512 (which take the eight-lane paths instead): four balls' x, y,
/// z from a plain x, y, z array, the compress of selected lanes that AVX2 lacks as an instruction, and
/// four balls' components as they lie (Flat).
#if defined(__AVX2__) && !defined(__AVX512F__)
#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cstdint>

namespace pressdem::four {

/// The x, y and z of four balls, one vector each (lane k: ball k).
struct Xyz {
  __m256d x, y, z;
};

/// Balls ball[0 .. 3] (any valid indices) of a plain x, y, z array: a masked load of each ball's three
/// components (never past the array) and a 4 x 4 transpose. The values are the stored ones.
inline Xyz xyz_of(const double* xyz, const std::uint32_t* ball) noexcept {
  const __m256i first_three = _mm256_setr_epi64x(-1, -1, -1, 0);
  auto at = [&](int k) { return _mm256_maskload_pd(xyz + 3 * std::size_t{ball[k]}, first_three); };
  const __m256d b0 = at(0), b1 = at(1), b2 = at(2), b3 = at(3);
  const __m256d xz01 = _mm256_unpacklo_pd(b0, b1), y01 = _mm256_unpackhi_pd(b0, b1);  // x0 x1 z0 z1 / y0 y1 . .
  const __m256d xz23 = _mm256_unpacklo_pd(b2, b3), y23 = _mm256_unpackhi_pd(b2, b3);
  return {_mm256_permute2f128_pd(xz01, xz23, 0x20), _mm256_permute2f128_pd(y01, y23, 0x20),
          _mm256_permute2f128_pd(xz01, xz23, 0x31)};
}

/// per_ball[ball[k]] for the four lanes.
inline __m256d value_of(const double* per_ball, const std::uint32_t* ball) noexcept {
  return _mm256_setr_pd(per_ball[ball[0]], per_ball[ball[1]], per_ball[ball[2]], per_ball[ball[3]]);
}

/// Per 4-bit lane mask: the 32-bit permute indices that move the selected lanes, in order, to the front.
/// wide: of 64-bit lanes (two 32-bit halves each); narrow: of 32-bit lanes.
struct CompressTable {
  alignas(32) std::array<std::array<std::int32_t, 8>, 16> wide{}, narrow{};
  constexpr CompressTable() {
    for (int mask = 0; mask < 16; ++mask) {
      int to = 0;
      for (int lane = 0; lane < 4; ++lane)
        if (mask >> lane & 1) {
          wide[mask][2 * to] = 2 * lane;
          wide[mask][2 * to + 1] = 2 * lane + 1;
          narrow[mask][to] = lane;
          ++to;
        }
    }
  }
};
inline constexpr CompressTable kCompress{};

/// The lanes of `value` selected by mask, moved to the front (the other lanes hold copies, to be
/// overwritten later), stored as four doubles at `to`. All four selected: a plain store.
inline void compress_store(double* to, unsigned mask, __m256d value) noexcept {
  if (mask == 0xfu) return _mm256_storeu_pd(to, value);
  const __m256i index = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.wide[mask].data()));
  _mm256_storeu_pd(to, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(value), index)));
}
/// The same for four 32-bit values, stored as four std::uint32_t at `to`.
inline void compress_store(std::uint32_t* to, unsigned mask, __m128i value) noexcept {
  if (mask == 0xfu) return _mm_storeu_si128(reinterpret_cast<__m128i*>(to), value);
  const __m256i index = _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.narrow[mask].data()));
  const __m256i moved = _mm256_permutevar8x32_epi32(_mm256_zextsi128_si256(value), index);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(to), _mm256_castsi256_si128(moved));
}

/// Four balls' x, y, z components (12 doubles, ball after ball) as three vectors, for the per-ball
/// loops, as flat_components.hpp does for eight: lane k of the three (0 .. 11) holds component k % 3
/// of ball k / 3.
struct Flat {
  __m256d part[3];
};

inline Flat load(const double* from) noexcept {
  return {{_mm256_loadu_pd(from), _mm256_loadu_pd(from + 4), _mm256_loadu_pd(from + 8)}};
}
inline void store(double* to, const Flat& t) noexcept {
  for (int p = 0; p < 3; ++p) _mm256_storeu_pd(to + 4 * p, t.part[p]);
}

/// One value per ball (four lanes) repeated for each of its three components.
inline Flat spread(__m256d per_ball) noexcept {
  return {{_mm256_permute4x64_pd(per_ball, 0x40), _mm256_permute4x64_pd(per_ball, 0xa5),
           _mm256_permute4x64_pd(per_ball, 0xfe)}};  // balls 0 0 0 1, 1 1 2 2, 2 3 3 3
}

/// A vector (x, y, z) repeated for each of the four balls.
inline Flat repeat(const double v[3]) noexcept {
  return {{_mm256_setr_pd(v[0], v[1], v[2], v[0]), _mm256_setr_pd(v[1], v[2], v[0], v[1]),
           _mm256_setr_pd(v[2], v[0], v[1], v[2])}};
}

/// The components sorted by kind: x, y and z of the four balls, one vector each.
inline Xyz by_component(const Flat& t) noexcept {
  const __m256d a = t.part[0], b = t.part[1], c = t.part[2];  // x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3
  const __m256d x = _mm256_blend_pd(_mm256_blend_pd(a, b, 0x4), c, 0x2);  // x0 x3 x2 x1
  const __m256d y = _mm256_blend_pd(_mm256_blend_pd(a, b, 0x9), c, 0x4);  // y1 y0 y3 y2
  const __m256d z = _mm256_blend_pd(_mm256_blend_pd(a, b, 0x2), c, 0x9);  // z2 z1 z0 z3
  return {_mm256_permute4x64_pd(x, 0x6c), _mm256_permute4x64_pd(y, 0xb1), _mm256_permute4x64_pd(z, 0xc6)};
}

/// The sum of the four lanes, in lane order.
inline double sum(__m256d v) noexcept {
  alignas(32) double lane[4];
  _mm256_store_pd(lane, v);
  return ((lane[0] + lane[1]) + lane[2]) + lane[3];
}
/// The largest of the four lanes (NaN lanes are passed over, as by std::max from 0).
inline double largest(__m256d v) noexcept {
  alignas(32) double lane[4];
  _mm256_store_pd(lane, v);
  double most = 0.0;
  for (double x : lane) most = std::max(most, x);
  return most;
}

/// v as it is, but opaque to the compiler: a product passed through it is not fused into a later sum.
inline __m256d rounded(__m256d v) noexcept {
  asm("" : "+x"(v));
  return v;
}

/// dx^2 + dy^2 + dz^2 per lane, rounded as the plain loops' Vec3::squaredNorm() rounds it:
/// (dx^2 + dy^2) + dz^2 with the last term fused.
inline __m256d squared_norm(__m256d dx, __m256d dy, __m256d dz) noexcept {
  return _mm256_fmadd_pd(dz, dz, _mm256_add_pd(rounded(_mm256_mul_pd(dx, dx)), rounded(_mm256_mul_pd(dy, dy))));
}

}  // namespace pressdem::four
#endif
