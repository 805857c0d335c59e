#pragma once
/// The work split: the particles, in storage order, cut into pair regions of equal cost (the
/// threads take whole regions) and each region into reduction blocks (sums combine blocks in block
/// order, so every sum is the same whatever the number of threads). ARCHITECTURE.md §5.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/affine_queue.hpp"

namespace pressdem {

struct EngineState;

/// The pair loop splits the particles into this many regions of consecutive storage slots, the same
/// for every thread count (so sums keep their order), and hands whole regions to the threads. A pair
/// whose two particles lie in one region is booked onto both at once; only a pair across regions
/// leaves a record for the gather. Cell-sorted storage keeps most pairs inside a region.
inline constexpr std::size_t kPairRegions = 16;

/// Each pair region is cut into blocks of about this many particles (at most kBlock + kAlign - 1,
/// cut_blocks()).
inline constexpr std::size_t kBlock = 512;

/// Region and block borders are multiples of this many particles: eight doubles (one cache line) of
/// a per-particle scalar, eight Vec3 (three lines) of a vector, so threads working on neighbouring
/// blocks share no line of the per-particle arrays; also the AVX-512 loops' lane count.
inline constexpr std::size_t kAlign = 8;

/// The borders of the pair regions and of their blocks.
struct WorkSplit {
  std::vector<std::uint32_t> region_start;        ///< pair region r: particles region_start[r] .. region_start[r + 1] - 1
  std::vector<std::uint32_t> region_first_block;  ///< pair region r: blocks region_first_block[r] .. [r + 1] - 1
  std::vector<std::uint32_t> block_start{0};      ///< reduction block b: particles block_start[b] .. block_start[b + 1] - 1

  std::size_t block_count() const noexcept { return block_start.size() - 1; }
  /// First block of the pair regions of share s (0 <= s <= team) of a team of `team` threads: the
  /// blocks whose drift, wall contacts and finish thread s takes.
  std::size_t share_first_block(int s, int team) const noexcept {
    return region_first_block[AffineQueue::share_begin(kPairRegions, s, team)];
  }
};

/// Cuts the particles into pair regions of equal cost (region_start: balanced_borders() of a cost
/// per particle from its list row and its wall candidates), then cut_blocks(). Only at the start and
/// at a re-sort, so the regions (which decide the summation order) are a function of the trajectory
/// alone: the same for every thread count and for a run restarted from a checkpoint.
void split_work(EngineState& engine);
/// Cuts each pair region into blocks of about kBlock particles (block_start, region_first_block),
/// and reserves the per-block scratch for the most blocks a re-sort can give.
void cut_blocks(EngineState& engine);

}  // namespace pressdem
