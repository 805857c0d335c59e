#include "physics/travel_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pressdem {

std::optional<TravelExcess> TravelGuard::after_drift(const ParticleStore& p, const std::vector<Wall>& walls, double dt,
                                                     double max_overlap_fraction, double min_radius, double speed2) {
  double wall_speed = 0.0;  // m/s, of the fastest wall surface point
  for (const Wall& w : walls)
    wall_speed = std::max(wall_speed, std::abs(w.motion.angular_velocity) * w.spin_radius() + w.motion.velocity.norm());
  const std::size_t n = p.size();
  if (n == 0) {
    approach_travel_ = wall_speed * dt;
    return std::nullopt;
  }
  const double ball_speed = std::sqrt(speed2);
  approach_travel_ = (ball_speed + std::max(ball_speed, wall_speed)) * dt;
  const double g = max_overlap_fraction;
  if (!(g < 1.0)) return std::nullopt;
  // Every ball travels at most (ball_speed + wall_speed) dt: below (1 - g) times the smallest radius,
  // none is too fast and the exact pass below is skipped (the common case).
  const double limit = 1.0 - g;
  if (!((ball_speed + wall_speed) * dt > limit * min_radius)) return std::nullopt;

  std::size_t worst = n;
  double worst_ratio = limit, worst_travel = 0.0, worst_speed = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& u = p.velocity[i];
    const double travel = (u.norm() + wall_speed) * dt;
    if (travel / p.radius[i] > worst_ratio) {
      worst = i;
      worst_ratio = travel / p.radius[i];
      worst_travel = travel;
      worst_speed = u.norm();
    }
  }
  if (worst == n) return std::nullopt;
  const Vec3& x = p.position[worst];
  char buf[480];
  std::snprintf(buf, sizeof buf,
                "particle %u at (%.6g, %.6g, %.6g) moving at %.4g m/s travels %.4g m relative to the walls in "
                "one step (walls up to %.4g m/s), %.3g of its radius %.4g m, more than 1 - "
                "guards.max_overlap_fraction = %.3g: it could pass through a thread or cover within the step",
                p.id[worst], x.x(), x.y(), x.z(), worst_speed, worst_travel, wall_speed, worst_ratio, p.radius[worst],
                limit);
  return TravelExcess{buf, 0.5 * dt * limit / worst_ratio};
}

}  // namespace pressdem
