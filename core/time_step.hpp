#pragma once
/// Critical time step of the explicit integrator for linear spring contacts between solid spheres.
#include <algorithm>
#include <cmath>

namespace pressdem {

/// Which contact kinds the scene can produce.
struct ContactModes {
  bool particle_particle = true;
  bool particle_wall = true;
};

/// dt_crit = 2 / omega_max for central differences, omega^2 = k / m_eff over the stiffest mode:
/// ball-ball normal m_eff = m/2; ball-ball shear with rotation m_eff = m/7 (1/m_eff = 2/m + 2 r^2/I,
/// I = 2/5 m r^2); ball-wall normal m; ball-wall shear with rotation m/3.5. With a viscous damping
/// ratio z the limit shrinks to 2/omega (sqrt(1 + z^2) - z). min_mass in kg, stiffness in N/m.
inline double critical_time_step(double min_mass, double kn, double ks, ContactModes modes,
                                 double viscous_ratio = 0.0) {
  double omega2 = 0.0;
  if (modes.particle_particle) omega2 = std::max({omega2, 2.0 * kn / min_mass, 7.0 * ks / min_mass});
  if (modes.particle_wall) omega2 = std::max({omega2, kn / min_mass, 3.5 * ks / min_mass});
  if (omega2 <= 0.0) return INFINITY;
  const double z = viscous_ratio;
  return 2.0 / std::sqrt(omega2) * (std::sqrt(1.0 + z * z) - z);
}

}  // namespace pressdem
