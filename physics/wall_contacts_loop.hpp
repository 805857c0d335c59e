#pragma once
/// The wall loop (ARCHITECTURE.md §7, §10), a template on the contact law: each ball with wall
/// candidates queries its candidate walls, the contacts go into a batch (physics/wall_batch.hpp)
/// that the law evaluates, and the batch is booked onto the balls, the wall histories, the walls'
/// loads and the block's sums. Instantiated once per registered law
/// (physics/contact_model_registry.cpp), so that the law's stages inline into the batch's loop.
#include <bit>

#include <omp.h>

#include "physics/contact_law.hpp"
#include "physics/engine_state.hpp"
#include "physics/wall_batch.hpp"

namespace pressdem {

/// The contacts of the balls of block b with the walls, with the contact law Law, by the calling
/// thread (its batch): ContactModel::wall_block (physics/contact_model_loops.hpp).
template <class Law>
void wall_contacts_of_block_as(EngineState& engine, std::size_t b) {
  auto& p = engine.particles;
  const std::size_t nw = engine.walls.size();
  const double dt = engine.initialised ? engine.config.dt : 0.0;
  const ContactParameters& parameters = engine.config.wall_contact;
  const bool viscous = !engine.dashpot_force.empty();
  const bool viscous_law = parameters.viscous_ratio > 0.0;
  ContactObserver* const observer = engine.initialised ? engine.observer : nullptr;
  const int lane = static_cast<int>(b);
  BlockSums s;
  WallLoad* block_loads = engine.wall_contacts.block_loads.data() + b * nw;
  WallBatch& batch = engine.wall_contacts.batches[omp_get_thread_num()];
  // The law's history beyond the shear (Law::kExtraHistory doubles), slot by slot beside the shear.
  constexpr int kExtra = Law::kExtraHistory;
  [[maybe_unused]] ExtraLanesOf<Law, WallBatch::kSize> extra_lanes;
  [[maybe_unused]] WallExtraHistory* const wall_extra = p.wall_extra_history.data();
  // Books the batch's contacts in the order they were found: onto the balls (whose force the kick
  // left at zero), the walls' loads and the block's sums.
  auto book = [&] {
    const ContactParameters* const table = engine.config.materials.wall.data();  // Law::kMaterialPairs only
    if (viscous_law) batch.evaluate<true, Law>(parameters, dt, &extra_lanes, table);
    else batch.evaluate<false, Law>(parameters, dt, &extra_lanes, table);
    for (int k = 0; k < batch.count; ++k) {
      const std::uint32_t i = batch.ball[k];
      const int w = batch.wall[k];
      if (batch.slot[k] >= 0) p.wall_history[i][batch.slot[k]].shear = Vec3(batch.sx[k], batch.sy[k], batch.sz[k]);
      if constexpr (kExtra > 0) {
        if (batch.slot[k] >= 0)
          for (int c = 0; c < kExtra; ++c) wall_extra[i][batch.slot[k]][c] = extra_lanes.history[c][k];
        s.dissipated += extra_lanes.dissipated[k];
      }
      const Vec3 force(batch.fx[k], batch.fy[k], batch.fz[k]);
      const Vec3 nrm(batch.nx[k], batch.ny[k], batch.nz[k]);
      const Vec3 point(batch.px[k], batch.py[k], batch.pz[k]);
      const Vec3 wall_velocity(batch.wvx[k], batch.wvy[k], batch.wvz[k]);
      const double arm = batch.arm[k], fraction = batch.overlap[k] / p.radius[i];
      p.force[i] += force;
      p.torque[i] += (-arm * nrm).cross(force);
      WallLoad& load = block_loads[w];
      load.force -= force;
      load.torque += (point - engine.wall_contacts.poses[w].offset).cross(-force);
      load.normal_force += batch.normal_force[k];
      load.power += force.dot(wall_velocity);
      ++load.contacts;
      if constexpr (Law::kRollingTorque) {  // a couple: the wall gets -m, and does work m . Omega_wall on the ball
        const Vec3 rolling(batch.mx[k], batch.my[k], batch.mz[k]);
        p.torque[i] += rolling;
        load.torque -= rolling;
        load.power += rolling.z() * engine.wall_contacts.poses[w].angular_velocity;
      }
      s.spring += batch.stored[k];
      s.slip += batch.slip[k];
      if (viscous) {
        const Vec3 fd = viscous_law ? Vec3(batch.dfx[k], batch.dfy[k], batch.dfz[k]) : Vec3(Vec3::Zero());
        engine.dashpot_force[i] += fd;
        engine.dashpot_torque[i] += (-arm * nrm).cross(fd);
        s.wall_dashpot_power += fd.dot(wall_velocity);
      }
      if (fraction > s.overlap) {
        s.overlap = fraction;
        s.overlap_a = p.id[i];
        s.overlap_b = UINT32_MAX;
        s.overlap_wall = w;
      }
      if (observer)
        observer->on_wall(lane, {i, w, batch.feature[k], point, nrm, batch.normal_force[k], batch.slip[k], batch.turn_angle[k]});
    }
    batch.count = 0;
  };
  // Only balls with wall candidates: the others keep the zero force that the kick left them.
  // A few balls ahead, their wall histories (three cache lines each) and motion are requested:
  // the balls near walls lie scattered through the storage order.
  constexpr std::uint32_t kAhead = 8;
  for (std::uint32_t c = engine.wall_contacts.ball_start[b]; c < engine.wall_contacts.ball_start[b + 1]; ++c) {
    if (c + kAhead < engine.wall_contacts.ball_start[b + 1]) {
      const std::uint32_t next = engine.wall_contacts.balls[c + kAhead];
      const char* const slots = reinterpret_cast<const char*>(p.wall_history[next].data());
      for (std::size_t line = 0; line < sizeof(WallHistory); line += 64) __builtin_prefetch(slots + line);
      __builtin_prefetch(p.position[next].data());
      __builtin_prefetch(p.velocity[next].data());
      __builtin_prefetch(p.omega[next].data());
    }
    const std::uint32_t i = engine.wall_contacts.balls[c];
    std::uint32_t mask = engine.broad_phase.candidates[i];
    WallHistory& history = p.wall_history[i];
    unsigned touched = 0;
    const double r = p.radius[i];
    while (mask) {
      const int w = std::countr_zero(mask);
      mask &= mask - 1;
      const FrozenPose& pose = engine.wall_contacts.poses[w];
      engine.walls[w].query(pose, p.position[i], r, [&](const SurfacePoint& sp) {
        const double overlap = r - sp.distance;
        const std::int32_t key = w * 8 + sp.feature;
        int slot = -1, free_slot = -1;
        for (int k = 0; k < kWallSlots; ++k) {
          if (history[k].key == key) slot = k;
          else if (history[k].key < 0 && free_slot < 0 && !(touched & (1u << k))) free_slot = k;
        }
        if (slot < 0 && free_slot >= 0) {
          slot = free_slot;
          history[slot].key = key;
          history[slot].shear.setZero();
          if constexpr (kExtra > 0) wall_extra[i][slot] = {};
        }
        // Every wall gives at most one point per face (Worm::query, ThreadSolid::query), so no
        // slot serves two contacts of a step, and a contact may wait in the batch for its booking.
        if (slot >= 0) touched |= 1u << slot;
        const Vec3& nrm = sp.normal;
        const double arm = r - 0.5 * overlap;
        const Vec3 wall_velocity = pose.velocity_at(sp.point);
        const Vec3 vrel = p.velocity[i] - arm * p.omega[i].cross(nrm) - wall_velocity;
        batch.append(i, w, slot, sp.feature, nrm, overlap, vrel, p.mass[i],
                     slot >= 0 ? history[slot].shear : Vec3(Vec3::Zero()), arm, sp.point, wall_velocity, sp.turn_angle);
        if constexpr (kExtra > 0)  // a contact without a slot starts afresh every step, as its shear
          for (int c = 0; c < kExtra; ++c) extra_lanes.history[c][batch.count - 1] = slot >= 0 ? wall_extra[i][slot][c] : 0.0;
        if constexpr (Law::kMaterialPairs)
          batch.kind[batch.count - 1] = engine.config.materials.wall_kind(p.material[i], w);
        if constexpr (Law::kRollingTorque)  // walls turn about +z
          batch.set_spin(batch.count - 1, p.omega[i] - Vec3(0.0, 0.0, pose.angular_velocity));
        if constexpr (Law::kRollingSpring)  // I_r: the ball's inertia about the contact point, I + m r^2
          extra_lanes.rolling_inertia[batch.count - 1] = 1.0 / p.inv_inertia[i] + p.mass[i] * r * r;
        if (batch.count == WallBatch::kSize) book();
      });
    }
    // A ball without candidates had its histories cleared when its mask emptied.
    for (int k = 0; k < kWallSlots; ++k)
      if (!(touched & (1u << k)) && history[k].key >= 0) {
        history[k].key = -1;
        history[k].shear.setZero();
        if constexpr (kExtra > 0) wall_extra[i][k] = {};
      }
  }
  book();
  engine.wall_contacts.sums[b] = s;
}

}  // namespace pressdem
