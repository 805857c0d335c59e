#include "physics/work_split.hpp"

#include <array>
#include <bit>
#include <variant>

#include "core/balanced_split.hpp"
#include "physics/engine_state.hpp"

namespace pressdem {

namespace {

/// What a particle costs a step, for splitting it into pair regions of equal cost (the threads take
/// whole regions, and the wall contacts of their own blocks): per particle (drift and finish), per
/// entry of its list row (filter, and the law when touching) and per wall that may touch it (the
/// wall's query and the contact's booking). Nanoseconds on one thread: the particle and the entry
/// from the 20 x 20 x 50 bed of bench/bed_throughput, a plane from its walls, the surfaces of
/// revolution and the worm from the consolidated 7 mm press (ARCHITECTURE.md §10), where a worm
/// candidate costs five times a casing one: counted alike, the thread whose share holds the balls
/// along the worm took most of the step.
constexpr std::uint64_t kParticleCost = 5, kEntryCost = 11, kPlaneCost = 27, kRevolutionCost = 55, kWormCost = 250;

std::uint64_t candidate_cost(const Wall& wall) noexcept {
  if (std::holds_alternative<Worm>(wall.shape)) return kWormCost;
  if (std::holds_alternative<Plane>(wall.shape)) return kPlaneCost;
  return kRevolutionCost;
}

}  // namespace

void split_work(EngineState& engine) {
  const std::size_t n = engine.particles.size();
  const NeighbourList& nl = engine.neighbours;
  std::array<std::uint64_t, kMaxWalls> wall_cost{};
  for (std::size_t w = 0; w < engine.walls.size(); ++w) wall_cost[w] = candidate_cost(engine.walls[w]);
  balanced_borders(n, kPairRegions, kAlign, [&](std::size_t i) {
    std::uint64_t cost = kParticleCost + kEntryCost * (nl.row_offset[i + 1] - nl.row_offset[i]);
    for (std::uint32_t mask = engine.broad_phase.candidates[i]; mask; mask &= mask - 1) cost += wall_cost[std::countr_zero(mask)];
    return cost;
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
