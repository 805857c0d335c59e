#pragma once
/// Planar step where two worm sections of different thread cross-section meet (used by Worm).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/vec3.hpp"

namespace pressdem {

/// The annular sector {r_in <= rho <= r_out, angle in [angle0, angle0 + width]} of the plane z (body
/// frame, m, rad, angles counter-clockwise about +z).  It is the part of the join plane covered by
/// the thread of one section and not by the other's: facing +1 (free side z > z) where the lower
/// section's thread is exposed, -1 where the upper one's is.  Each radial edge is shared with the
/// clip edge of a helicoid face of one of the two sections, named by its tag.
struct JoinStep {
  /// Which face edge a radial edge of the step coincides with.
  struct EdgeTag {
    int kind = -1;     ///< 0 front face, 1 back face, -1 none
    int section = -1;  ///< section index in the worm
    int clip = 0;      ///< FaceHit::kTopClip or FaceHit::kBottomClip
  };
  /// Closest point of the sector to a point.
  struct Hit {
    double d2 = 1e300;       ///< squared distance (m^2)
    Vec3 q = Vec3::Zero();   ///< the point (body frame, m)
    int edge = 0;            ///< 0 inside the angular range (arc edges included), -1 edge at angle0, +1 at angle0+width
    bool on_boundary = false;  ///< on an edge (radial or arc) rather than inside the sector
  };

  double z = 0.0;
  int facing = 1;
  double r_in = 0.0, r_out = 0.0;
  double angle0 = 0.0, width = 0.0;
  EdgeTag edge_lo, edge_hi;

  Hit closest(const Vec3& p) const noexcept {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    Hit h;
    const double r = std::hypot(p.x(), p.y());
    const double a = r > 0.0 ? std::atan2(p.y(), p.x()) : angle0;
    double off = std::fmod(a - angle0, two_pi);
    if (off < 0.0) off += two_pi;
    const double dz = p.z() - z;
    if (off <= width) {
      const double rho = std::clamp(r, r_in, r_out);
      const double ex = r > 0.0 ? p.x() / r : std::cos(angle0), ey = r > 0.0 ? p.y() / r : std::sin(angle0);
      h.q = Vec3(rho * ex, rho * ey, z);
      h.on_boundary = rho != r;
      h.d2 = (r - rho) * (r - rho) + dz * dz;
      return h;
    }
    for (int side : {-1, 1}) {
      const double ang = side < 0 ? angle0 : angle0 + width;
      const double ex = std::cos(ang), ey = std::sin(ang);
      const double rho = std::clamp(p.x() * ex + p.y() * ey, r_in, r_out);
      const Vec3 q(rho * ex, rho * ey, z);
      const double d2 = (p - q).squaredNorm();
      if (d2 < h.d2) {
        h.d2 = d2;
        h.q = q;
        h.edge = side;
      }
    }
    h.on_boundary = true;
    return h;
  }
};

}  // namespace pressdem
