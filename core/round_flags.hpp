#pragma once
/// Done-flags of work items for the hand-over between two phases of one parallel region without a
/// barrier: a thread marks item k done in round r once its work on it is complete, and a thread of
/// the next phase waits until the items it reads are done in that round. What the marking thread
/// wrote before the mark is visible to a thread that saw the mark (release / acquire). Each flag
/// holds the latest round it was marked in, so a new round (a larger number) needs no reset.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <thread>

namespace pressdem {

class RoundFlags {
 public:
  /// Items 0 .. count - 1, none of them done in a round after the latest one marked. Allocates only
  /// when count exceeds every earlier count. Call outside the parallel region.
  void resize(std::size_t count) {
    if (count > capacity_) {
      flags_ = std::make_unique<Flag[]>(count);
      capacity_ = count;
    }
    count_ = count;
  }
  std::size_t size() const noexcept { return count_; }
  void mark_done(std::size_t item, std::uint64_t round) noexcept { flags_[item].round.store(round, std::memory_order_release); }
  bool done(std::size_t item, std::uint64_t round) const noexcept {
    return flags_[item].round.load(std::memory_order_acquire) >= round;
  }
  /// Whether items first .. last (inclusive) are all done in round.
  bool all_done(std::size_t first, std::size_t last, std::uint64_t round) const noexcept {
    for (std::size_t item = first; item <= last; ++item)
      if (!done(item, round)) return false;
    return true;
  }
  /// Returns once items first .. last (inclusive) are all done in round. Each must be in the hands of
  /// a running thread (or done), else this never returns. Spins briefly, then gives the core away
  /// between looks (a team larger than the cores).
  void wait_all_done(std::size_t first, std::size_t last, std::uint64_t round) const noexcept {
    for (std::size_t item = first; item <= last; ++item)
      for (int spins = 0; !done(item, round);) {
        if (spins < kSpins) {
          pause();
          ++spins;
        } else {
          std::this_thread::yield();
        }
      }
  }

 private:
  static constexpr int kSpins = 4096;
  static void pause() noexcept {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  /// One cache line per flag: a mark does not disturb the lines that other threads wait on.
  struct alignas(64) Flag {
    std::atomic<std::uint64_t> round{0};
  };
  std::unique_ptr<Flag[]> flags_;
  std::size_t count_ = 0, capacity_ = 0;
};

}  // namespace pressdem
