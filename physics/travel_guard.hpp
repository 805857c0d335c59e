#pragma once
/// The travel guard: stops a run before a ball can pass through a wall within one step.
///
/// A wall contact pushes a ball out along the normal of the surface point nearest its centre, so it
/// pushes the ball back only while the centre is on the side it came from: once the overlap exceeds
/// the radius the centre has crossed the surface (through a zero-thickness helicoid or cover, or into
/// a thread's material) and the contact pushes it on through. The overlap guard stops a run at an
/// overlap of g R (g = guards.max_overlap_fraction, R the ball's radius), checked after every step;
/// an overlap grows in one step by at most the ball's travel relative to the wall. So while every
/// ball travels less than (1 - g) R relative to every wall in a step, the overlap guard stops any
/// approach before a centre can cross a wall, and a ball cannot jump over a wall either. The guard
/// checks this every step right after the drift, before any contact force acts on the new
/// positions, with the step's own drift velocity v + dt/2 F/m (the velocities the drift leaves),
/// plus the fastest wall surface's displacement (|omega| spin radius + |velocity|) dt. The drift
/// itself reduces the largest drift speed, so the common case costs no pass of its own. With g >= 1
/// the overlap guard itself lets a centre cross, and the travel guard is off.
#include <optional>
#include <string>
#include <vector>

#include "core/particle_store.hpp"
#include "geometry/wall.hpp"

namespace pressdem {

/// A travel too long for the step: what the guard reports and the step that would resolve it.
struct TravelExcess {
  std::string what;     ///< names the ball, its position, speed and travel, and the limit
  double suggested_dt;  ///< s: the step at which the ball travels half its limit
};

class TravelGuard {
 public:
  /// Checks the step of length dt (s) whose drift just moved the balls with their current velocities;
  /// speed2: the largest squared of those speeds (m^2/s^2, reduced by the drift); min_radius: the
  /// smallest ball radius (m). Remembers approach_travel(). Returns the excess of the ball that
  /// travels farthest beyond its limit, if any.
  std::optional<TravelExcess> after_drift(const ParticleStore& particles, const std::vector<Wall>& walls, double dt,
                                          double max_overlap_fraction, double min_radius, double speed2);

  /// Largest distance (m) by which two contact partners (two balls, or a ball and a wall) can
  /// approach each other in the step last checked: (v_max + max(v_max, wall speed)) dt.
  double approach_travel() const noexcept { return approach_travel_; }

 private:
  double approach_travel_ = 0.0;
};

}  // namespace pressdem
