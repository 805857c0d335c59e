#pragma once
/// The feed of a continuous press: new balls placed in a region between steps, clear of the walls
/// and of every ball, either at a set mass rate (starve-fed) or so as to keep the region at a set
/// solid fraction (flood-fed). Its random stream is part of the run state, so a continued run
/// places the same balls.
#include <cstdint>
#include <optional>
#include <vector>

#include "core/particle_store.hpp"
#include "core/random_stream.hpp"
#include "geometry/wall.hpp"
#include "physics/ball_changes.hpp"
#include "physics/feed_region.hpp"
#include "physics/size_distribution.hpp"

namespace pressdem {

struct FeedSettings {
  FeedRegion region;
  double radius = 0.0035;          ///< m: of every ball, or the largest of `sizes`
  std::optional<DiameterSampler> sizes;  ///< a size distribution (its draws from FeedState::random), or none
  double density = 1000.0;         ///< kg/m^3
  std::uint32_t material = 0;      ///< of the new balls (physics/material_table.hpp)
  Vec3 velocity = Vec3::Zero();    ///< initial velocity of the new balls (m/s)
  double mass_rate = 0.0;          ///< starve-fed: kg/s (> 0), else 0
  double solid_fraction = 0.0;     ///< flood-fed: ball volume / free_volume to keep (-), else 0
  double free_volume = 0.0;        ///< the region's volume clear of the walls (m^3), flood-fed
  double start_time = 0.0;         ///< s: nothing is fed before
  double stop_time = 1e300;        ///< s: nothing is fed after
  int attempts_per_ball = 50;      ///< random positions tried per ball before the feed gives up for the event
  std::uint64_t seed = 1;          ///< starts the random stream (FeedState::random)
};

/// What a feed carries from event to event (part of the run state).
struct FeedState {
  RandomStream random;
  double owed_mass = 0.0;          ///< starve-fed: mass due but not yet placed (kg), at most one event's due plus a ball
  std::uint64_t inserted = 0;      ///< balls placed so far
  double inserted_mass = 0.0;      ///< kg
  double unplaced_mass = 0.0;      ///< starve-fed: mass that was due but found no room and was dropped (kg)
  std::uint64_t short_events = 0;  ///< events that placed less than was due (the region was full)
  double next_radius = 0.0;        ///< the radius drawn for the next ball, not yet placed (m); 0: none
};

/// The balls to insert at an event `interval` seconds after the previous one (t: the time now):
/// starve-fed, the mass due since then; flood-fed, until the ball volume with centres in the region
/// reaches solid_fraction * free_volume. Each ball lies inside the region, clear of every wall at
/// its current pose and of every ball (no overlap). Updates `state` (random stream, counts).
std::vector<NewBall> plan_feed(const FeedSettings& settings, FeedState& state, const ParticleStore& particles,
                               const std::vector<Wall>& walls, double t, double interval);

/// The region's volume clear of the walls at their current pose (m^3), by Monte Carlo with
/// `samples` points of a fixed stream.
double feed_free_volume(const FeedRegion& region, const std::vector<Wall>& walls, int samples = 40000);

/// Mass of one ball of radius r (m) and density rho (kg/m^3) (kg).
double ball_mass(double r, double rho) noexcept;

}  // namespace pressdem
