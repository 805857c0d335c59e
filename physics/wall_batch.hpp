#pragma once
/// A batch of ball-wall contacts in structure-of-arrays form. The wall loop finds each contact (the
/// wall's closest point, the history slot, the relative velocity) and appends it; evaluate() runs the
/// contact law on all lanes in one loop that the compiler vectorises; the wall loop then books the
/// lanes in the order they were appended, so that every sum keeps its order.
#include <array>
#include <cstdint>

#include "core/thread_scratch.hpp"
#include "physics/contact_law.hpp"
#include "physics/extra_history_lanes.hpp"
#include "physics/material_table.hpp"
#include "physics/rolling_resistance.hpp"

namespace pressdem {

/// One per thread, side by side, each on pages of its own (core/thread_scratch.hpp).
struct alignas(kThreadScratchAlignment) WallBatch {
  static constexpr int kSize = 64;
  using Lanes = std::array<double, kSize>;

  int count = 0;
  std::array<std::uint32_t, kSize> ball;  ///< particle of each lane
  std::array<std::int32_t, kSize> wall;   ///< its wall
  std::array<std::int32_t, kSize> slot;   ///< its wall history slot, -1: none free (the shear is dropped)
  std::array<std::int32_t, kSize> feature;///< the wall's face (SurfacePoint::feature)
  std::array<std::uint32_t, kSize> kind;  ///< its material pair (MaterialTable::wall_kind), Law::kMaterialPairs only

  // Inputs, appended lane by lane (ContactLane's meaning and units).
  Lanes nx, ny, nz;        ///< unit normal, from the wall towards the ball
  Lanes overlap;           ///< m
  Lanes vx, vy, vz;        ///< velocity of the ball's contact point relative to the wall's (m/s)
  Lanes mass;              ///< the ball's (kg), read by the viscous law only
  Lanes sx, sy, sz;        ///< shear (m): history in, updated out
  Lanes arm;               ///< ball centre to contact point (m)
  Lanes px, py, pz;        ///< contact point on the wall (m, world)
  Lanes wvx, wvy, wvz;     ///< the wall's velocity there (m/s)
  Lanes turn_angle;        ///< SurfacePoint::turn_angle (rad), for the observer
  Lanes spin_x, spin_y, spin_z;  ///< the ball's spin relative to the wall's (rad/s), Law::kRollingTorque only (set_spin)

  // Outputs of evaluate().
  Lanes fx, fy, fz;        ///< force on the ball (N); the wall gets -f
  Lanes dfx, dfy, dfz;     ///< its dashpot part (N), viscous law only
  Lanes normal_force, slip, stored;  ///< N, J (slip work of the step), J (spring energy)
  Lanes mx, my, mz;        ///< rolling torque on the ball (N m), Law::kRollingTorque only; the wall gets -m

  /// Appends one contact. shear: the history (m), or zero for a new one.
  void append(std::uint32_t i, int w, int history_slot, int face, const Vec3& normal, double depth,
              const Vec3& relative_velocity, double ball_mass, const Vec3& shear, double lever, const Vec3& point,
              const Vec3& wall_velocity, double turn) noexcept {
    const int k = count++;
    ball[k] = i, wall[k] = w, slot[k] = history_slot, feature[k] = face;
    nx[k] = normal.x(), ny[k] = normal.y(), nz[k] = normal.z();
    overlap[k] = depth;
    vx[k] = relative_velocity.x(), vy[k] = relative_velocity.y(), vz[k] = relative_velocity.z();
    mass[k] = ball_mass;
    sx[k] = shear.x(), sy[k] = shear.y(), sz[k] = shear.z();
    arm[k] = lever;
    px[k] = point.x(), py[k] = point.y(), pz[k] = point.z();
    wvx[k] = wall_velocity.x(), wvy[k] = wall_velocity.y(), wvz[k] = wall_velocity.z();
    turn_angle[k] = turn;
  }

