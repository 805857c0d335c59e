#pragma once
/// The contact law's interface (ContactParameters, ContactLane) and the linear spring contact with
/// Coulomb friction and an optional viscous dashpot, the law a scene gets by default
/// (`material.contact_law: linear`). Other laws live in files of their own and are registered in
/// physics/contact_model_registry.cpp (ARCHITECTURE.md §4).
#include <algorithm>
#include <cmath>
#include <string_view>

#include "core/vec3.hpp"

namespace pressdem {

/// Geometry and motion of one contact, seen from the particle that receives `force`.
struct ContactKinematics {
  Vec3 normal;               ///< unit, from the other body towards this particle
  double overlap;            ///< > 0 when touching (m)
  Vec3 relative_velocity;    ///< of this particle's contact point relative to the other body's (m/s)
  double effective_mass;     ///< m_i m_j / (m_i + m_j), or m_i against a wall (kg)
};

/// One contact in plain components, the form the step loops hand to LinearContactLaw::apply so that
/// the compiler can vectorise a batch of contacts (one SIMD lane each). Same meaning and units as
/// ContactKinematics / ContactResult; the shear is read and written in place.
struct ContactLane {
  double nx, ny, nz;        ///< unit normal, towards this particle
  double overlap;           ///< m
  double vx, vy, vz;        ///< relative velocity of the contact point (m/s); its tangential part
                            ///< after LinearContactLaw::split_motion()
  double effective_mass;    ///< kg (read by the viscous model only)
  double sx, sy, sz;        ///< tangential spring displacement (m), in and out
  double vn = 0;            ///< normal rate v.n (m/s), from LinearContactLaw::split_motion()
  double fx = 0, fy = 0, fz = 0;     ///< force on this particle (N)
  double dx = 0, dy = 0, dz = 0;     ///< its dashpot part (N), viscous model only
  double normal_force = 0, slip_energy = 0, stored_energy = 0;  ///< N, J, J
  bool sliding = false;
  double effective_radius = 0;  ///< R* (m): r_i r_j / (r_i + r_j), or r_i against a wall (Hertz laws)
  double h0 = 0, h1 = 0, h2 = 0;  ///< the law's extra history (Law::kExtraHistory of them), in and out
  double dissipated = 0;          ///< work of the step dissipated by the law's normal spring (J), laws
                                  ///< with extra history only: booked with the damping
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

/// What a scene says about one kind of contact (ball-ball or ball-wall), whatever the law: the
/// parameters every law is built from (Law{parameters}). The time-step estimate and the guards read
/// kn and ks as the contact's stiffness (a Hertz law's are its stiffness at a reference overlap,
/// physics/hertz_mindlin_law.hpp).
struct ContactParameters {
  double kn = 2000.0;             ///< normal stiffness (N/m)
  double ks = 2000.0;             ///< shear stiffness (N/m)
  double friction = 0.1;          ///< Coulomb coefficient mu (-)
  double viscous_ratio = 0.0;     ///< critical damping ratio of the dashpots (-), 0 = off
  bool allow_pulling = false;     ///< let the normal dashpot make the normal force tensile
  double contact_modulus = 0.0;        ///< Hertz's E* (Pa), Hertz laws only
  double shear_contact_modulus = 0.0;  ///< Mindlin's G* (Pa), Hertz laws only
  double rolling_friction = 0.0;       ///< mu_r (-), read by rolling resistance only (physics/rolling_resistance.hpp)
  double rolling_damping = 0.0;        ///< eta_r (-), the EPSD rolling dashpot's ratio (EpsdRolling only)
  double unloading_stiffness = 0.0;    ///< k2 (N/m), > kn: un/reloading stiffness of hysteretic laws only
                                       ///< (physics/hysteretic_linear_law.hpp), 0 for the others
  double plastic_overlap_limit = 0.0;  ///< phi_f (-): k2 grows with the largest overlap up to there
                                       ///< (hysteretic laws); 0: k2 constant
};

/// The stiffest branch of a contact's normal spring (N/m): kn, or a hysteretic law's unloading
/// stiffness; the time-step limits read it.
inline double loaded_stiffness(const ContactParameters& p) noexcept { return std::max(p.kn, p.unloading_stiffness); }

/// Linear normal spring Fn = kn * overlap, incremental tangential spring Fs += -ks * dus capped at
/// mu * Fn, optional viscous dashpot with damping ratio `viscous_ratio` on normal and shear.
/// Stateless apart from the tangential displacement history passed by reference.
///
/// A law is what the pair and wall loops (physics/pair_contacts_loop.hpp,
/// physics/wall_contacts_loop.hpp) are instantiated on: built as Law{parameters}, with the name the
/// scene gives it (kName) and the stages below as `const noexcept` members on a ContactLane:
/// project_motion() and the static history_rescale() (which split_motion() combines), then
/// spring_forces<Viscous>(). A law that keeps this tangential history may derive from this one and
/// replace spring_forces() only (apply() and evaluate(), the one-contact forms, stay the linear
/// law's own).
struct LinearContactLaw : ContactParameters {
  static constexpr std::string_view kName = "linear";
  /// spring_forces() reads the normal rate c.vn without Viscous too (the batches keep it then).
  static constexpr bool kReadsNormalRate = false;
  /// The batches add a rolling torque (ConstantTorqueRolling, EpsdRolling: physics/rolling_resistance.hpp).
  static constexpr bool kRollingTorque = false;
  /// That torque is the EPSD rolling spring and damper (EpsdRolling), not the constant torque.
  static constexpr bool kRollingSpring = false;
  /// The loops take each contact's parameters from the scene's MaterialTable (MaterialPairs,
  /// physics/material_table.hpp), not from the one set the law is built from.
  static constexpr bool kMaterialPairs = false;
  /// Doubles of history per contact beyond the shear (ContactLane::h0 .. h2, at most
  /// kMaxExtraHistory), which the neighbour list and the wall slots carry for the law only where it
  /// keeps some (ARCHITECTURE.md §2); bit c of kExtraHistoryOdd: component c changes sign with the
  /// pair's order (a quantity of one ball relative to the other, as the shear), else it is the
  /// pair's own.
  static constexpr int kExtraHistory = 0;
  static constexpr unsigned kExtraHistoryOdd = 0;

