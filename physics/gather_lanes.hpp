#pragma once
/// The pair loop's vectors (ARCHITECTURE.md §10), with Highway's static target as in
/// physics/flat_lanes.hpp: lane k holds list entry or batch lane k, so their balls' values come
/// from anywhere in the per-ball arrays (gathers), from a window of nearby balls (NearBalls: the
/// rows of a neighbour list ascend), and the lanes that pass a test are compressed to the front.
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
inline hn::Vec<Int64s> component_index(Uint32Vec index, int c) noexcept {
  const Int64s di;
  const hn::Vec<Int64s> wide = hn::BitCast(di, hn::PromoteTo(Uint64s(), index));
  return hn::Add(hn::Add(hn::Add(wide, wide), wide), hn::Set(di, c));
}

/// Item index[k] of a plain x, y, z array (component c of item i at [3 i + c]) for the N lanes.
inline Xyz xyz_of(const double* xyz, Uint32Vec index) noexcept {
  const Doubles d;
  return {hn::GatherIndex(d, xyz, component_index(index, 0)), hn::GatherIndex(d, xyz, component_index(index, 1)),
          hn::GatherIndex(d, xyz, component_index(index, 2))};
}

/// per_ball[ball[k]] for the N lanes.
inline DoubleVec value_of(const double* per_ball, Uint32Vec ball) noexcept {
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
  static bool of(Uint32Vec ball, std::size_t balls, NearBalls& near) noexcept {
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
  Xyz xyz(const double* xyz) const noexcept {
    const Doubles d;
    DoubleVec x, y, z;
    hn::LoadInterleaved3(d, xyz + 3 * first_, x, y, z);
    return {hn::TableLookupLanes(x, offset_), hn::TableLookupLanes(y, offset_), hn::TableLookupLanes(z, offset_)};
  }
  /// The lanes' balls' values in a per-ball array.
  DoubleVec value(const double* per_ball) const noexcept {
    return hn::TableLookupLanes(hn::LoadU(Doubles(), per_ball + first_), offset_);
  }

 private:
  std::size_t first_ = 0;
  DoubleIndices offset_;
};

/// The mask's lanes as bits (bit k: lane k).
template <class D>
unsigned mask_bits(D d, hn::Mask<D> mask) noexcept {
  std::uint8_t bits[8] = {};
  hn::StoreMaskBits(d, mask, bits);
  return bits[0];
}

/// v as it is, but opaque to the compiler: a product passed through it is not fused into a later
/// sum. (Highway's emulated target, for x86-64 without SSSE3, keeps vectors as arrays; it has no
/// fused operations to keep apart.)
inline DoubleVec rounded(DoubleVec v) noexcept {
#if HWY_TARGET != HWY_EMU128
  asm("" : "+x"(v.raw));
#endif
  return v;
}

/// dx^2 + dy^2 + dz^2 per lane, rounded as the plain loops' Vec3::squaredNorm() rounds it:
/// (dx^2 + dy^2) + dz^2 with the last term fused.
inline DoubleVec squared_distance(DoubleVec dx, DoubleVec dy, DoubleVec dz) noexcept {
  return hn::MulAdd(dz, dz, hn::Add(rounded(hn::Mul(dx, dx)), rounded(hn::Mul(dy, dy))));
}

/// The lanes of `value` selected by `keep` (bit k: lane k), in order, stored at `to` with the
/// other lanes after them (N values written: the ones past the kept lanes are overwritten later).
template <class D>
void compress_to(D d, typename hn::TFromD<D>* to, unsigned keep, hn::Vec<D> value) noexcept {
  const std::uint8_t bits[8] = {static_cast<std::uint8_t>(keep)};
  hn::StoreU(hn::Compress(value, hn::LoadMaskBits(d, bits)), d, to);
}

}  // namespace pressdem::lanes
