#pragma once
/// The energy error of a contact's onset or release, which the energy-residual guard allows for.
///
/// Velocity Verlet conserves the ledger's time-centred energy exactly while a linear spring stays
/// in contact. Within the step in which a normal contact of stiffness kn begins or ends, the force
/// switches on or off at a step's end rather than at the instant of touch, and that energy jumps by
/// 1/2 kn d0 d1, d0 and d1 the overlaps before and after the step (of opposite signs; derived for a
/// ball on a spring from the scheme's update). With |d1 - d0| <= a, the distance the two partners
/// approach each other in the step, |d0 d1| <= a^2 / 4. The error is O((omega dt)^2) of the impact's
/// energy, so a fast first touch of a resting ball (energy scale near zero) would otherwise trip the
/// guard on an error of the step size, not of the dynamics.

namespace pressdem {

/// Most energy (J) one contact's onset or release can add to the ledger's residual in one step: kn in
/// N/m, approach in m (TravelGuard::approach_travel()).
inline double contact_onset_error_bound(double kn, double approach) noexcept { return 0.125 * kn * approach * approach; }

}  // namespace pressdem
