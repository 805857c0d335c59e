#pragma once
/// Worm shaft: a solid cylinder about the z axis, as a wall.
#include <algorithm>
#include <cmath>

#include "geometry/axis_distance.hpp"
#include "geometry/surface_point.hpp"

namespace pressdem {

/// Solid cylinder of `radius` about the body z axis for z in [z_min, z_max] (m), closed by flat end caps.
/// Particles live outside: the normal points away from the material; the signed distance is the exact
/// distance to the capped cylinder, negative inside it.  Features: 0 lateral surface (with the rim
/// edges), 1 cap at z_min (normal -z), 2 cap at z_max (normal +z).  The shaft is usually longer than
/// the worm (it continues through the gap to the cover); a cap inside a cover is never reached.
/// Convex: query() emits closest() when it is within reach.
struct Shaft {
  double radius = 0.015;  ///< radius (m)
  double z_min = 0.0;     ///< lower end (m)
  double z_max = 0.350;   ///< upper end (m), > z_min

  SurfacePoint closest(const Vec3& p) const noexcept { return closest(p, exact_axis_distance(p)); }
  /// The closest point of p, whose distance from the axis is r (m).
  SurfacePoint closest(const Vec3& p, double r) const noexcept {
    const double ex = r > 0.0 ? p.x() / r : 1.0, ey = r > 0.0 ? p.y() / r : 0.0;
    SurfacePoint s;
    const bool in_z = p.z() >= z_min && p.z() <= z_max;
    if (in_z && r < radius) {
      // Inside: the nearest of the lateral surface and the two caps.
      const double d_side = radius - r, d_lo = p.z() - z_min, d_hi = z_max - p.z();
      if (d_side <= d_lo && d_side <= d_hi) {
        s.point = Vec3(radius * ex, radius * ey, p.z());
        s.normal = Vec3(ex, ey, 0.0);
        s.distance = -d_side;
        s.feature = 0;
      } else if (d_lo <= d_hi) {
        s.point = Vec3(p.x(), p.y(), z_min);
        s.normal = -Vec3::UnitZ();
        s.distance = -d_lo;
        s.feature = 1;
      } else {
        s.point = Vec3(p.x(), p.y(), z_max);
        s.normal = Vec3::UnitZ();
        s.distance = -d_hi;
        s.feature = 2;
      }
      return s;
    }
    if (in_z) {
      s.point = Vec3(radius * ex, radius * ey, p.z());
      s.normal = Vec3(ex, ey, 0.0);
      s.distance = r - radius;
      s.feature = 0;
      return s;
    }
    const double zq = std::clamp(p.z(), z_min, z_max);
    const Vec3 axial = p.z() > z_max ? Vec3::UnitZ() : Vec3(-Vec3::UnitZ());
    if (r <= radius) {
      s.point = Vec3(p.x(), p.y(), zq);
      s.normal = axial;
      s.distance = std::abs(p.z() - zq);
      s.feature = p.z() > z_max ? 2 : 1;
      return s;
    }
    s.point = Vec3(radius * ex, radius * ey, zq);
    const Vec3 d = p - s.point;
    s.distance = d.norm();
    s.normal = d / s.distance;
    s.feature = 0;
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