  /// shear: tangential spring displacement of this particle relative to the other body (m),
  /// updated in place: rotated into the current tangent plane (magnitude kept), advanced by
  /// v_t dt, and capped so that |ks shear| <= mu Fn.
  ContactResult evaluate(const ContactKinematics& c, Vec3& shear, double dt) const noexcept {
    return viscous_ratio > 0.0 ? evaluate_as<true>(c, shear, dt) : evaluate_as<false>(c, shear, dt);
  }

  /// evaluate() with the damping model fixed at compile time: Viscous must be viscous_ratio > 0.
  template <bool Viscous>
  [[gnu::always_inline]] inline ContactResult evaluate_as(const ContactKinematics& c, Vec3& shear,
                                                          double dt) const noexcept {
    const Vec3& n = c.normal;
    const Vec3& v = c.relative_velocity;
    ContactLane lane{n.x(), n.y(), n.z(), c.overlap, v.x(), v.y(), v.z(), c.effective_mass,
                     shear.x(), shear.y(), shear.z()};
    apply<Viscous>(lane, dt);
    shear = Vec3(lane.sx, lane.sy, lane.sz);
    ContactResult r;
    r.force = Vec3(lane.fx, lane.fy, lane.fz);
    r.normal_force = lane.normal_force;
    r.slip_energy = lane.slip_energy;
    if constexpr (Viscous) r.dashpot_force = Vec3(lane.dx, lane.dy, lane.dz);
    r.stored_energy = lane.stored_energy;
    r.sliding = lane.sliding;
    return r;
  }

  /// The law itself, on one lane, without branches (selects only), so that a loop over lanes
  /// vectorises: split_motion() then spring_forces(). Viscous must be viscous_ratio > 0.
  template <bool Viscous>
  [[gnu::always_inline]] inline void apply(ContactLane& c, double dt) const noexcept {
    split_motion(c);
    spring_forces<Viscous>(c, dt);
  }

