#pragma once
/// Balls inserted into and removed from a running scene, between steps (ARCHITECTURE.md §2).
/// Ids are never reused. A removed ball's pair and wall histories go with it; the others keep
/// theirs (carried by ids through an immediate list build). An inserted ball starts with no history,
/// with the force of free flight (m g) for the next step's first half kick, and is appended to the
/// last pair region (the next re-sort balances the regions anew); a removal cuts new regions. The
/// energy ledger books the kinetic and gravity energy that arrive or leave with the balls (a removed
/// ball's contact springs leave its residual as the energy they held).
#include <cstdint>
#include <span>
#include <vector>

#include "core/vec3.hpp"

namespace pressdem {

struct EngineState;

/// One ball to insert: solid sphere of radius (m) and density (kg/m^3).
struct NewBall {
  Vec3 position = Vec3::Zero();  ///< m
  Vec3 velocity = Vec3::Zero();  ///< m/s
  Vec3 omega = Vec3::Zero();     ///< rad/s
  double radius = 0.0;           ///< m
  double density = 0.0;          ///< kg/m^3
  std::uint32_t material = 0;    ///< its material (physics/material_table.hpp), 0 in a scene of one material
};

/// Appends the balls (their insertion_time is the engine's time; the store holds insertion_time
/// from the first insertion on) and returns their new ids, in order. Throws std::invalid_argument
/// for a radius or density that is not positive and finite, or a position or velocity not finite.
std::vector<std::uint32_t> insert_balls(EngineState& engine, std::span<const NewBall> balls);
/// Renews what the set of balls bounds: the smallest radius and the critical step (also after a
/// restore, whose balls may differ from the scene's).
void renew_ball_bounds(EngineState& engine);
/// Removes the balls of these ids. Throws std::invalid_argument for an id that is not present
/// (or named twice).
void remove_balls(EngineState& engine, std::span<const std::uint32_t> ids);
/// remove_balls(leaving) then insert_balls(arriving) with one list rebuild for both (a continuous
/// press's event); the pair regions are cut anew when balls left. Returns the new balls' ids.
std::vector<std::uint32_t> replace_balls(EngineState& engine, std::span<const std::uint32_t> leaving,
                                         std::span<const NewBall> arriving);

}  // namespace pressdem
