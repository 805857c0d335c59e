#pragma once
/// The damping model of a step, as the integrator's finish applies it (ARCHITECTURE.md §4): none,
/// local (F_d = -alpha |F| sign(v) per component, on forces and torques) or viscous (the contacts'
/// dashpot forces, summed per ball by the wall and pair contacts). Its work enters the ledger's
/// damping term (physics/ledger_terms.hpp).
#include "physics/engine_state.hpp"

namespace pressdem {

enum class Damping { none, local, viscous };

/// The model of this step: local with a positive coefficient, viscous when the dashpot sums exist
/// (kick_drift_and_measure() sizes them), else none.
inline Damping damping_model(const EngineState& engine) noexcept {
  if (engine.config.damping == DampingModel::local && engine.config.local_damping > 0.0) return Damping::local;
  if (!engine.dashpot_force.empty()) return Damping::viscous;
  return Damping::none;
}

/// Local damping's term -magnitude sign(rate) (magnitude >= 0) as two selects instead of an integer
/// sign, which g++ vectorises with fewer instructions: -magnitude for rate > 0, +magnitude for
/// rate < 0, 0 at rest.
inline double opposing(double magnitude, double rate) { return rate > 0.0 ? -magnitude : (rate < 0.0 ? magnitude : 0.0); }

}  // namespace pressdem
