#pragma once
/// Cylindrical casing (press cage): the inside of a cylinder about the z axis, as a wall.
#include <algorithm>
#include <cmath>

#include "geometry/axis_distance.hpp"
#include "geometry/surface_point.hpp"

namespace pressdem {

/// Inside of the cylinder of `radius` about the body z axis for z in [z_min, z_max] (m).
/// Particles live inside (r < radius): the normal of the lateral surface points toward the axis and
/// the signed distance is radius - r there (negative in the material, r > radius).  The surface ends
/// at z_min and z_max: beyond them the closest point is on the end rim circle and the distance is
/// positive (no material there), so a ball past an end touches at most the rim edge.
/// One feature (0).  Convex from the inside: query() emits closest() when it is within reach.
struct Casing {
  double radius = 0.030;  ///< inner radius (m)
  double z_min = 0.0;     ///< lower end (m)
  double z_max = 0.300;   ///< upper end (m), > z_min

  SurfacePoint closest(const Vec3& p) const noexcept { return closest(p, exact_axis_distance(p)); }
  /// The closest point of p, whose distance from the axis is r (m).
  SurfacePoint closest(const Vec3& p, double r) const noexcept {
    const double ex = r > 0.0 ? p.x() / r : 1.0, ey = r > 0.0 ? p.y() / r : 0.0;
    const double zq = std::clamp(p.z(), z_min, z_max);
    SurfacePoint s;
    s.point = Vec3(radius * ex, radius * ey, zq);
    s.feature = 0;
    if (zq == p.z()) {
      s.distance = radius - r;
      s.normal = Vec3(-ex, -ey, 0.0);
      return s;
    }
    const Vec3 d = p - s.point;
    s.distance = d.norm();
    s.normal = s.distance > 0.0 ? Vec3(d / s.distance) : Vec3(-ex, -ey, 0.0);
    return s;
  }
  double signed_distance(const Vec3& p) const noexcept { return closest(p).distance; }
  template <class Emit>
  void query(const Vec3& p, double reach, Emit&& emit) const {
    const SurfacePoint s = closest(p, axis_distance(p));
    if (s.distance < reach) emit(static_cast<const SurfacePoint&>(s));
  }
  /// Largest distance of the surface from the axis (m).
  double max_radius() const noexcept { return radius; }
};

}  // namespace pressdem
