#pragma once
/// The damping model `viscous` (physics/damping.hpp): dashpots with a critical damping ratio on
/// the normal and (while sticking) the tangential direction of each contact, the `Viscous` form of
/// the contact law's spring_forces. The contact loops add the dashpot forces to the balls' forces
/// and sum them per ball (EngineState::dashpot_force, dashpot_torque), so the finish only takes
/// their work.
#include <string_view>

#include "physics/engine_state.hpp"
#include "physics/flat_lanes.hpp"

namespace pressdem {

struct ViscousDamping {
  static constexpr std::string_view kName = "viscous";
  static constexpr bool kDoesWork = true;
  static constexpr bool kReadsDashpots = true;
  /// The dashpot sums exist (kick_drift_and_measure() sizes them when a viscous ratio is positive).
  static bool active(const EngineState& engine) noexcept { return !engine.dashpot_force.empty(); }
  explicit ViscousDamping(const EngineState&) noexcept {}

  /// The dashpot sums as they are; f holds them already.
  template <class D>
  hn::Vec<D> force(D d, hn::Vec<D>&, hn::Vec<D>, const double* dashpot) const noexcept {
    return hn::LoadU(d, dashpot);
  }
};

}  // namespace pressdem
