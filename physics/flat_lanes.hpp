#pragma once
/// The per-ball loops' vectors (ARCHITECTURE.md §10), with Google Highway's static target (as wide
/// as -march allows, N = Lanes(Doubles()) lanes of doubles): N balls' x, y, z components (3 N
/// doubles, ball after ball) as three vectors as they lie in memory, so that component-wise
/// arithmetic runs with no shuffles in and out. Part p, lane j holds component (p N + j) % 3 of ball
/// (p N + j) / 3. Per-ball values enter it by a spread, constant vectors by a repeat.
#include <hwy/highway.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace pressdem {

namespace hn = hwy::HWY_NAMESPACE;

namespace lanes {

using Doubles = hn::ScalableTag<double>;
using DoubleVec = hn::Vec<Doubles>;
/// Per-lane 32-bit and 8-bit values beside the doubles (ball and entry indices, flags).
using Uint32s = hn::Rebind<std::uint32_t, Doubles>;
using Uint64s = hn::RebindToUnsigned<Doubles>;
/// Lane indices of a table lookup on doubles.
using DoubleIndices = decltype(hn::SetTableIndices(Doubles(), static_cast<const std::int64_t*>(nullptr)));

/// The largest lane count of any target (AVX-512: 8), for stack buffers.
inline constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

/// N balls' components: part[p] holds the N doubles from 3 i + p N on, for balls i .. i + N - 1.
/// D: the lanes (Doubles, or hn::CappedTag<double, 1> for one ball at a time).
template <class D = Doubles>
struct Flat {
  hn::Vec<D> part[3];
};

template <class D = Doubles>
Flat<D> load_flat(const double* from, D d = D()) noexcept {
  const std::size_t n = hn::Lanes(d);
  return {{hn::LoadU(d, from), hn::LoadU(d, from + n), hn::LoadU(d, from + 2 * n)}};
}
template <class D = Doubles>
void store_flat(double* to, const Flat<D>& t, D d = D()) noexcept {
  const std::size_t n = hn::Lanes(d);
  for (int p = 0; p < 3; ++p) hn::StoreU(t.part[p], d, to + static_cast<std::size_t>(p) * n);
}

/// The lane lookups of spread(), built once per loop: part p, lane j takes ball (p N + j) / 3.
template <class D = Doubles>
class Spreader {
  using V = hn::Vec<D>;

 public:
  Spreader() noexcept {
    const D d;
    const std::size_t n = hn::Lanes(d);
    alignas(64) std::int64_t ball[kMaxLanes];
    for (std::size_t p = 0; p < 3; ++p) {
      for (std::size_t j = 0; j < n; ++j) ball[j] = static_cast<std::int64_t>((p * n + j) / 3);
      index_[p] = hn::SetTableIndices(d, ball);
    }
  }
  /// One value per ball (lane k: ball k) repeated for each of its three components.
  Flat<D> operator()(V per_ball) const noexcept {
    return {{hn::TableLookupLanes(per_ball, index_[0]), hn::TableLookupLanes(per_ball, index_[1]),
             hn::TableLookupLanes(per_ball, index_[2])}};
  }
  /// Part p of the spread alone.
  V part(V per_ball, int p) const noexcept { return hn::TableLookupLanes(per_ball, index_[p]); }

 private:
  decltype(hn::SetTableIndices(D(), static_cast<const std::int64_t*>(nullptr))) index_[3];
};

/// x, y and z of N balls from their flat components (the transpose of a spread), in registers: the
/// vectors just computed need no store and reload. Output lane j of component c is flat element
/// 3 j + c: lane (3 j + c) % N of part (3 j + c) / N, three lookups with one index and two selects.
template <class D = Doubles>
class ComponentSorter {
  using V = hn::Vec<D>;

 public:
  ComponentSorter() noexcept {
    const D d;
    const std::size_t n = hn::Lanes(d);
    alignas(64) std::int64_t lane[kMaxLanes];
    alignas(64) double in_part[2][kMaxLanes];
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t j = 0; j < n; ++j) {
        lane[j] = static_cast<std::int64_t>((3 * j + c) % n);
        for (std::size_t p = 0; p < 2; ++p) in_part[p][j] = (3 * j + c) / n == p ? 1.0 : 0.0;
      }
      index_[c] = hn::SetTableIndices(d, lane);
      for (std::size_t p = 0; p < 2; ++p) from_[c][p] = hn::Gt(hn::Load(d, in_part[p]), hn::Zero(d));
    }
  }
  /// Component c (0: x, 1: y, 2: z) of the N balls.
  V component(const Flat<D>& t, int c) const noexcept {
    const V p0 = hn::TableLookupLanes(t.part[0], index_[c]), p1 = hn::TableLookupLanes(t.part[1], index_[c]);
    const V p2 = hn::TableLookupLanes(t.part[2], index_[c]);
    return hn::IfThenElse(from_[c][0], p0, hn::IfThenElse(from_[c][1], p1, p2));
  }

 private:
  decltype(hn::SetTableIndices(D(), static_cast<const std::int64_t*>(nullptr))) index_[3];
  hn::Mask<D> from_[3][2];  ///< [c][p]: the lanes of component c taken from part p
};

/// A vector (x, y, z) repeated for each of the N balls.
template <class D = Doubles>
Flat<D> repeat(const double v[3], D d = D()) noexcept {
  const std::size_t n = hn::Lanes(d);
  alignas(64) double component[3 * kMaxLanes];
  for (std::size_t k = 0; k < 3 * n; ++k) component[k] = v[k % 3];
  return load_flat(component, d);
}

/// The sum of the lanes, in lane order.
template <class D = Doubles>
double sum_of_lanes(hn::Vec<D> v, D d = D()) noexcept {
  alignas(64) double lane[kMaxLanes];
  hn::StoreU(v, d, lane);
  double total = 0.0;
  for (std::size_t k = 0; k < hn::Lanes(d); ++k) total += lane[k];
  return total;
}

/// The largest of the lanes and 0, as std::max from 0 takes it (a NaN lane is passed over).
template <class D = Doubles>
double largest_of_lanes(hn::Vec<D> v, D d = D()) noexcept {
  alignas(64) double lane[kMaxLanes];
  hn::StoreU(v, d, lane);
  double most = 0.0;
  for (std::size_t k = 0; k < hn::Lanes(d); ++k) most = std::max(most, lane[k]);
  return most;
}

/// Per lane, std::max(most, value): value where it is greater, else most (a NaN value is passed over).
template <class V>
V keep_larger(V most, V value) noexcept {
  return hn::IfThenElse(hn::Gt(value, most), value, most);
}

/// x^2 + y^2 + z^2 per lane, rounded as the plain per-ball loops round a sum of squares from 0:
/// (x^2, then y fused, then z fused).
template <class V>
V fused_squared_norm(V x, V y, V z) noexcept {
  return hn::MulAdd(z, z, hn::MulAdd(y, y, hn::Mul(x, x)));
}

}  // namespace lanes

}  // namespace pressdem
