#include "physics/ball_feed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pressdem {

namespace {

/// The balls near the region (centres within `reach` of its bounding box), against which new balls
/// are tested; the new balls join them as they are placed.
struct NearBalls {
  std::vector<Vec3> x;
  std::vector<double> r;
  bool clear(const Vec3& p, double radius) const noexcept {
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double reach = radius + r[k];
      if ((x[k] - p).squaredNorm() < reach * reach) return false;
    }
    return true;
  }
};

NearBalls near_balls(const FeedRegion& region, const ParticleStore& p, double reach) {
  Vec3 lo, hi;
  region.bounds(lo, hi);
  lo.array() -= reach;
  hi.array() += reach;
  NearBalls near;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all()) {
      near.x.push_back(x);
      near.r.push_back(p.radius[i]);
    }
  }
  return near;
}

bool clears_walls(const Vec3& x, double r, const std::vector<Wall>& walls) {
  for (const Wall& w : walls)
    if (!(w.signed_distance(x) >= r)) return false;
  return true;
}

double ball_volume(double r) noexcept { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

}  // namespace

double ball_mass(double r, double rho) noexcept { return rho * ball_volume(r); }

double feed_free_volume(const FeedRegion& region, const std::vector<Wall>& walls, int samples) {
  RandomStream random{12345};
  int clear = 0;
  Vec3 x;
  for (int k = 0; k < samples; ++k)
    if (region.sample(random, 0.0, x) && clears_walls(x, 0.0, walls)) ++clear;
  return region.volume() * clear / std::max(1, samples);
}

std::vector<NewBall> plan_feed(const FeedSettings& s, FeedState& state, const ParticleStore& particles,
                               const std::vector<Wall>& walls, double t, double interval) {
  std::vector<NewBall> out;
  if (t < s.start_time || t > s.stop_time) return out;
  double largest = s.radius;
  for (double r : particles.radius) largest = std::max(largest, r);
  NearBalls near = near_balls(s.region, particles, s.radius + largest);
  // The next ball's radius: drawn once and kept until it is placed, so that the draws do not depend
  // on how many events it waits.
  auto next_radius = [&] {
    if (state.next_radius == 0.0)
      state.next_radius = s.sizes ? 0.5 * s.sizes->draw_from([&] { return state.random.next(); }) : s.radius;
    return state.next_radius;
  };

  // How much is due: a mass (starve-fed) or a ball volume in the region (flood-fed).
  const bool starve = s.mass_rate > 0.0;
  double wanted_volume = 0.0;
  if (starve) {
    state.owed_mass += s.mass_rate * interval;
  } else {
    double held = 0.0;
    for (std::size_t k = 0; k < near.x.size(); ++k)
      if (s.region.contains(near.x[k])) held += ball_volume(near.r[k]);
    wanted_volume = s.solid_fraction * s.free_volume - held;
  }
  auto due = [&](double r) {
    return starve ? state.owed_mass >= ball_mass(r, s.density) : wanted_volume >= 0.5 * ball_volume(r);
  };

  bool short_of_room = false;
  while (due(next_radius())) {
    const double r = state.next_radius;
    bool placed = false;
    Vec3 x;
    for (int a = 0; a < s.attempts_per_ball && !placed; ++a) {
      if (!s.region.sample(state.random, r, x)) break;
      placed = clears_walls(x, r, walls) && near.clear(x, r);
    }
    if (!placed) {
      short_of_room = true;
      break;
    }
    NewBall b;
    b.position = x;
    b.velocity = s.velocity;
    b.radius = r;
    b.density = s.density;
    b.material = s.material;
    out.push_back(b);
    near.x.push_back(x);
    near.r.push_back(r);
    const double m = ball_mass(r, s.density);
    ++state.inserted;
    state.inserted_mass += m;
    state.next_radius = 0.0;
    if (starve) state.owed_mass -= m;
    else wanted_volume -= ball_volume(r);
  }
  if (short_of_room) {
    ++state.short_events;
    // A full region: what is due beyond one event's worth and the largest ball is dropped, not carried on.
    if (starve) {
      const double keep = s.mass_rate * interval + ball_mass(s.radius, s.density);
      if (state.owed_mass > keep) {
        state.unplaced_mass += state.owed_mass - keep;
        state.owed_mass = keep;
      }
    }
  }
  return out;
}

}  // namespace pressdem
