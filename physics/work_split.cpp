#include "physics/work_split.hpp"

#include <bit>

#include "core/balanced_split.hpp"
#include "physics/engine_state.hpp"

namespace pressdem {

namespace {

/// What a particle costs a step, for splitting it into pair regions of equal cost (the threads take
/// whole regions): per particle (drift and finish), per entry of its list row (filter, and the law
/// when touching) and per wall that may touch it (the wall contact). Nanoseconds on one thread of the
/// 20 x 20 x 50 bed of bench/bed_throughput (ARCHITECTURE.md §10).
constexpr std::uint64_t kParticleCost = 5, kEntryCost = 11, kWallCost = 27;


}  // namespace

void split_work(EngineState& engine) {
  const std::size_t n = engine.particles.size();
  const NeighbourList& nl = engine.neighbours;
  balanced_borders(n, kPairRegions, kAlign, [&](std::size_t i) {
    return kParticleCost + kEntryCost * (nl.row_offset[i + 1] - nl.row_offset[i]) +
           kWallCost * static_cast<std::uint64_t>(std::popcount(engine.broad_phase.candidates[i]));
  }, engine.split.region_start);
  cut_blocks(engine);
}

void cut_blocks(EngineState& engine) {
  // At most one block per kBlock particles and one more per region: reserved, so that a re-sort with
  // more blocks than before allocates nothing in the step loop.
  const std::size_t most = engine.particles.size() / kBlock + kPairRegions + 1;
  for (auto* v : {&engine.split.block_start, &engine.wall_contacts.ball_start, &engine.records.ball_start}) v->reserve(most);
  for (auto* v : {&engine.wall_contacts.sums, &engine.finish_sums}) v->reserve(most);
  engine.position_sums.reserve(most);
  engine.records.block_regions.reserve(most);
  engine.wall_contacts.block_loads.reserve(most * engine.walls.size());
  engine.split.block_start.assign(1, 0);
  engine.split.region_first_block.assign(kPairRegions + 1, 0);
  for (std::size_t r = 0; r < kPairRegions; ++r) {
    even_pieces(engine.split.region_start[r], engine.split.region_start[r + 1], kBlock, kAlign,
                engine.split.block_start);
    engine.split.region_first_block[r + 1] = static_cast<std::uint32_t>(engine.split.block_start.size() - 1);
  }
}

}  // namespace pressdem