  /// The law's first stage: splits the relative velocity into its normal rate c.vn and tangential
  /// part (c.vx .. c.vz, in place) and rotates the shear history into the current tangent plane
  /// keeping its length (objectivity; c.sx .. c.sz, in place). A batch may run the two stages as two
  /// loops over its lanes, each with a shorter chain of divisions and square roots (PairBatch's law
  /// takes 15 % less time so on an AVX2 machine, ARCHITECTURE.md §10); every value rounds as in apply().
  [[gnu::always_inline]] inline void split_motion(ContactLane& c) const noexcept {
    double old_len2, new_len2;
    project_motion(c, old_len2, new_len2);
    const double rescale = history_rescale(old_len2, new_len2);
    c.sx *= rescale;
    c.sy *= rescale;
    c.sz *= rescale;
  }
  /// split_motion() up to its square root: the tangential velocity and vn as there, the history
  /// projected onto the tangent plane (c.sx .. c.sz, not yet rescaled), and its squared length
  /// before (old_len2) and after (new_len2) the projection (m^2). A batch may take the rescaling,
  /// a division and a square root, in a loop of its own.
  [[gnu::always_inline]] inline void project_motion(ContactLane& c, double& old_len2, double& new_len2) const noexcept {
    const double vn = c.vx * c.nx + c.vy * c.ny + c.vz * c.nz;
    c.vn = vn;
    c.vx -= vn * c.nx;
    c.vy -= vn * c.ny;
    c.vz -= vn * c.nz;

    old_len2 = c.sx * c.sx + c.sy * c.sy + c.sz * c.sz;
    const double sn = old_len2 > 0.0 ? c.sx * c.nx + c.sy * c.ny + c.sz * c.nz : 0.0;
    c.sx -= sn * c.nx;
    c.sy -= sn * c.ny;
    c.sz -= sn * c.nz;
    new_len2 = c.sx * c.sx + c.sy * c.sy + c.sz * c.sz;
  }
  /// The factor (-) that gives the projected history its old length back (objectivity): 1 when
  /// either length is 0.
  static double history_rescale(double old_len2, double new_len2) noexcept {
    return old_len2 > 0.0 && new_len2 > 0.0 ? std::sqrt(old_len2 / new_len2) : 1.0;
  }

  /// The normal stiffness k_n (N/m) at an overlap (m) with effective radius R* (m), as the EPSD
  /// rolling spring reads it (k_r = 2.25 k_n mu_r^2 R*^2): kn.
  double normal_stiffness_at(double, double) const noexcept { return kn; }

  /// One step of the incremental tangential spring of stiffness k (N/m) on a lane that
  /// split_motion() has prepared: the trial displacement, the rotated history (c.sx .. c.sz) plus
  /// v_t dt, capped so that k |s| <= friction |fn| (Coulomb); the new history is left in the lane.
  /// Returns the rotated history and the increment, which each law's slip work reads.
  struct TangentialStep {
    double rx, ry, rz;  ///< the rotated history before the step (m)
    double ix, iy, iz;  ///< its increment v_t dt (m)
    bool sliding;       ///< the Coulomb cap acted
  };
  [[gnu::always_inline]] static inline TangentialStep coulomb_spring(ContactLane& c, double k, double friction,
                                                                     double fn, double dt) noexcept {
    TangentialStep t{c.sx, c.sy, c.sz, c.vx * dt, c.vy * dt, c.vz * dt, false};
    const double tx = t.rx + t.ix, ty = t.ry + t.iy, tz = t.rz + t.iz;  // trial displacement
    const double fs_len2 = k * k * (tx * tx + ty * ty + tz * tz);
    const double cap = friction * std::abs(fn);
    t.sliding = fs_len2 > cap * cap;
    const double scale = t.sliding ? cap / std::sqrt(fs_len2) : 1.0;
    c.sx = tx * scale;  // on the Coulomb limit while sliding
    c.sy = ty * scale;
    c.sz = tz * scale;
    return t;
  }

