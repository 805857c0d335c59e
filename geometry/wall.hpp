#pragma once
/// A wall of the scene: one analytic shape in its body frame plus its rigid motion.
#include <string>
#include <utility>
#include <variant>

#include "geometry/annular_disc.hpp"
#include "geometry/casing.hpp"
#include "geometry/plane.hpp"
#include "geometry/rigid_motion.hpp"
#include "geometry/shaft.hpp"
#include "geometry/worm.hpp"

namespace pressdem {

/// The closed set of wall kinds; a scene pays only for the kinds it holds (dispatch per wall).
using WallShape = std::variant<Plane, Casing, Shaft, AnnularDisc, Worm>;

struct Wall {
  std::string name;
  WallShape shape;
  RigidMotion motion;

  /// Emits every local closest surface point (world frame) closer than reach (m) to world point p,
  /// the wall standing at `pose` (its motion frozen for the step).
  template <class Emit>
  void query(const FrozenPose& pose, const Vec3& p, double reach, Emit&& emit) const {
    const Vec3 body = pose.to_body(p);
    std::visit(
        [&](const auto& s) {
          s.query(body, reach, [&](const SurfacePoint& b) {
            emit(SurfacePoint{pose.point_to_world(b.point), pose.direction_to_world(b.normal), b.distance, b.feature,
                            b.turn_angle});
          });
        },
        shape);
  }
  template <class Emit>
  void query(const Vec3& p, double reach, Emit&& emit) const {
    query(motion.frozen(), p, reach, std::forward<Emit>(emit));
  }
  /// Signed distance (m) of world point p for the wall at `pose`, > 0 on the free side.
  double signed_distance(const FrozenPose& pose, const Vec3& p) const {
    const Vec3 body = pose.to_body(p);
    return std::visit([&](const auto& s) { return s.signed_distance(body); }, shape);
  }
  /// How far (m) a spin of 1 rad can move the surface: the worm's tip radius; 0 for the casing,
  /// shaft and covers (surfaces of revolution about the spin axis) and for planes (which
  /// translate but do not spin).
  double spin_radius() const {
    if (const Worm* worm = std::get_if<Worm>(&shape)) return worm->max_radius();
    return 0.0;
  }
  /// Signed distance (m) of world point p, > 0 on the free side.
  double signed_distance(const Vec3& p) const { return signed_distance(motion.frozen(), p); }
};

}  // namespace pressdem
