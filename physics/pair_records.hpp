#pragma once
/// The records of the pairs across pair regions: a pair whose partner lies in a later region than
/// its row leaves the partner's share of force and torque in a record (written by the pair
/// contacts), which the partner's block gathers once the regions that write to it are done
/// (ARCHITECTURE.md §5). Records are indexed at every list build.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/large_page_allocator.hpp"
#include "core/vec3.hpp"

namespace pressdem {

struct EngineState;

/// What one neighbour-list entry across pair regions contributes to its partner in the current
/// step (the row particle's share is added to its force and torque in the pair loop itself).
struct PairTerm {
  Vec3 force = Vec3::Zero();           ///< on the row particle (N); the partner gets -force
  Vec3 partner_torque = Vec3::Zero();  ///< on the partner (N m), about its centre
};

/// The pair regions first .. last write to the balls of a block: their own rows and partners, and
/// the records of earlier regions' rows. Its finish waits for them (compute_forces_and_finish).
struct RegionSpan {
  std::uint32_t first = 0, last = 0;
};

/// A list entry whose partner lies in its own pair region has no record.
inline constexpr std::uint32_t kNoRecord = UINT32_MAX;

/// Records are stored grouped by partner in reverse-list order, so the gather reads them contiguously.
struct PairRecords {
  LargeArray<PairTerm> terms;             ///< per record
  /// Per particle j: the records of its pairs with rows of earlier pair regions are
  /// offset[j] .. offset[j+1] (size n + 1).
  LargeArray<std::uint32_t> offset;
  /// Per neighbour-list entry: its record when the partner lies in another pair region, else kNoRecord.
  LargeArray<std::uint32_t> of_entry;
  LargeArray<std::uint32_t> balls;        ///< the particles with records, ascending
  std::vector<std::uint32_t> ball_start;  ///< per reduction block: its first entry in balls
  std::vector<RegionSpan> block_regions;  ///< per reduction block, from the list build
  LargeArray<Vec3> dashpot_force;         ///< per record, viscous ball-ball law only: dashpot part of the force (N)
  LargeArray<Vec3> dashpot_torque;        ///< per record, viscous ball-ball law only: its torque on the partner
};

/// At a list build: each entry's record (of_entry), the records of each particle (offset), the
/// particles with records per block (balls, ball_start), the regions that write to each block
/// (block_regions), and the room of the records.
void index_cross_region_records(EngineState& engine);
/// Adds gravity and the records of block b's balls with records to their force and torque, and
/// with dashpots (viscous model and a viscous ball-ball law) the records' dashpot parts to theirs.
void gather_records(EngineState& engine, std::size_t b, bool dashpots);

}  // namespace pressdem
