#pragma once
/// Rigid-body motion of a wall: spin about the z axis (through the origin) and translation.
#include <cmath>

#include "core/vec3.hpp"

namespace pressdem {

/// A wall's pose frozen for one step, with the rotation's cosine and sine computed once.
struct FrozenPose {
  double cos_angle = 1.0, sin_angle = 0.0;
  Vec3 offset = Vec3::Zero();
  double angular_velocity = 0.0;
  Vec3 velocity = Vec3::Zero();

  Vec3 to_body(const Vec3& world) const noexcept {
    const Vec3 d = world - offset;
    return {cos_angle * d.x() + sin_angle * d.y(), -sin_angle * d.x() + cos_angle * d.y(), d.z()};
  }
  Vec3 direction_to_world(const Vec3& b) const noexcept {
    return {cos_angle * b.x() - sin_angle * b.y(), sin_angle * b.x() + cos_angle * b.y(), b.z()};
  }
  Vec3 point_to_world(const Vec3& body) const noexcept { return direction_to_world(body) + offset; }
  Vec3 velocity_at(const Vec3& world) const noexcept {
    const Vec3 d = world - offset;
    return Vec3{-angular_velocity * d.y(), angular_velocity * d.x(), 0.0} + velocity;
  }
};

/// Pose and velocity of a wall body relative to its rest (body) frame.
/// World point x_w = Rz(angle) * x_b + offset.
/// Positive angle and angular_velocity turn counter-clockwise seen from +z (right-hand rule about +z).
struct RigidMotion {
  double angle = 0.0;             ///< rotation about +z (rad)
  double angular_velocity = 0.0;  ///< d(angle)/dt (rad/s)
  Vec3 offset = Vec3::Zero();     ///< translation of the body origin (m)
  Vec3 velocity = Vec3::Zero();   ///< d(offset)/dt (m/s)

  /// World -> body frame.
  Vec3 to_body(const Vec3& world) const noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    const Vec3 d = world - offset;
    return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
  }
  /// Body -> world frame for a point.
  Vec3 point_to_world(const Vec3& body) const noexcept { return direction_to_world(body) + offset; }
  /// Body -> world frame for a direction (no translation).
  Vec3 direction_to_world(const Vec3& body) const noexcept {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c * body.x() - s * body.y(), s * body.x() + c * body.y(), body.z()};
  }
  /// Velocity of the wall material at world point x (m/s): omega e_z x (x - offset) + velocity.
  Vec3 velocity_at(const Vec3& world) const noexcept {
    const Vec3 d = world - offset;
    return Vec3{-angular_velocity * d.y(), angular_velocity * d.x(), 0.0} + velocity;
  }
  /// The pose of this instant with its trigonometry done.
  FrozenPose frozen() const noexcept {
    return {std::cos(angle), std::sin(angle), offset, angular_velocity, velocity};
  }
  /// Advances the pose by dt (s) at the current velocities.
  void advance(double dt) noexcept {
    angle += angular_velocity * dt;
    offset += velocity * dt;
  }
  /// Largest displacement (m) of any wall point within `radius` of the axis for a pose change.
  static double displacement_bound(const RigidMotion& from, const RigidMotion& to, double radius) noexcept {
    return std::abs(to.angle - from.angle) * radius + (to.offset - from.offset).norm();
  }
};

}  // namespace pressdem
