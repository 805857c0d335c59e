#pragma once
/// Linear spring contact with Coulomb friction and an optional viscous dashpot.
#include <algorithm>
#include <cmath>

#include "core/vec3.hpp"

namespace pressdem {

/// Geometry and motion of one contact, seen from the particle that receives `force`.
struct ContactKinematics {
  Vec3 normal;               ///< unit, from the other body towards this particle
  double overlap;            ///< > 0 when touching (m)
  Vec3 relative_velocity;    ///< of this particle's contact point relative to the other body's (m/s)
  double effective_mass;     ///< m_i m_j / (m_i + m_j), or m_i against a wall (kg)
};

/// What one contact does in one step.
struct ContactResult {
  Vec3 force = Vec3::Zero();     ///< on this particle (N); the other body gets -force
  double normal_force = 0.0;     ///< compressive normal force (N), >= 0 unless pulling is allowed
  double slip_energy = 0.0;      ///< Coulomb slip work of this step (J), the frictional heat; it is the
                                 ///< trapezoidal work of the step minus the stored-energy change, > 0 except
                                 ///< for reversals larger than twice the elastic limit within one step
  Vec3 dashpot_force = Vec3::Zero();  ///< the dashpot part of `force` (N); the simulation books its work
  double stored_energy = 0.0;    ///< elastic energy in the normal and tangential springs (J)
  bool sliding = false;          ///< the Coulomb cap was active
};

/// Linear normal spring Fn = kn * overlap, incremental tangential spring Fs += -ks * dus capped at
/// mu * Fn, optional viscous dashpot with damping ratio `viscous_ratio` on normal and shear.
/// Stateless apart from the tangential displacement history passed by reference.
struct LinearContactLaw {
  double kn = 2000.0;             ///< normal stiffness (N/m)
  double ks = 2000.0;             ///< shear stiffness (N/m)
  double friction = 0.1;          ///< Coulomb coefficient mu (-)
  double viscous_ratio = 0.0;     ///< critical damping ratio of the dashpots (-), 0 = off
  bool allow_pulling = false;     ///< let the normal dashpot make the normal force tensile

  /// shear: tangential spring displacement of this particle relative to the other body (m),
  /// updated in place: rotated into the current tangent plane (magnitude kept), advanced by
  /// v_t dt, and capped so that |ks shear| <= mu Fn.
  ContactResult evaluate(const ContactKinematics& c, Vec3& shear, double dt) const noexcept {
    ContactResult r;
    const Vec3& n = c.normal;
    const double vn = c.relative_velocity.dot(n);
    const Vec3 vt = c.relative_velocity - vn * n;

    const double spring_n = kn * c.overlap;
    double fn = spring_n;
    double cn = 0.0, ct = 0.0;
    if (viscous_ratio > 0.0) {
      cn = 2.0 * viscous_ratio * std::sqrt(c.effective_mass * kn);
      ct = 2.0 * viscous_ratio * std::sqrt(c.effective_mass * ks);
      fn -= cn * vn;
    }
    if (!allow_pulling) fn = std::max(fn, 0.0);
    Vec3 dashpot = viscous_ratio > 0.0 ? Vec3((fn - spring_n) * n) : Vec3::Zero();

    // Rotate the history into the current tangent plane, keeping its length (objectivity).
    const double old_len2 = shear.squaredNorm();
    if (old_len2 > 0.0) {
      shear -= shear.dot(n) * n;
      const double new_len2 = shear.squaredNorm();
      if (new_len2 > 0.0) shear *= std::sqrt(old_len2 / new_len2);
    }
    const Vec3 rotated = shear;
    const Vec3 increment = vt * dt;
    shear += increment;
    Vec3 fs = -ks * shear;
    const double fs_len2 = fs.squaredNorm();
    const double cap = friction * std::abs(fn);
    Vec3 ft;
    if (fs_len2 > cap * cap) {
      fs *= cap / std::sqrt(fs_len2);
      shear = -fs / ks;
      // Work put in by the relative motion (trapezoidal force, as the integrator sees it) minus
      // the change of stored energy: exactly what the spring did not store.
      r.slip_energy = 0.5 * ks * (rotated + shear).dot(increment) -
                      0.5 * ks * (shear.squaredNorm() - rotated.squaredNorm());
      ft = fs;
      r.sliding = true;
    } else {
      ft = fs - ct * vt;
      dashpot -= ct * vt;
    }
    r.dashpot_force = dashpot;
    r.normal_force = fn;
    r.force = fn * n + ft;
    r.stored_energy = 0.5 * kn * c.overlap * c.overlap + fs.squaredNorm() / (2.0 * ks);
    return r;
  }
};

}  // namespace pressdem
