#pragma once
/// Work items 0 .. count - 1 handed out to the threads of a parallel region with affinity: thread t
/// owns the contiguous share [t count / T, (t + 1) count / T) of T shares, takes its own items from
/// the front, and when they run out takes the other shares' items from their back. So a thread
/// works on the same items step after step, and their data stays in its core's caches (as with a
/// static schedule), while a thread that runs slower in one step leaves its last items to a faster
/// one (as with a dynamic schedule). Either end of a share may be taken first: a thread may take its
/// own items from the back, and the others' from their front.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace pressdem {

class AffineQueue {
 public:
  /// Splits items 0 .. count - 1 into `shares` shares (>= 1). Call outside the parallel region. A team
  /// with fewer threads than shares still gets every item: the other shares are taken from their back.
  void reset(std::uint32_t count, int shares);
  /// First item of share s (0 <= s <= shares) of count items split into `shares` shares, as reset()
  /// splits them: a static schedule over the same shares keeps each thread on its queue share's items.
  static std::size_t share_begin(std::size_t count, int s, int shares) noexcept {
    return count * static_cast<std::size_t>(s) / static_cast<std::size_t>(shares);
  }
  enum class End { front, back };
  /// The next item for thread t (0 <= t), or -1 when every item is taken: from the `own` end of its
  /// own share while it lasts, then from the `others` end of the next shares. Thread-safe; claims from
  /// either end may be mixed.
  std::int64_t next(int t, End own = End::front, End others = End::back) noexcept;

 private:
  /// The untaken items of one share: [front, back), front in the low 32 bits, back in the high.
  struct alignas(64) Share {
    std::atomic<std::uint64_t> range{0};
  };
  std::unique_ptr<Share[]> shares_;
  int share_count_ = 0, capacity_ = 0;
};

inline void AffineQueue::reset(std::uint32_t count, int shares) {
  if (shares > capacity_) {
    shares_ = std::make_unique<Share[]>(static_cast<std::size_t>(shares));
    capacity_ = shares;
  }
  share_count_ = shares;
  for (int s = 0; s < shares; ++s) {
    const std::uint64_t front = share_begin(count, s, shares), back = share_begin(count, s + 1, shares);
    shares_[s].range.store(front | back << 32, std::memory_order_relaxed);
  }
}

inline std::int64_t AffineQueue::next(int t, End own, End others) noexcept {
  // The claims only split the items; the region's closing barrier (or the caller's done-flags,
  // core/round_flags.hpp) orders the work on them.
  constexpr std::uint64_t kLow = 0xffffffffu;
  // Takes a share's first item or its last.
  auto take = [](std::atomic<std::uint64_t>& share, End end) -> std::int64_t {
    for (std::uint64_t r = share.load(std::memory_order_relaxed); (r & kLow) < (r >> 32);) {
      if (end == End::front && share.compare_exchange_weak(r, r + 1, std::memory_order_relaxed))
        return static_cast<std::int64_t>(r & kLow);
      if (end == End::back && share.compare_exchange_weak(r, r - (std::uint64_t{1} << 32), std::memory_order_relaxed))
        return static_cast<std::int64_t>((r >> 32) - 1);
    }
    return -1;
  };
  if (t < share_count_)
    if (const std::int64_t item = take(shares_[t].range, own); item >= 0) return item;
  for (int k = 1; k <= share_count_; ++k)
    if (const std::int64_t item = take(shares_[(t + k) % share_count_].range, others); item >= 0) return item;
  return -1;
}

}  // namespace pressdem