  /// The spin of lane k's ball relative to its wall (rad/s), for a law with a rolling torque.
  void set_spin(int k, const Vec3& relative_spin) noexcept {
    spin_x[k] = relative_spin.x(), spin_y[k] = relative_spin.y(), spin_z[k] = relative_spin.z();
  }

  /// Evaluates every lane with the contact law Law (physics/contact_law.hpp) built from parameters:
  /// its split_motion() then its spring_forces(), and the rolling torque where Law has one. ViscousLaw must be parameters.viscous_ratio > 0.
  /// A law with extra history (Law::kExtraHistory > 0) reads and writes it in `extra`, lane by lane.
  /// A law with material pairs (Law::kMaterialPairs) takes lane k's parameters from table[kind[k]].
  template <bool ViscousLaw, class Law = LinearContactLaw>
  void evaluate(const ContactParameters& parameters, double dt,
                [[maybe_unused]] ExtraLanesOf<Law, kSize>* __restrict__ extra = nullptr,
                [[maybe_unused]] const ContactParameters* __restrict__ table = nullptr) noexcept {
    const Law uniform{parameters};  // a local law cannot alias the lanes: the loop vectorises
    // The law's extra history lanes are another object than the batch's, which g++ cannot prove (it
    // would test every pair of arrays at run time, beyond its limit of ten): no lane depends on another.
#pragma GCC ivdep
    for (int k = 0; k < count; ++k) {
      [[maybe_unused]] Law paired;
      const Law& law = lane_law(uniform, table, kind[k], paired);
      ContactLane c{nx[k], ny[k], nz[k], overlap[k], vx[k], vy[k], vz[k], mass[k], sx[k], sy[k], sz[k]};
      c.effective_radius = arm[k] + 0.5 * overlap[k];  // the ball's radius (arm = r - delta/2), Hertz laws only
      law.split_motion(c);
      if constexpr (Law::kExtraHistory > 0) extra->template load<Law::kExtraHistory>(k, c);
      law.template spring_forces<ViscousLaw>(c, dt);
      if constexpr (Law::kExtraHistory > 0) extra->template store<Law::kExtraHistory>(k, c);
      sx[k] = c.sx, sy[k] = c.sy, sz[k] = c.sz;
      fx[k] = c.fx, fy[k] = c.fy, fz[k] = c.fz;
      if constexpr (ViscousLaw) dfx[k] = c.dx, dfy[k] = c.dy, dfz[k] = c.dz;
      if constexpr (Law::kRollingSpring) {
        constexpr int h = Law::kRollingHistory;
        const double kn_now = law.normal_stiffness_at(overlap[k], c.effective_radius);
        double kn_before = kn_now;
        if constexpr (Law::kReadsNormalRate) kn_before = law.normal_stiffness_at(overlap[k] + c.vn * dt, c.effective_radius);
        const EpsdContact contact{nx[k], ny[k], nz[k], c.effective_radius, c.normal_force, kn_now, kn_before,
                                  law.rolling_friction, law.rolling_damping, extra->rolling_inertia[k]};
        double spring, dissipated;
        epsd_rolling_torque(spin_x[k], spin_y[k], spin_z[k], contact, dt, extra->history[h][k], extra->history[h + 1][k],
                            extra->history[h + 2][k], mx[k], my[k], mz[k], spring, dissipated);
        c.slip_energy += dissipated;
        c.stored_energy += spring;
      } else if constexpr (Law::kRollingTorque) {
        constexpr int h = Law::kRollingHistory;
        double work;
        constant_rolling_torque(spin_x[k], spin_y[k], spin_z[k], c.effective_radius, c.normal_force, law.rolling_friction,
                                dt, extra->history[h][k], extra->history[h + 1][k], extra->history[h + 2][k], mx[k],
                                my[k], mz[k], work);
        c.slip_energy += work;
      }
      normal_force[k] = c.normal_force;
      slip[k] = c.slip_energy;
      stored[k] = c.stored_energy;
    }
  }
};

}  // namespace pressdem
