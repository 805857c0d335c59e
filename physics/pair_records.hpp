#pragma once
/// The records of the pairs across pair regions: a pair whose partner lies in a later region than
/// its row leaves the partner's share of force and torque in a record (written by the pair
/// contacts), which the partner's block gathers once the regions that write to it are done
/// (ARCHITECTURE.md §5). Records are indexed at every list build.
#include <cstddef>

namespace pressdem {

struct EngineState;

/// At a list build: each entry's record (entry_record), the records of each particle
/// (cross_record_offset), the particles with records per block (cross_balls, cross_ball_start),
/// the regions that write to each block (block_regions), and the room of the records.
void index_cross_region_records(EngineState& engine);
/// Adds gravity and the records of block b's balls with records to their force and torque, and
/// with dashpots (viscous model and a viscous ball-ball law) the records' dashpot parts to theirs.
void gather_records(EngineState& engine, std::size_t b, bool dashpots);

}  // namespace pressdem
