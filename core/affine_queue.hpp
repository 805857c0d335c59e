#pragma once
/// Work items 0 .. count - 1 handed out to the threads of a parallel region with affinity: thread t
/// owns the contiguous share [t count / T, (t + 1) count / T) of T shares, takes its own items from
/// the front, and when they run out takes the other shares' items from their back. So a thread
/// works on the same items step after step, and their data stays in its core's caches (as with a
/// static schedule), while a thread that runs slower in one step leaves its last items to a faster
/// one (as with a dynamic schedule).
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
  /// The next item for thread t (0 <= t), or -1 when every item is taken. Thread-safe.
  std::int64_t next(int t) noexcept;
  /// Calls body(item) for every item that thread t takes, until every item is taken.
  template <class Body>
  void for_each_taken(int t, Body&& body) {
    for (std::int64_t item; (item = next(t)) >= 0;) body(static_cast<std::size_t>(item));
  }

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
    const std::uint64_t front = std::uint64_t{count} * static_cast<std::uint64_t>(s) / static_cast<std::uint64_t>(shares);
    const std::uint64_t back = std::uint64_t{count} * static_cast<std::uint64_t>(s + 1) / static_cast<std::uint64_t>(shares);
    shares_[s].range.store(front | back << 32, std::memory_order_relaxed);
  }
}

inline std::int64_t AffineQueue::next(int t) noexcept {
  // The claims only split the items; the region's closing barrier orders the work on them.
  constexpr std::uint64_t kLow = 0xffffffffu;
  if (t < share_count_) {
    std::atomic<std::uint64_t>& own = shares_[t].range;
    for (std::uint64_t r = own.load(std::memory_order_relaxed); (r & kLow) < (r >> 32);)
      if (own.compare_exchange_weak(r, r + 1, std::memory_order_relaxed)) return static_cast<std::int64_t>(r & kLow);
  }
  for (int k = 1; k <= share_count_; ++k) {
    std::atomic<std::uint64_t>& other = shares_[(t + k) % share_count_].range;
    for (std::uint64_t r = other.load(std::memory_order_relaxed); (r & kLow) < (r >> 32);)
      if (other.compare_exchange_weak(r, r - (std::uint64_t{1} << 32), std::memory_order_relaxed))
        return static_cast<std::int64_t>((r >> 32) - 1);
  }
  return -1;
}

}  // namespace pressdem
