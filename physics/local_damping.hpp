#pragma once
/// The damping model `local` (physics/damping.hpp): Cundall's non-viscous damping, per component
/// F_d = -alpha |F| sign(v) on the total unbalanced force (gravity and records included) and
/// likewise on the torque with the spin; a freely falling ball accelerates at (1 - alpha) g.
/// alpha: the scene's `damping.coefficient` (SimulationConfig::local_damping).
#include <string_view>

#include "physics/engine_state.hpp"
#include "physics/flat_lanes.hpp"

namespace pressdem {

struct LocalDamping {
  static constexpr std::string_view kName = "local";
  static constexpr bool kDoesWork = true;
  static constexpr bool kReadsDashpots = false;
  static bool active(const EngineState& engine) noexcept { return engine.config.local_damping > 0.0; }
  explicit LocalDamping(const EngineState& engine) noexcept : alpha(engine.config.local_damping) {}

  /// -alpha |f| for rate > 0, +alpha |f| for rate < 0, 0 otherwise (also for a NaN rate), added to f.
  template <class D>
  hn::Vec<D> force(D d, hn::Vec<D>& f, hn::Vec<D> rate, const double*) const noexcept {
    const hn::Vec<D> zero = hn::Zero(d), magnitude = hn::Mul(hn::Set(d, alpha), hn::Abs(f));
    const hn::Vec<D> damping =
        hn::IfThenElse(hn::Gt(rate, zero), hn::Sub(zero, magnitude), hn::IfThenElseZero(hn::Lt(rate, zero), magnitude));
    f = hn::Add(f, damping);
    return damping;
  }

  double alpha;  ///< (-), 0 <= alpha < 1
};

}  // namespace pressdem
