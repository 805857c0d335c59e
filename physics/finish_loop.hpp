#pragma once
/// The integrator's finish kernel (ARCHITECTURE.md §3, §10), a template on the damping model
/// (physics/damping.hpp): gravity, damping and the second half kick of a block's balls, with the
/// kinetic and damping sums of the ledger and the guard. Instantiated once per registered model
/// (physics/damping_model_registry.cpp), so that the model's force inlines into the loop.
#include <cmath>
#include <cstdint>

#include "physics/damping.hpp"
#include "physics/engine_state.hpp"
#include "physics/flat_lanes.hpp"
#include "physics/local_damping.hpp"  // the built-in models (DampingModel::local, ...) instantiate here
#include "physics/no_damping.hpp"
#include "physics/pair_records.hpp"
#include "physics/plain_balls.hpp"
#include "physics/viscous_damping.hpp"

namespace pressdem {

namespace finish_loop {

/// The lane-wise sums of finish_balls.
template <class D>
struct Sums {
  hn::Vec<D> kinetic_t, kinetic_r, damp_back, damp_forward, gravity_correction;
  explicit Sums(D d) noexcept
      : kinetic_t(hn::Zero(d)), kinetic_r(kinetic_t), damp_back(kinetic_t), damp_forward(kinetic_t),
        gravity_correction(kinetic_t) {}
};

/// Finishes balls i .. i + Lanes(d) - 1 on their components as they lie (physics/flat_lanes.hpp);
/// the same code for every lane count (the block's N at a time, then its rest one at a time), so
/// every ball rounds alike. Gravity (unless the ball has records: finish_block), the model's
/// damping, with Kick the second half kick v += dt/2 F/m, the sums into s.
template <class Model, bool Kick, class D>
void finish_lanes(D d, const Model& model, const EngineState& engine, const PlainBalls& b, std::size_t i,
                  const lanes::Spreader<D>& spread, const lanes::Flat<D>& gravity, double* dashpot_f,
                  double* dashpot_t, Sums<D>& s) noexcept {
  using V = hn::Vec<D>;
  const hn::Rebind<std::uint32_t, D> du;
  const hn::Rebind<std::int32_t, D> di;
  const std::size_t n = hn::Lanes(d);
  const double dt = engine.config.dt;
  const std::uint32_t* const record = engine.records.offset.data();
  auto set = [d](double value) { return hn::Set(d, value); };
  const std::size_t c0 = 3 * i;
  const V m_n = hn::LoadU(d, b.mass + i), im_n = hn::LoadU(d, b.inv_mass + i), ii_n = hn::LoadU(d, b.inv_inertia + i);
  // Per lane: the ball has no records (record[i] == record[i + 1]), as a mask of the doubles.
  const auto same = hn::VecFromMask(du, hn::Eq(hn::LoadU(du, record + i), hn::LoadU(du, record + i + 1)));
  const auto alone = hn::MaskFromVec(hn::BitCast(d, hn::PromoteTo(hn::Rebind<std::int64_t, D>(), hn::BitCast(di, same))));
  const V weight_n = hn::IfThenElseZero(alone, m_n), half_inertia_n = hn::Div(set(0.5), ii_n);
  // One third of the balls' components at a time (part p: components p N .. p N + N - 1 of the N
  // balls), loaded and stored within the part, so that few values stay live across parts.
  for (int p = 0; p < 3; ++p) {
    const V m = spread.part(m_n, p), im = spread.part(im_n, p), ii = spread.part(ii_n, p);
    const std::size_t c = c0 + n * static_cast<std::size_t>(p);
    V f = hn::LoadU(d, b.force + c), tq = hn::LoadU(d, b.torque + c);
    V v = hn::LoadU(d, b.velocity + c), w = hn::LoadU(d, b.omega + c);
    f = hn::MulAdd(spread.part(weight_n, p), gravity.part[p], f);
    // Damping forces do work 1/2 (F_n + F_n+1).dx over a step: the back half with v(n+1/2) now,
    // the forward half with v(n+3/2) = v(n+1/2) + dt a_n.
    if constexpr (Model::kDoesWork) {
      const V fd = model.force(d, f, v, Model::kReadsDashpots ? dashpot_f + c : nullptr);
      const V md = model.force(d, tq, w, Model::kReadsDashpots ? dashpot_t + c : nullptr);
      if constexpr (Model::kReadsDashpots) {  // zero again for the next step's contacts, on lines in cache
        hn::StoreU(hn::Zero(d), d, dashpot_f + c);
        hn::StoreU(hn::Zero(d), d, dashpot_t + c);
      }
      s.damp_back = hn::MulAdd(fd, v, hn::MulAdd(md, w, s.damp_back));
      const V v_next = hn::MulAdd(hn::Mul(set(dt), im), f, v);
      const V w_next = hn::MulAdd(hn::Mul(set(dt), ii), tq, w);
      s.damp_forward = hn::MulAdd(fd, v_next, hn::MulAdd(md, w_next, s.damp_forward));
    }
    if constexpr (Kick) {
      v = hn::MulAdd(hn::Mul(set(0.5 * dt), im), f, v);
      w = hn::MulAdd(hn::Mul(set(0.5 * dt), ii), tq, w);
    }
    // Kinetic energies time-centred: 1/2 m (v^2 - dt^2/4 a^2) per component.
    const V a = hn::Mul(im, f), alpha_rot = hn::Mul(ii, tq);
    const V q = set(0.25 * dt * dt);
    s.kinetic_t = hn::MulAdd(hn::Mul(set(0.5), m), hn::NegMulAdd(hn::Mul(q, a), a, hn::Mul(v, v)), s.kinetic_t);
    s.kinetic_r = hn::MulAdd(spread.part(half_inertia_n, p), hn::NegMulAdd(hn::Mul(q, alpha_rot), alpha_rot, hn::Mul(w, w)),
                             s.kinetic_r);
    // The guard's kinetic energy leaves gravity's uniform acceleration out of the time-centring:
    // |a|^2 - |a - g|^2 = 2 a.g - g^2 (summed here, scaled by m dt^2 / 8 in reduce_finish).
    s.gravity_correction = hn::MulAdd(hn::Mul(set(2.0), m), hn::Mul(a, gravity.part[p]), s.gravity_correction);
    hn::StoreU(f, d, b.force + c);
    hn::StoreU(tq, d, b.torque + c);
    if constexpr (Kick) {
      hn::StoreU(v, d, b.velocity + c);
      hn::StoreU(w, d, b.omega + c);
    }
  }
  s.gravity_correction = hn::NegMulAdd(set(engine.config.gravity.squaredNorm()), m_n, s.gravity_correction);
}

/// Finishes balls begin .. end - 1: N at a time, the rest (fewer than N) one at a time, with the
/// same finish_lanes; the sums are taken lane-wise and so round differently from ball to ball sums.
template <class Model, bool Kick>
void finish_balls(EngineState& engine, std::size_t begin, std::size_t end, BlockSums& sums) {
  const Model model(engine);
  const PlainBalls b = plain_balls(engine.particles);
  const double g[3] = {engine.config.gravity.x(), engine.config.gravity.y(), engine.config.gravity.z()};
  const lanes::Doubles d;
  const hn::CappedTag<double, 1> d1;
  const lanes::Spreader<lanes::Doubles> spread;
  const lanes::Spreader<hn::CappedTag<double, 1>> spread1;
  const lanes::Flat<lanes::Doubles> gravity = lanes::repeat(g, d);
  const lanes::Flat<hn::CappedTag<double, 1>> gravity1 = lanes::repeat(g, d1);
  Sums<lanes::Doubles> s(d);
  Sums<hn::CappedTag<double, 1>> s1(d1);
  std::size_t i = begin;
  // The dashpot sums (viscous model): read, then cleared for the next step's contacts.
  double* const dashpot_f = Model::kReadsDashpots ? engine.dashpot_force.front().data() : nullptr;
  double* const dashpot_t = Model::kReadsDashpots ? engine.dashpot_torque.front().data() : nullptr;
  for (; i + hn::Lanes(d) <= end; i += hn::Lanes(d))
    finish_lanes<Model, Kick>(d, model, engine, b, i, spread, gravity, dashpot_f, dashpot_t, s);
  for (; i < end; ++i) finish_lanes<Model, Kick>(d1, model, engine, b, i, spread1, gravity1, dashpot_f, dashpot_t, s1);
  sums.kinetic_t = lanes::sum_of_lanes(s.kinetic_t) + hn::GetLane(s1.kinetic_t);
  sums.kinetic_r = lanes::sum_of_lanes(s.kinetic_r) + hn::GetLane(s1.kinetic_r);
  sums.damp_back = lanes::sum_of_lanes(s.damp_back) + hn::GetLane(s1.damp_back);
  sums.damp_forward = lanes::sum_of_lanes(s.damp_forward) + hn::GetLane(s1.damp_forward);
  sums.gravity_correction = lanes::sum_of_lanes(s.gravity_correction) + hn::GetLane(s1.gravity_correction);
}

}  // namespace finish_loop

/// Block b's gather (the records of its balls from earlier pair regions) and finish_balls() with
/// the damping model Model, or NoDamping where Model does not act in this step (Model::active).
template <class Model>
void finish_block_as(EngineState& engine, std::size_t b, bool kick) {
  if (!Model::active(engine)) return finish_block_as<NoDamping>(engine, b, kick);
  auto& p = engine.particles;
  const std::size_t begin = engine.split.block_start[b], end = engine.split.block_start[b + 1];
  // The balls with records from earlier pair regions first (physics/pair_records.hpp), so that
  // finish_balls adds gravity only to the balls without records.
  const bool pair_dashpots = engine.config.particle_contact.viscous_ratio > 0.0;  // the ball-ball law is viscous too
  gather_records(engine, b, Model::kReadsDashpots && pair_dashpots);
  BlockSums& s = engine.finish_sums[b];
  if (kick) finish_loop::finish_balls<Model, true>(engine, begin, end, s);
  else finish_loop::finish_balls<Model, false>(engine, begin, end, s);
  // Velocities, spins, forces and torques all enter the kinetic sums, positions the probe.
  if (!engine.positions_finite || !std::isfinite(s.kinetic_t + s.kinetic_r + s.gravity_correction))
    for (std::size_t i = begin; i < end && s.nonfinite == UINT32_MAX; ++i)
      if (!(p.position[i].allFinite() && p.velocity[i].allFinite() && p.omega[i].allFinite() &&
            p.force[i].allFinite() && p.torque[i].allFinite()))
        s.nonfinite = p.id[i];
}

/// Model: the model's policy type (physics/no_damping.hpp describes what it provides).
template <class Model>
DampingModel damping_model_of() noexcept {
  return {Model::kName, &finish_block_as<Model>, Model::kReadsDashpots};
}

}  // namespace pressdem
