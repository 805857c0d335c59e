#include "physics/integrator.hpp"

#include <cmath>

#include "physics/engine_state.hpp"
#include "physics/flat_lanes.hpp"
#include "physics/pair_records.hpp"
#include "physics/plain_balls.hpp"

namespace pressdem {

/// Finishes the step of balls begin .. end - 1 (gravity unless the ball has records, damping, the
/// second half kick when Kick, kinetic and damping sums into sums).
template <Damping Model, bool Kick>
void finish_balls(EngineState& engine, std::size_t begin, std::size_t end, BlockSums& sums) {
  const double dt = engine.config.dt;
  const double half_dt = 0.5 * dt;
  const double alpha = engine.config.local_damping;
  const double g[3] = {engine.config.gravity.x(), engine.config.gravity.y(), engine.config.gravity.z()};
  const double quarter_dt2 = 0.25 * dt * dt;
  const double g2 = engine.config.gravity.squaredNorm();
  const auto [position, velocity, omega, force, torque, mass, inv_mass, inv_inertia] = plain_balls(engine.particles);
  const std::uint32_t* const record = engine.records.offset.data();
  const double* const dashpot_f = Model == Damping::viscous ? engine.dashpot_force.front().data() : nullptr;
  const double* const dashpot_t = Model == Damping::viscous ? engine.dashpot_torque.front().data() : nullptr;
  double kinetic_t = 0, kinetic_r = 0, damp_back = 0, damp_forward = 0, gravity_correction = 0;
  std::size_t first = begin;  // of the balls the plain loop below takes
  // N balls at a time on their components as they lie (physics/flat_lanes.hpp): the same per-ball
  // arithmetic as the loop below; the sums are taken lane-wise and so round differently.
  {
    const lanes::Doubles d;
    const lanes::Uint32s du;
    const lanes::Int32s di;
    const std::size_t n = hn::Lanes(d);
    const lanes::Spreader spread;
    const lanes::Flat gravity = lanes::repeat(g);
    const lanes::DoubleVec zero = hn::Zero(d);
    auto set = [d](double value) { return hn::Set(d, value); };
    lanes::DoubleVec kt = zero, kr = zero, back = zero, forward = zero, correction = zero;
    // Local damping: -magnitude for rate > 0, +magnitude for rate < 0, 0 otherwise (also for a NaN rate).
    auto opposing_n = [zero](lanes::DoubleVec magnitude, lanes::DoubleVec rate) {
      return hn::IfThenElse(hn::Gt(rate, zero), hn::Sub(zero, magnitude), hn::IfThenElseZero(hn::Lt(rate, zero), magnitude));
    };
    for (; first + n <= end; first += n) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      const lanes::DoubleVec m_n = hn::LoadU(d, mass + i), im_n = hn::LoadU(d, inv_mass + i), ii_n = hn::LoadU(d, inv_inertia + i);
      // Per lane: the ball has no records (record[i] == record[i + 1]), as a mask of the doubles.
      const auto same = hn::VecFromMask(du, hn::Eq(hn::LoadU(du, record + i), hn::LoadU(du, record + i + 1)));
      const auto alone = hn::MaskFromVec(hn::BitCast(d, hn::PromoteTo(lanes::Int64s(), hn::BitCast(di, same))));
      const lanes::DoubleVec weight_n = hn::IfThenElseZero(alone, m_n), half_inertia_n = hn::Div(set(0.5), ii_n);
      // One third of the balls' components at a time (part p: components p N .. p N + N - 1 of
      // the N balls), loaded and stored within the part, so that few values stay live across parts.
      for (int p = 0; p < 3; ++p) {
        const lanes::DoubleVec m = spread.part(m_n, p), im = spread.part(im_n, p), ii = spread.part(ii_n, p);
        const std::size_t c = c0 + n * static_cast<std::size_t>(p);
        lanes::DoubleVec f = hn::LoadU(d, force + c), tq = hn::LoadU(d, torque + c);
        lanes::DoubleVec v = hn::LoadU(d, velocity + c), w = hn::LoadU(d, omega + c);
        f = hn::MulAdd(spread.part(weight_n, p), gravity.part[p], f);
        if constexpr (Model != Damping::none) {
          lanes::DoubleVec fd, md;
          if constexpr (Model == Damping::local) {
            fd = opposing_n(hn::Mul(set(alpha), hn::Abs(f)), v);
            md = opposing_n(hn::Mul(set(alpha), hn::Abs(tq)), w);
            f = hn::Add(f, fd);
            tq = hn::Add(tq, md);
          } else {
            fd = hn::LoadU(d, dashpot_f + c);
            md = hn::LoadU(d, dashpot_t + c);
          }
          back = hn::MulAdd(fd, v, hn::MulAdd(md, w, back));
          const lanes::DoubleVec v_next = hn::MulAdd(hn::Mul(set(dt), im), f, v);
          const lanes::DoubleVec w_next = hn::MulAdd(hn::Mul(set(dt), ii), tq, w);
          forward = hn::MulAdd(fd, v_next, hn::MulAdd(md, w_next, forward));
        }
        if constexpr (Kick) {
          v = hn::MulAdd(hn::Mul(set(half_dt), im), f, v);
          w = hn::MulAdd(hn::Mul(set(half_dt), ii), tq, w);
        }
        const lanes::DoubleVec a = hn::Mul(im, f), alpha_rot = hn::Mul(ii, tq);
        const lanes::DoubleVec q = set(quarter_dt2);
        kt = hn::MulAdd(hn::Mul(set(0.5), m), hn::NegMulAdd(hn::Mul(q, a), a, hn::Mul(v, v)), kt);
        kr = hn::MulAdd(spread.part(half_inertia_n, p), hn::NegMulAdd(hn::Mul(q, alpha_rot), alpha_rot, hn::Mul(w, w)), kr);
        correction = hn::MulAdd(hn::Mul(set(2.0), m), hn::Mul(a, gravity.part[p]), correction);
        hn::StoreU(f, d, force + c);
        hn::StoreU(tq, d, torque + c);
        if constexpr (Kick) {
          hn::StoreU(v, d, velocity + c);
          hn::StoreU(w, d, omega + c);
        }
      }
      correction = hn::NegMulAdd(set(g2), m_n, correction);
    }
    kinetic_t = lanes::sum_of_lanes(kt);
    kinetic_r = lanes::sum_of_lanes(kr);
    damp_back = lanes::sum_of_lanes(back);
    damp_forward = lanes::sum_of_lanes(forward);
    gravity_correction = lanes::sum_of_lanes(correction);
  }
#pragma omp simd reduction(+ : kinetic_t, kinetic_r, damp_back, damp_forward, gravity_correction)
  for (std::size_t i = first; i < end; ++i) {
    // A ball with records has its gravity already (finish_block); x + 0 * y = x.
    const double weight = (record[i] == record[i + 1]) * mass[i];
    double f[3], tq[3], v[3], w[3];
    for (int c = 0; c < 3; ++c) {
      f[c] = force[3 * i + c] + weight * g[c];
      tq[c] = torque[3 * i + c];
      v[c] = velocity[3 * i + c];
      w[c] = omega[3 * i + c];
    }
    // Damping forces (local, or the contacts' dashpots) do work 1/2 (F_n + F_n+1).dx over a step:
    // the back half with v(n+1/2) now, the forward half with v(n+3/2) = v(n+1/2) + dt a_n.
    if constexpr (Model != Damping::none) {
      double fd[3], md[3];
      for (int c = 0; c < 3; ++c) {
        if constexpr (Model == Damping::local) {
          fd[c] = opposing(alpha * std::abs(f[c]), v[c]);
          md[c] = opposing(alpha * std::abs(tq[c]), w[c]);
          f[c] += fd[c];
          tq[c] += md[c];
        } else {
          fd[c] = dashpot_f[3 * i + c];
          md[c] = dashpot_t[3 * i + c];
        }
      }
      for (int c = 0; c < 3; ++c) {
        damp_back += fd[c] * v[c] + md[c] * w[c];
        damp_forward += fd[c] * (v[c] + dt * inv_mass[i] * f[c]) + md[c] * (w[c] + dt * inv_inertia[i] * tq[c]);
      }
    }
    double v2 = 0, w2 = 0, a2 = 0, alpha2 = 0, ag = 0;
    for (int c = 0; c < 3; ++c) {
      force[3 * i + c] = f[c];
      torque[3 * i + c] = tq[c];
      if constexpr (Kick) {
        v[c] += half_dt * inv_mass[i] * f[c];
        w[c] += half_dt * inv_inertia[i] * tq[c];
        velocity[3 * i + c] = v[c];
        omega[3 * i + c] = w[c];
      }
      const double a = inv_mass[i] * f[c], alpha_rot = inv_inertia[i] * tq[c];
      v2 += v[c] * v[c];
      w2 += w[c] * w[c];
      a2 += a * a;
      alpha2 += alpha_rot * alpha_rot;
      ag += a * g[c];
    }
    kinetic_t += 0.5 * mass[i] * (v2 - quarter_dt2 * a2);
    kinetic_r += 0.5 / inv_inertia[i] * (w2 - quarter_dt2 * alpha2);
    // The guard's kinetic energy leaves gravity's uniform acceleration out of the time-centring:
    // |a|^2 - |a - g|^2 = 2 a.g - g^2 (summed here, scaled by m dt^2 / 8 in reduce_finish).
    gravity_correction += mass[i] * (2.0 * ag - g2);
  }
  sums.kinetic_t = kinetic_t;
  sums.kinetic_r = kinetic_r;
  sums.damp_back = damp_back;
  sums.damp_forward = damp_forward;
  sums.gravity_correction = gravity_correction;
}

