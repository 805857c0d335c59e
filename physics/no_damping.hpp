#pragma once
/// The damping model `none` (physics/damping.hpp): the finish adds no damping force.
#include <string_view>

#include "physics/engine_state.hpp"
#include "physics/flat_lanes.hpp"

namespace pressdem {

/// A damping policy, as the finish kernel (physics/finish_loop.hpp) uses it:
/// - kName: its name in a scene (`damping.model`);
/// - kDoesWork: whether it adds damping forces (their work enters the ledger's damping term);
/// - kReadsDashpots: whether force() reads the contacts' dashpot sums of the ball (viscous); the
///   finish then clears them for the next step's contacts;
/// - active(engine): whether it acts in this step (else the finish runs as NoDamping);
/// - Model(engine): built once per block from the engine's settings;
/// - force(d, f, rate, dashpot): the damping force on the lanes of d (flat components of forces f
///   or torques, at velocities or spins `rate`; `dashpot`: the same components of the dashpot
///   sums, or nullptr), added to f where the model acts on the total force. The same operations for
///   every lane count, so that a ball rounds alike in every lane (no branches on lane values).
struct NoDamping {
  static constexpr std::string_view kName = "none";
  static constexpr bool kDoesWork = false;
  static constexpr bool kReadsDashpots = false;
  static bool active(const EngineState&) noexcept { return true; }
  explicit NoDamping(const EngineState&) noexcept {}
  template <class D>
  hn::Vec<D> force(D d, hn::Vec<D>&, hn::Vec<D>, const double*) const noexcept {
    return hn::Zero(d);
  }
};

}  // namespace pressdem
