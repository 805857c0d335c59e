#pragma once
/// The lanes of a batch of contacts (physics/pair_batch.hpp, physics/wall_batch.hpp) for a law that
/// keeps history beyond the shear (Law::kExtraHistory > 0, physics/contact_law.hpp): kept by the
/// contact loop beside its batch, so that the batches of the other laws stay as they are.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/particle_store.hpp"
#include "physics/contact_law.hpp"
#include "physics/flat_lanes.hpp"

namespace pressdem {

template <int Size>
struct ExtraHistoryLanes {
  std::array<std::array<double, Size>, kMaxExtraHistory> history;  ///< component c of lane k: [c][k], in and out
  std::array<double, Size> dissipated;                             ///< J, ContactLane::dissipated
  std::array<double, Size> rolling_inertia;  ///< kg m^2, I_r of the EPSD rolling damper (EpsdRolling only)

  /// Lane k's history into the contact, before the law: its first Width components (at most the
  /// lane's three; a rolling wrapper's own components are read by the batch, not the law).
  template <int Width>
  [[gnu::always_inline]] inline void load(int k, ContactLane& c) const noexcept {
    c.h0 = history[0][k];
    if constexpr (Width > 1) c.h1 = history[1][k];
    if constexpr (Width > 2) c.h2 = history[2][k];  // a rolling wrapper's fourth component stays in the lanes
  }
  /// The same back, after the law: what it left in the lane's three components, and its
  /// dissipated work.
  template <int Width>
  [[gnu::always_inline]] inline void store(int k, const ContactLane& c) noexcept {
    history[0][k] = c.h0;
    if constexpr (Width > 1) history[1][k] = c.h1;
    if constexpr (Width > 2) history[2][k] = c.h2;
    dissipated[k] = c.dissipated;
  }

  /// Lanes 0 .. count - 1 from the entries' history (Width doubles per entry, entry[k]'s at
  /// extra[Width entry[k]]): N lanes of consecutive entries by one interleaved load, the others
  /// one by one. Copies only, so every way gives the same lanes.
  template <int Width>
  void gather_from(const double* __restrict extra, const std::uint32_t* entry, int count) noexcept {
    copy<Width, true>(extra, entry, count);
  }
  /// The same back: lanes 0 .. count - 1 into the entries' history.
  template <int Width>
  void scatter_to(double* __restrict extra, const std::uint32_t* entry, int count) noexcept {
    copy<Width, false>(extra, entry, count);
  }

 private:
  /// Lanes 0 .. count - 1 from (In) or into the entries' history at extra.
  template <int Width, bool In, class Pointer>
  void copy(Pointer extra, const std::uint32_t* entry, int count) noexcept {
    static_assert(Width >= 1 && Width <= 4);
    const lanes::Doubles d;
    const lanes::Uint32s du;
    const int n = static_cast<int>(hn::Lanes(d));
    int k = 0;
    for (; k + n <= count; k += n) {
      if (hn::AllTrue(du, hn::Eq(hn::LoadU(du, entry + k), hn::Iota(du, entry[k]))))
        copy_block<Width, In>(d, extra + std::size_t{Width} * entry[k], k);
      else
        copy_one_by_one<Width, In>(extra, entry, k, k + n);
    }
    copy_one_by_one<Width, In>(extra, entry, k, count);
  }
  /// Lanes k .. k + N - 1 from (In) or into the Width N doubles at block, entry after entry.
  template <int Width, bool In, class Pointer>
  void copy_block(lanes::Doubles d, Pointer block, int k) noexcept {
    hn::Vec<lanes::Doubles> a, b, c, e;
    if constexpr (In) {
      if constexpr (Width == 1) a = hn::LoadU(d, block);
      if constexpr (Width == 2) hn::LoadInterleaved2(d, block, a, b);
      if constexpr (Width == 3) hn::LoadInterleaved3(d, block, a, b, c);
      if constexpr (Width == 4) hn::LoadInterleaved4(d, block, a, b, c, e);
      hn::StoreU(a, d, history[0].data() + k);
      if constexpr (Width > 1) hn::StoreU(b, d, history[1].data() + k);
      if constexpr (Width > 2) hn::StoreU(c, d, history[2].data() + k);
      if constexpr (Width > 3) hn::StoreU(e, d, history[3].data() + k);
    } else {
      a = hn::LoadU(d, history[0].data() + k);
      if constexpr (Width > 1) b = hn::LoadU(d, history[1].data() + k);
      if constexpr (Width > 2) c = hn::LoadU(d, history[2].data() + k);
      if constexpr (Width > 3) e = hn::LoadU(d, history[3].data() + k);
      if constexpr (Width == 1) hn::StoreU(a, d, block);
      if constexpr (Width == 2) hn::StoreInterleaved2(a, b, d, block);
      if constexpr (Width == 3) hn::StoreInterleaved3(a, b, c, d, block);
      if constexpr (Width == 4) hn::StoreInterleaved4(a, b, c, e, d, block);
    }
  }
  /// Lanes begin .. end - 1 one by one.
  template <int Width, bool In, class Pointer>
  void copy_one_by_one(Pointer extra, const std::uint32_t* entry, int begin, int end) noexcept {
    for (int k = begin; k < end; ++k)
      for (int c = 0; c < Width; ++c) {
        if constexpr (In) history[c][k] = extra[std::size_t{Width} * entry[k] + c];
        else extra[std::size_t{Width} * entry[k] + c] = history[c][k];
      }
  }
};

/// What a loop keeps for a law without extra history: nothing.
struct NoExtraHistoryLanes {};

/// The lanes a loop keeps for Law beside a batch of Size lanes.
template <class Law, int Size>
using ExtraLanesOf = std::conditional_t<(Law::kExtraHistory > 0), ExtraHistoryLanes<Size>, NoExtraHistoryLanes>;

}  // namespace pressdem
