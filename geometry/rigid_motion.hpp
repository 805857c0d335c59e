#pragma once
/// Rigid-body motion of a wall: spin about the z axis (through the origin) and translation along z.
#include <cmath>

#include "core/vec3.hpp"

namespace pressdem {

/// Pose and velocity of a wall body relative to its rest (body) frame.
/// World point x_w = Rz(angle) * x_b + axial_offset * e_z.
/// Positive angle and angular_velocity turn counter-clockwise seen from +z (right-hand rule about +z).
struct RigidMotion {
  double angle = 0.0;             ///< rotation about +z (rad)
  double angular_velocity = 0.0;  ///< d(angle)/dt (rad/s)
  double axial_offset = 0.0;      ///< translation along +z (m)
  double axial_velocity = 0.0;    ///< d(axial_offset)/dt (m/s)

  /// World -> body frame.
  Vec3 to_body(const Vec3& world) const noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    const double z = world.z() - axial_offset;
    return {c * world.x() + s * world.y(), -s * world.x() + c * world.y(), z};
  }
  /// Body -> world frame for a point.
  Vec3 point_to_world(const Vec3& body) const noexcept {
    const Vec3 d = direction_to_world(body);
    return {d.x(), d.y(), d.z() + axial_offset};
  }
  /// Body -> world frame for a direction (no translation).
  Vec3 direction_to_world(const Vec3& body) const noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * body.x() - s * body.y(), s * body.x() + c * body.y(), body.z()};
  }
  /// Velocity of the wall material at world point x (m/s): omega e_z x x + v_axial e_z.
  Vec3 velocity_at(const Vec3& world) const noexcept {
    return {-angular_velocity * world.y(), angular_velocity * world.x(), axial_velocity};
  }
  /// Advances the pose by dt (s) at the current velocities.
  void advance(double dt) noexcept {
    angle += angular_velocity * dt;
    axial_offset += axial_velocity * dt;
  }
};

}  // namespace pressdem
