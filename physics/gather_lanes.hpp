#pragma once
/// The pair loop's vectors (ARCHITECTURE.md §10), with Highway's static target as in
/// physics/flat_lanes.hpp: lane k holds list entry or batch lane k, so their balls' values come
/// from anywhere in the per-ball arrays (gathers), from a window of nearby balls (NearBalls: the
/// rows of a neighbour list ascend), and the lanes that pass a test are compressed to the front.
#include <array>
#include <cstddef>
#include <cstdint>

#include "physics/flat_lanes.hpp"

namespace pressdem::lanes {

using Int32s = hn::Rebind<std::int32_t, Doubles>;
using Int64s = hn::RebindToSigned<Doubles>;
using Uint8s = hn::Rebind<std::uint8_t, Doubles>;
using Uint32Vec = hn::Vec<Uint32s>;
using DoubleMask = hn::Mask<Doubles>;

/// The x, y and z of N balls, one vector each (lane k: ball k).
struct Xyz {
  DoubleVec x, y, z;
};

/// 3 index + c per lane, as 64-bit gather indices (any uint32 index: no overflow).
HWY_INLINE hn::Vec<Int64s> component_index(Uint32Vec index, int c) noexcept {
  const Int64s di;
  const hn::Vec<Int64s> wide = hn::BitCast(di, hn::PromoteTo(Uint64s(), index));
  return hn::Add(hn::Add(hn::Add(wide, wide), wide), hn::Set(di, c));
}

/// Item index[k] of a plain x, y, z array (component c of item i at [3 i + c]) for the N lanes.
/// With four or eight lanes: a masked load of each item's three components (never past the array)
/// and a transpose (four: by 128-bit halves; eight: by even and odd lanes), the same values as three gathers at less than half their
/// cost; with fewer, gathers.
template <class D = Doubles>  // a template, so that the branch for the other lane counts is not compiled
HWY_INLINE Xyz xyz_of(const double* xyz, Uint32Vec index) noexcept {
  const D d;
  constexpr std::size_t n = hn::MaxLanes(D());
  if constexpr (n == 4 || n == 8) {
    alignas(32) std::uint32_t item[n];
    hn::Store(index, Uint32s(), item);
    const hn::CappedTag<double, 4> d4;
    auto at = [&](std::size_t k) { return hn::MaskedLoad(hn::FirstN(d4, 3), d4, xyz + 3 * std::size_t{item[k]}); };
    // Unqualified calls of Highway ops on d (found by argument-dependent lookup at instantiation):
    // targets of fewer lanes lack some of them.
    hn::Vec<D> quarter[4];  // x y z 0 of one item (four lanes), or of two (eight)
    for (std::size_t q = 0; q < 4; ++q) {
      if constexpr (n == 8) quarter[q] = Combine(d, at(2 * q + 1), at(2 * q));
      else quarter[q] = at(q);
    }
    if constexpr (n == 4) {  // within 128-bit halves first: x0 x1 | z0 z1 and y0 y1 | 0 0, then the halves
      const DoubleVec xz01 = InterleaveLower(d, quarter[0], quarter[1]), xz23 = InterleaveLower(d, quarter[2], quarter[3]);
      const DoubleVec y01 = InterleaveUpper(d, quarter[0], quarter[1]), y23 = InterleaveUpper(d, quarter[2], quarter[3]);
      return {ConcatLowerLower(d, xz23, xz01), ConcatLowerLower(d, y23, y01), ConcatUpperUpper(d, xz23, xz01)};
    } else {  // x0 z0 x1 z1 | x2 z2 x3 z3 and y0 0 y1 0 | y2 0 y3 0, then their even and odd lanes
      const DoubleVec xz01 = ConcatEven(d, quarter[1], quarter[0]), xz23 = ConcatEven(d, quarter[3], quarter[2]);
      const DoubleVec y01 = ConcatOdd(d, quarter[1], quarter[0]), y23 = ConcatOdd(d, quarter[3], quarter[2]);
      return {ConcatEven(d, xz23, xz01), ConcatEven(d, y23, y01), ConcatOdd(d, xz23, xz01)};
    }
  } else {
    return {hn::GatherIndex(d, xyz, component_index(index, 0)), hn::GatherIndex(d, xyz, component_index(index, 1)),
            hn::GatherIndex(d, xyz, component_index(index, 2))};
  }
}

/// per_ball[ball[k]] for the N lanes.
HWY_INLINE DoubleVec value_of(const double* per_ball, Uint32Vec ball) noexcept {
  const Doubles d;
  return hn::GatherIndex(d, per_ball, hn::BitCast(Int64s(), hn::PromoteTo(Uint64s(), ball)));
}

/// N lanes whose balls lie among the N consecutive balls from `first`: their values come from
/// plain loads of those balls and a lane lookup, the same values as by a gather at a fraction of
/// its cost. A batch's rows ascend and repeat (a row has several touching partners), so they
/// mostly qualify.
class NearBalls {
 public:
  /// Whether the lanes' balls `ball` qualify (and if so sets `near`), given `balls` balls in all,
  /// fewer than 2^31: lane 0's ball the lowest, all fewer than N above it, the loads inside the arrays.
  HWY_INLINE static bool of(Uint32Vec ball, std::size_t balls, NearBalls& near) noexcept {
    const Doubles d;
    const std::uint32_t lowest = hn::GetLane(ball);
    if (std::size_t{lowest} + hn::Lanes(d) > balls) return false;
    const Int32s di;
    const hn::Vec<Int32s> offset = hn::BitCast(di, hn::Sub(ball, hn::Set(Uint32s(), lowest)));
    const auto inside = hn::And(hn::Gt(offset, hn::Set(di, -1)), hn::Lt(offset, hn::Set(di, static_cast<std::int32_t>(hn::Lanes(d)))));
    if (!hn::AllTrue(di, inside)) return false;
    near.first_ = lowest;
    near.offset_ = hn::IndicesFromVec(d, hn::PromoteTo(Int64s(), offset));
    return true;
  }
  /// The x, y and z of the lanes' balls in a plain x, y, z array.
  HWY_INLINE Xyz xyz(const double* xyz) const noexcept {
    const Doubles d;
    DoubleVec x, y, z;
    hn::LoadInterleaved3(d, xyz + 3 * first_, x, y, z);
    return {hn::TableLookupLanes(x, offset_), hn::TableLookupLanes(y, offset_), hn::TableLookupLanes(z, offset_)};
  }
  /// The lanes' balls' values in a per-ball array.
  HWY_INLINE DoubleVec value(const double* per_ball) const noexcept {
    return hn::TableLookupLanes(hn::LoadU(Doubles(), per_ball + first_), offset_);
  }

