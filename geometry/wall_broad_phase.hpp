#pragma once
/// The walls' broad phase: at each neighbour-list build, which walls may touch each ball before the
/// next build (ARCHITECTURE.md §7).
#include <cstdint>
#include <vector>

#include "core/large_page_allocator.hpp"
#include "core/particle_store.hpp"
#include "geometry/rigid_motion.hpp"
#include "geometry/wall.hpp"

namespace pressdem {

/// Most walls a simulation takes: the wall candidates of a ball are one bit per wall in a std::uint32_t.
inline constexpr std::size_t kMaxWalls = 32;

/// Wall candidates of every ball, with the clearances that let the next build skip far walls.
struct WallBroadPhase {
  LargeArray<std::uint32_t> candidates;  ///< per particle: bit w set: wall w may touch the particle
  /// Per particle and wall [i * walls + w]: a lower bound of (signed distance - radius) at the last
  /// list build (m), rounded down. A wall that was far away needs no exact query at the next build
  /// while the bound minus the ball's and the wall's motion since then still exceeds half the skin.
  LargeArray<float> clearance;

  /// Recomputes the candidates at a list build with skin `skin` (m). poses: the walls' current
  /// poses; pose_at_build: their motions at the previous build (empty at the first); ball_moved:
  /// the largest ball displacement since then (m), infinite when the particles were re-ordered or
  /// no previous build exists. A ball left without candidates has its wall histories cleared.
  void update(ParticleStore& particles, const std::vector<Wall>& walls, const std::vector<FrozenPose>& poses,
              const std::vector<RigidMotion>& pose_at_build, double skin, double ball_moved);
};

}  // namespace pressdem
