#pragma once
/// The hysteretic linear contact law (`material.contact_law: hysteretic_linear`): an elasto-plastic
/// normal spring after Walton and Braun (1986) and Luding (2008), "Cohesive, frictional powders:
/// contact models for tension", Granular Matter 10, 235-246 (its non-cohesive branch), with the
/// linear law's tangential spring, Coulomb cap and dashpots. Its largest overlap is the contact's
/// extra history (ARCHITECTURE.md §2).
#include <cmath>
#include <string_view>

#include "physics/contact_law.hpp"

namespace pressdem {

/// Normal force, with delta the overlap and delta_max the largest overlap of the contact so far:
/// f = k1 delta on virgin loading (delta >= delta_max), f = k2 (delta - delta0) >= 0 on unloading and
/// reloading, with k1 = kn, k2 = unloading_stiffness > k1 and the plastic overlap
/// delta0 = (1 - k1/k2) delta_max, the overlap at which the unloaded contact carries no force.
///
/// Energy: the spring stores f^2 / (2 k2) = 1/2 k2 (delta - delta0)^2 (0 while f = 0); virgin loading
/// from delta_max to delta dissipates 1/2 k1 (1 - k1/k2) (delta^2 - delta_max^2), so a loading and
/// unloading cycle dissipates the loop's area 1/2 k1 (1 - k1/k2) delta_max^2 (ContactLane::dissipated,
/// booked with the damping). The tangential spring is the linear law's (ks, mu); with Viscous the
/// dashpots are the linear law's, on kn. The critical step reads k2, the stiffer branch
/// (loaded_stiffness()). A ball dropped on a plane rebounds with e = sqrt(k1 / k2) (Luding 2008).
///
/// With a plastic overlap limit phi_f > 0 (plastic_overlap_limit), k2 is Luding's k2(delta_max):
/// k1 + (k2^ - k1) delta_max / delta_max* below delta_max* = k2^ / (k2^ - k1) phi_f 2 R*, k2^ =
/// unloading_stiffness beyond, so that a contact pressed deeper unloads stiffer, and the plastic work
/// is 1/2 k1 (1 - k1 / k2(delta_max)) delta_max^2, which grows with delta_max.
struct HystereticLinearLaw : LinearContactLaw {
  static constexpr std::string_view kName = "hysteretic_linear";
  static constexpr int kExtraHistory = 1;          ///< h0: the largest overlap delta_max (m)
  static constexpr unsigned kExtraHistoryOdd = 0;  ///< the pair's own

  /// The linear law's one-contact forms would run the linear springs: not this law's.
  ContactResult evaluate(const ContactKinematics&, Vec3&, double) const noexcept = delete;
  template <bool Viscous>
  void apply(ContactLane&, double) const noexcept = delete;

  /// k2 after the largest overlap `largest` (m) of a contact of effective radius R* (m) (N/m).
  [[gnu::always_inline]] inline double unloading_stiffness_at(double largest, double effective_radius) const noexcept {
    const double limit = unloading_stiffness / (unloading_stiffness - kn) * plastic_overlap_limit * 2.0 * effective_radius;
    const double grown = kn + (unloading_stiffness - kn) * largest / limit;
    return plastic_overlap_limit > 0.0 && largest < limit ? grown : unloading_stiffness;
  }
  /// The plastic work of loading a contact to the largest overlap `largest` (J): the area of its loop.
  [[gnu::always_inline]] inline double plastic_work(double largest, double k2) const noexcept {
    return 0.5 * kn * (1.0 - kn / k2) * largest * largest;
  }

  template <bool Viscous>
  [[gnu::always_inline]] inline void spring_forces(ContactLane& c, double dt) const noexcept {
    const double largest_before = c.h0;
    const bool loading = c.overlap >= largest_before;
    const double largest = loading ? c.overlap : largest_before;
    const double k2 = unloading_stiffness_at(largest, c.effective_radius);
    const double plastic_overlap = (1.0 - kn / k2) * largest;  // delta0 (m)
    const double elastic = k2 * (c.overlap - plastic_overlap);
    const double spring_n = loading ? kn * c.overlap : 0.5 * (elastic + std::abs(elastic));  // max(elastic, 0)
    c.h0 = largest;
    c.dissipated = plastic_work(largest, k2) - plastic_work(largest_before, unloading_stiffness_at(largest_before, c.effective_radius));
    double ct;
    const double fn = linear_normal_force<Viscous>(c, spring_n, ct);

    // The linear law's tangential spring (LinearContactLaw::spring_forces).
    const TangentialStep step = coulomb_spring(c, ks, friction, fn, dt);
    const double rx = step.rx, ry = step.ry, rz = step.rz, ix = step.ix, iy = step.iy, iz = step.iz;
    const bool sliding = step.sliding;
    const double fsx = -ks * c.sx, fsy = -ks * c.sy, fsz = -ks * c.sz;
    const double s_len2 = c.sx * c.sx + c.sy * c.sy + c.sz * c.sz;
    const double slip = 0.5 * ks * ((rx + c.sx) * ix + (ry + c.sy) * iy + (rz + c.sz) * iz) -
                        0.5 * ks * (s_len2 - (rx * rx + ry * ry + rz * rz));
    c.slip_energy = sliding ? slip : 0.0;
    write_forces<Viscous>(c, fn, spring_n, ct, sliding, fsx, fsy, fsz);
    c.stored_energy = 0.5 * (spring_n * spring_n / k2 + ks * s_len2);
  }
};

}  // namespace pressdem
