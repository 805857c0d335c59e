#pragma once
/// Flat annulus perpendicular to the z axis (closing cover, inlet cover), one-sided, as a wall.
#include <algorithm>
#include <cmath>

#include "geometry/axis_distance.hpp"
#include "geometry/surface_point.hpp"

namespace pressdem {

/// The annulus r_in <= r <= r_out of the plane z = z_c (body frame, m).  One-sided: the free side is
/// z > z_c for facing = +1 and z < z_c for facing = -1.  A point whose projection lies on the annulus
/// has signed distance facing * (z - z_c) (negative behind the disc) and normal facing * e_z.  Outside
/// the annulus the closest point is on the nearer edge circle, the distance |p - q| is positive and
/// the normal is (p - q) / |p - q|.  One feature (0).  Convex: query() emits closest() within reach.
struct AnnularDisc {
  double z_c = 0.350;    ///< plane height (m)
  double r_in = 0.015;   ///< inner radius (m), >= 0
  double r_out = 0.030;  ///< outer radius (m), > r_in
  int facing = -1;       ///< +1: free side z > z_c; -1: free side z < z_c

  SurfacePoint closest(const Vec3& p) const noexcept { return closest(p, exact_axis_distance(p)); }
  /// The closest point of p, whose distance from the axis is r (m).
  SurfacePoint closest(const Vec3& p, double r) const noexcept {
    const double ex = r > 0.0 ? p.x() / r : 1.0, ey = r > 0.0 ? p.y() / r : 0.0;
    const double rho = std::clamp(r, r_in, r_out);
    const Vec3 n = facing * Vec3::UnitZ();
    SurfacePoint s;
    s.point = Vec3(rho * ex, rho * ey, z_c);
    s.feature = 0;
    if (rho == r) {
      s.distance = facing * (p.z() - z_c);
      s.normal = n;
      return s;
    }
    const Vec3 d = p - s.point;
    s.distance = d.norm();
    s.normal = s.distance > 0.0 ? Vec3(d / s.distance) : n;
    return s;
  }
  double signed_distance(const Vec3& p) const noexcept { return closest(p).distance; }
  template <class Emit>
  void query(const Vec3& p, double reach, Emit&& emit) const {
    const SurfacePoint s = closest(p, axis_distance(p));
    if (s.distance < reach) emit(static_cast<const SurfacePoint&>(s));
  }
  /// Largest distance of the surface from the axis (m).
  double max_radius() const noexcept { return r_out; }
};

}  // namespace pressdem