/// Block b's gather (the records of its balls from earlier pair regions) and finish_balls().
template <Damping Model>
void finish_block(EngineState& engine, std::size_t b, bool kick) {
  auto& p = engine.particles;
  const std::size_t begin = engine.split.block_start[b], end = engine.split.block_start[b + 1];
  // The balls with records from earlier pair regions first (physics/pair_records.hpp), so that
  // finish_balls adds gravity only to the balls without records.
  const bool pair_dashpots = engine.config.particle_contact.viscous_ratio > 0.0;  // the ball-ball law is viscous too
  gather_records(engine, b, Model == Damping::viscous && pair_dashpots);
  BlockSums& s = engine.finish_sums[b];
  if (kick) finish_balls<Model, true>(engine, begin, end, s);
  else finish_balls<Model, false>(engine, begin, end, s);
  // Velocities, spins, forces and torques all enter the kinetic sums, positions the probe.
  if (!engine.positions_finite || !std::isfinite(s.kinetic_t + s.kinetic_r + s.gravity_correction))
    for (std::size_t i = begin; i < end && s.nonfinite == UINT32_MAX; ++i)
      if (!(p.position[i].allFinite() && p.velocity[i].allFinite() && p.omega[i].allFinite() &&
            p.force[i].allFinite() && p.torque[i].allFinite()))
        s.nonfinite = p.id[i];
}

void finish_block(EngineState& engine, std::size_t b, bool kick, Damping model) {
  if (model == Damping::local) finish_block<Damping::local>(engine, b, kick);
  else if (model == Damping::viscous) finish_block<Damping::viscous>(engine, b, kick);
  else finish_block<Damping::none>(engine, b, kick);
}

}  // namespace pressdem
