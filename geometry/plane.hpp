#pragma once
/// Infinite plane wall, one-sided: particles live on the side its normal points to.
#include "geometry/surface_point.hpp"

namespace pressdem {

/// Plane through `origin` with unit `normal` pointing into the free side (body frame, m).
struct Plane {
  Vec3 origin = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();

  double signed_distance(const Vec3& p) const noexcept { return (p - origin).dot(normal); }
  SurfacePoint closest(const Vec3& p) const noexcept {
    const double d = signed_distance(p);
    return {p - d * normal, normal, d, 0};
  }
  template <class Emit>
  void query(const Vec3& p, double reach, Emit&& emit) const {
    const SurfacePoint s = closest(p);
    if (s.distance < reach) emit(s);
  }
};

}  // namespace pressdem
