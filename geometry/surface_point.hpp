#pragma once
/// The answer of a wall to "where is your surface nearest to this point?".
#include "core/vec3.hpp"

namespace pressdem {

/// A local closest point of a wall surface to a query point, in world coordinates.
struct SurfacePoint {
  Vec3 point = Vec3::Zero();   ///< closest point on the surface (m)
  Vec3 normal = Vec3::UnitZ(); ///< unit normal at `point`, pointing from the wall into the free side
  double distance = 0.0;       ///< signed distance of the query point (m): > 0 on the free side
  int feature = 0;             ///< which face of the wall (0..7), keys the tangential contact history
  /// A worm's front face (feature 0): the angle (rad, >= 0) back along the face from the worm's end
  /// to the point, across sections (Worm::thread_angle_from_end of the point); 0 elsewhere.
  double turn_angle = 0.0;
};

}  // namespace pressdem