  /// The linear law's normal force from the normal spring force spring_n (N): with Viscous the normal
  /// dashpot -2 zeta sqrt(m* kn) v_n, clipped at 0 unless pulling is allowed; ct (N s/m) is the
  /// tangential dashpot's coefficient 2 zeta sqrt(m* ks) (0 without Viscous).
  template <bool Viscous>
  [[gnu::always_inline]] inline double linear_normal_force(const ContactLane& c, double spring_n,
                                                           double& ct) const noexcept {
    double fn = spring_n;
    ct = 0.0;
    if constexpr (Viscous) {
      ct = 2.0 * viscous_ratio * std::sqrt(c.effective_mass * ks);
      fn -= 2.0 * viscous_ratio * std::sqrt(c.effective_mass * kn) * c.vn;
    }
    return allow_pulling ? fn : (fn > 0.0 ? fn : 0.0);
  }

  /// The lane's forces from the normal force fn, its spring part spring_n, the tangential spring
  /// force fs (N) and the tangential dashpot ct (N s/m, acting only while sticking): the total force,
  /// with Viscous its dashpot part, the normal force and whether the contact slides.
  template <bool Viscous>
  [[gnu::always_inline]] static inline void write_forces(ContactLane& c, double fn, double spring_n, double ct,
                                                         bool sliding, double fsx, double fsy, double fsz) noexcept {
    const double vtx = c.vx, vty = c.vy, vtz = c.vz;
    c.sliding = sliding;
    const double cdt = Viscous && !sliding ? -ct : 0.0;  // tangential dashpot only while sticking
    c.fx = fn * c.nx + fsx + cdt * vtx;
    c.fy = fn * c.ny + fsy + cdt * vty;
    c.fz = fn * c.nz + fsz + cdt * vtz;
    if constexpr (Viscous) {
      c.dx = (fn - spring_n) * c.nx + cdt * vtx;
      c.dy = (fn - spring_n) * c.ny + cdt * vty;
      c.dz = (fn - spring_n) * c.nz + cdt * vtz;
    }
    c.normal_force = fn;
  }

  /// The law's second stage, on a lane that split_motion() has prepared: the normal force, the
  /// tangential spring capped at mu Fn, the forces, the slip work and the stored energy.
  template <bool Viscous>
  [[gnu::always_inline]] inline void spring_forces(ContactLane& c, double dt) const noexcept {
    const double spring_n = kn * c.overlap;
    double ct;
    const double fn = linear_normal_force<Viscous>(c, spring_n, ct);

    const TangentialStep step = coulomb_spring(c, ks, friction, fn, dt);
    const double rx = step.rx, ry = step.ry, rz = step.rz, ix = step.ix, iy = step.iy, iz = step.iz;
    const bool sliding = step.sliding;
    const double fsx = -ks * c.sx, fsy = -ks * c.sy, fsz = -ks * c.sz;
    // Work put in by the relative motion (trapezoidal force, as the integrator sees it) minus the
    // change of stored energy: exactly what the spring did not store.
    // The rotated history's squared length with its fused multiply-adds written out (x^2 fused onto
    // y^2, then z^2), so that the one-loop and the two-loop batches round it alike whatever the
    // compiler would fuse, and the stored regression figures hold.
    const double rotated_len2 = std::fma(rz, rz, std::fma(rx, rx, ry * ry));
    const double slip = 0.5 * ks * ((rx + c.sx) * ix + (ry + c.sy) * iy + (rz + c.sz) * iz) -
                        0.5 * ks * (c.sx * c.sx + c.sy * c.sy + c.sz * c.sz - rotated_len2);
    c.slip_energy = sliding ? slip : 0.0;
    write_forces<Viscous>(c, fn, spring_n, ct, sliding, fsx, fsy, fsz);
    c.stored_energy = 0.5 * (kn * c.overlap * c.overlap - (fsx * c.sx + fsy * c.sy + fsz * c.sz));
  }
};

}  // namespace pressdem