 private:
  std::size_t first_ = 0;
  DoubleIndices offset_;
};

/// The mask's lanes as bits (bit k: lane k).
template <class D>
HWY_INLINE unsigned mask_bits(D d, hn::Mask<D> mask) noexcept {
  std::uint8_t bits[8] = {};
  hn::StoreMaskBits(d, mask, bits);
  return bits[0];
}

/// v as it is, but opaque to the compiler: a product passed through it is not fused into a later
/// sum. (Highway's emulated 128-bit target, where a build asks for it, keeps vectors as arrays; it
/// has no fused operations to keep apart.)
template <class V>
HWY_INLINE V rounded(V v) noexcept {
#if HWY_TARGET != HWY_EMU128
  asm("" : "+x"(v.raw));
#endif
  return v;
}

/// dx^2 + dy^2 + dz^2 per lane: (dx^2 + dy^2) + dz^2 with the last term fused (as the plain
/// loops' Vec3::squaredNorm() rounds it with AVX-512). The pair filter's rest of fewer than N
/// entries takes it on one lane, so that every entry rounds alike whatever Eigen does.
template <class V>
HWY_INLINE V squared_distance(V dx, V dy, V dz) noexcept {
  return hn::MulAdd(dz, dz, hn::Add(rounded(hn::Mul(dx, dx)), rounded(hn::Mul(dy, dy))));
}

/// Per mask of up to eight lanes, the order of compress_to(): nibble t is the t-th selected lane,
/// then the unselected lanes follow. (Highway 1.0.3's Compress of 64-bit lanes copies its table of
/// this kind to the stack at every call; this one stays in place.)
inline constexpr auto kCompressOrder = [] {
  std::array<std::uint32_t, 256> order{};
  for (unsigned mask = 0; mask < 256; ++mask) {
    unsigned t = 0;
    for (unsigned pass = 0; pass < 2; ++pass)
      for (unsigned lane = 0; lane < 8; ++lane)
        if ((mask >> lane & 1u) == (pass == 0 ? 1u : 0u)) order[mask] |= lane << (4 * t++);
  }
  return order;
}();

/// The lanes of `value` selected by `keep` (bit k: lane k), in order, stored at `to` with the
/// other lanes after them (N values written: the ones past the kept lanes are overwritten later).
template <class D>
HWY_INLINE void compress_to(D d, hn::TFromD<D>* to, unsigned keep, hn::Vec<D> value) noexcept {
  const hn::RebindToUnsigned<D> du;
  const hn::RebindToSigned<D> di;
  using Unsigned = hn::TFromD<decltype(du)>;
  const auto shift = hn::ShiftLeft<2>(hn::Iota(du, 0));  // 4 k in lane k
  const auto lane = hn::And(hn::Shr(hn::Set(du, static_cast<Unsigned>(kCompressOrder[keep])), shift),
                            hn::Set(du, static_cast<Unsigned>(hn::Lanes(d) - 1)));
  hn::StoreU(hn::TableLookupLanes(value, hn::IndicesFromVec(d, hn::BitCast(di, lane))), d, to);
}

}  // namespace pressdem::lanes
