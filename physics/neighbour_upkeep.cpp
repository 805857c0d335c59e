#include "physics/neighbour_upkeep.hpp"

#include <algorithm>
#include <cmath>

#include "physics/engine_state.hpp"
#include "physics/pair_records.hpp"
#include "physics/wall_contacts.hpp"
#include "physics/work_split.hpp"

namespace pressdem {

void maintain_neighbours(EngineState& engine) {
  double wall_moved = 0.0;
  for (std::size_t k = 0; k < engine.walls.size(); ++k)
    wall_moved = std::max(wall_moved, RigidMotion::displacement_bound(engine.wall_pose_at_build[k],
                                                                      engine.walls[k].motion, engine.walls[k].spin_radius()));
  const int every = engine.config.resort_every_steps;
  const bool resort = every > 0 && engine.step > 0 && engine.step % every == 0;
  if (!engine.neighbours.moved_too_far(engine.largest_move2, wall_moved) && !resort) return;
  double ball_moved = std::sqrt(engine.largest_move2);
  if (resort) {
    engine.particles.permute(engine.neighbours.cell_order(engine.particles));
    ball_moved = INFINITY;  // the clearances belong to the old storage order
  }
  engine.neighbours.build(engine.particles);
  after_list_build(engine, ball_moved, resort);
}

void after_list_build(EngineState& engine, double ball_moved, bool split) {
  freeze_wall_poses(engine);
  engine.broad_phase.update(engine.particles, engine.walls, engine.wall_contacts.poses, engine.wall_pose_at_build,
                            engine.neighbours.skin(), ball_moved);
  if (split) split_work(engine);
  list_wall_balls(engine);
  index_cross_region_records(engine);
  engine.wall_pose_at_build.clear();
  for (const Wall& w : engine.walls) engine.wall_pose_at_build.push_back(w.motion);
}

}  // namespace pressdem
