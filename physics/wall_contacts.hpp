#pragma once
/// Contacts of the balls with the walls (ARCHITECTURE.md §7): per reduction block, the balls with
/// wall candidates query their candidate walls, a batch evaluates the contact law
/// (physics/wall_batch.hpp), and the contacts are booked onto the balls, the wall histories, the
/// walls' loads and the block's sums. A loop over balls writes only that ball's force and history.
#include <cstddef>

namespace pressdem {

struct EngineState;

/// Fills poses with the walls' current poses.
void freeze_wall_poses(EngineState& engine);
/// wall_balls and wall_ball_start from the wall candidates and the blocks.
void list_wall_balls(EngineState& engine);
/// Scratch sizes, the sums' zeroes and the wall poses, before the parallel region.
void prepare_wall_contacts(EngineState& engine);
/// The contacts of the balls of block b with the walls (the calling thread's batch).
void wall_contacts_of_block(EngineState& engine, std::size_t b);
/// Wall loads, wall spring energy and the step's slip and overlap from the blocks, in block order.
void reduce_wall_contacts(EngineState& engine);

}  // namespace pressdem
