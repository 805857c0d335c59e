#pragma once
/// Contacts of the balls with the walls (ARCHITECTURE.md §7): per reduction block, the balls with
/// wall candidates query their candidate walls, a batch evaluates the contact law
/// (physics/wall_batch.hpp), and the contacts are booked onto the balls, the wall histories, the
/// walls' loads and the block's sums. A loop over balls writes only that ball's force and history.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/large_page_allocator.hpp"
#include "geometry/rigid_motion.hpp"
#include "physics/block_sums.hpp"
#include "physics/wall_batch.hpp"
#include "physics/wall_load.hpp"

namespace pressdem {

struct EngineState;

/// The wall contacts' lists and scratch.
struct WallContactData {
  std::vector<FrozenPose> poses;          ///< wall poses of the current step
  LargeArray<std::uint32_t> balls;        ///< the particles with wall candidates, ascending
  std::vector<std::uint32_t> ball_start;  ///< per reduction block: its first entry in balls
  std::vector<BlockSums> sums;            ///< per reduction block
  std::vector<WallLoad> block_loads;      ///< per reduction block and wall [b * walls + w]
  std::vector<WallBatch> batches;         ///< one batch of wall contacts per thread
};

/// Fills poses with the walls' current poses.
void freeze_wall_poses(EngineState& engine);
/// balls and ball_start from the wall candidates and the blocks.
void list_wall_balls(EngineState& engine);
/// Scratch sizes, the sums' zeroes and the wall poses, before the parallel region.
void prepare_wall_contacts(EngineState& engine);
/// The contacts of the balls of block b with the walls (the calling thread's batch).
void wall_contacts_of_block(EngineState& engine, std::size_t b);
/// Wall loads, wall spring energy and the step's slip and overlap from the blocks, in block order.
void reduce_wall_contacts(EngineState& engine);

}  // namespace pressdem
