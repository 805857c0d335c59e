#pragma once
/// Energy bookkeeping of a run, all in joules, updated every step.
#include <algorithm>
#include <cmath>

namespace pressdem {

/// Kinetic energies are time-centred, 1/2 m v(n-1/2).v(n+1/2) = 1/2 m (v_n^2 - dt^2/4 a_n^2): the
/// quantity the central-difference scheme conserves exactly for a linear spring, so the residual
/// measures real modelling error (contact onset, friction cap, rotation of the tangential spring)
/// rather than the integrator's O(dt^2) wobble. Work terms are trapezoidal in time.
struct EnergyLedger {
  double kinetic_translation = 0.0;  ///< J, time-centred
  double kinetic_rotation = 0.0;     ///< J, time-centred
  double spring = 0.0;               ///< elastic energy stored in all contact springs now (J)
  double gravity_work = 0.0;         ///< work done by gravity since the start (J)
  double wall_work = 0.0;            ///< work done by all walls on the particles since the start (J)
  double slip = 0.0;                 ///< frictional (Coulomb slip) dissipation since the start (J)
  double damping = 0.0;              ///< local or viscous damping dissipation since the start (J)
  double initial_mechanical = 0.0;   ///< kinetic + spring energy at the start (J)
  double scale = 0.0;                ///< largest energy magnitude seen so far (J), the residual's yardstick

  double kinetic() const noexcept { return kinetic_translation + kinetic_rotation; }
  double mechanical() const noexcept { return kinetic() + spring; }
  /// Energy created from nothing (J): 0 for exact bookkeeping.
  double residual() const noexcept {
    return mechanical() - initial_mechanical + slip + damping - gravity_work - wall_work;
  }
  /// Residual relative to the energy scale (-).
  double relative_residual() const noexcept { return scale > 0.0 ? std::abs(residual()) / scale : 0.0; }
  void update_scale() noexcept {
    scale = std::max({scale, std::abs(mechanical()), std::abs(initial_mechanical), std::abs(gravity_work),
                      std::abs(wall_work), slip + damping});
  }
};

}  // namespace pressdem
