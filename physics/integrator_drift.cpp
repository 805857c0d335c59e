#include "physics/integrator.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "physics/engine_state.hpp"
#include "physics/flat_lanes.hpp"
#include "physics/plain_balls.hpp"

namespace pressdem {

namespace {

/// The lane-wise sums of drift_balls.
template <class D>
struct DriftSums {
  hn::Vec<D> height, probe, moved2, speed2;
  explicit DriftSums(D d) noexcept : height(hn::Zero(d)), probe(height), moved2(height), speed2(height) {}
};

/// The per-loop constants of drift_lanes for the lanes of D.
template <class D>
struct DriftLanes {
  lanes::Spreader<D> spread;
  lanes::ComponentSorter<D> sort;
  lanes::Flat<D> gravity;
  explicit DriftLanes(const double g[3]) noexcept : gravity(lanes::repeat(g, D())) {}
};

/// kick_drift_and_measure() of balls i .. i + Lanes(d) - 1 on their components as they lie
/// (physics/flat_lanes.hpp); the same code for every lane count (the block's N at a time, then its
/// rest one at a time), so every ball rounds alike. Built: the list's reference positions exist.
template <bool Move, bool Built, class D>
void drift_lanes(D d, const EngineState& engine, const PlainBalls& b, const double* reference, std::size_t i,
                 const DriftLanes<D>& c, DriftSums<D>& s) noexcept {
  using V = hn::Vec<D>;
  const double dt = engine.config.dt;
  const V zero = hn::Zero(d);
  const std::size_t c0 = 3 * i;
  lanes::Flat<D> x = lanes::load_flat(b.position + c0, d);
  if constexpr (Move) {
    const V half_dt = hn::Set(d, 0.5 * dt);
    const lanes::Flat<D> half_dt_inv_mass = c.spread(hn::Mul(half_dt, hn::LoadU(d, b.inv_mass + i)));
    const lanes::Flat<D> half_dt_inv_inertia = c.spread(hn::Mul(half_dt, hn::LoadU(d, b.inv_inertia + i)));
    const lanes::Flat<D> f = lanes::load_flat(b.force + c0, d), t = lanes::load_flat(b.torque + c0, d);
    lanes::Flat<D> v = lanes::load_flat(b.velocity + c0, d), w = lanes::load_flat(b.omega + c0, d);
    for (int p = 0; p < 3; ++p) {
      v.part[p] = hn::MulAdd(half_dt_inv_mass.part[p], f.part[p], v.part[p]);
      w.part[p] = hn::MulAdd(half_dt_inv_inertia.part[p], t.part[p], w.part[p]);
      x.part[p] = hn::MulAdd(hn::Set(d, dt), v.part[p], x.part[p]);
    }
    lanes::store_flat(b.velocity + c0, v, d);
    lanes::store_flat(b.omega + c0, w, d);
    lanes::store_flat(b.position + c0, x, d);
    const V u2 = lanes::fused_squared_norm(c.sort.component(v, 0), c.sort.component(v, 1), c.sort.component(v, 2));
    s.speed2 = lanes::keep_larger(s.speed2, u2);
  }
  const lanes::Flat<D> none{{zero, zero, zero}};
  lanes::store_flat(b.force + c0, none, d);
  lanes::store_flat(b.torque + c0, none, d);
  const lanes::Flat<D> m = c.spread(hn::LoadU(d, b.mass + i));
  for (int p = 0; p < 3; ++p) {
    s.height = hn::MulAdd(hn::Mul(m.part[p], c.gravity.part[p]), x.part[p], s.height);
    s.probe = hn::Add(s.probe, x.part[p]);
  }
  if constexpr (Built) {
    const lanes::Flat<D> ref = lanes::load_flat(reference + c0, d);
    lanes::Flat<D> moved;
    for (int p = 0; p < 3; ++p) moved.part[p] = hn::Sub(x.part[p], ref.part[p]);
    const V d2 = lanes::fused_squared_norm(c.sort.component(moved, 0), c.sort.component(moved, 1), c.sort.component(moved, 2));
    s.moved2 = lanes::keep_larger(s.moved2, d2);  // as std::max: a NaN d2 is passed over
  }
}

/// kick_drift_and_measure() of balls begin .. end - 1: N at a time, the rest (fewer than N) one at
/// a time, with the same drift_lanes; the sums are taken lane-wise and so round differently from
/// ball to ball sums.
template <bool Move, bool Built>
void drift_balls(EngineState& engine, std::size_t begin, std::size_t end, PositionSums& sums) {
  const PlainBalls b = plain_balls(engine.particles);
  const double* const reference = Built ? engine.neighbours.reference_position.front().data() : nullptr;
  const double g[3] = {engine.config.gravity.x(), engine.config.gravity.y(), engine.config.gravity.z()};
  const lanes::Doubles d;
  const hn::CappedTag<double, 1> d1;
  const DriftLanes<lanes::Doubles> constants(g);
  const DriftLanes<hn::CappedTag<double, 1>> constants1(g);
  DriftSums<lanes::Doubles> s(d);
  DriftSums<hn::CappedTag<double, 1>> s1(d1);
  std::size_t i = begin;
  for (; i + hn::Lanes(d) <= end; i += hn::Lanes(d)) drift_lanes<Move, Built>(d, engine, b, reference, i, constants, s);
  for (; i < end; ++i) drift_lanes<Move, Built>(d1, engine, b, reference, i, constants1, s1);
  sums = {-(lanes::sum_of_lanes(s.height) + hn::GetLane(s1.height)), lanes::sum_of_lanes(s.probe) + hn::GetLane(s1.probe),
          std::max(lanes::largest_of_lanes(s.moved2), lanes::largest_of_lanes(s1.moved2, d1)),
          std::max(lanes::largest_of_lanes(s.speed2), lanes::largest_of_lanes(s1.speed2, d1))};
}

}  // namespace

template <bool Move>
void kick_drift_and_measure(EngineState& engine) {
  const std::size_t n = engine.particles.size();
  const std::size_t blocks = engine.split.block_count();
  const bool built = engine.neighbours.reference_position.size() == n;
  engine.position_sums.assign(blocks, PositionSums{});
  // The step's forces are summed from zero: wall contacts (of the balls with candidates only), pairs, gather.
  // The dashpot sums start the step at zero: a model whose finish reads them clears them after
  // (DampingModel::reads_dashpots, physics/finish_loop.hpp), and new balls get zeros by the resize;
  // under the other models they are zeroed here.
  const bool viscous = engine.config.wall_contact.viscous_ratio > 0.0 || engine.config.particle_contact.viscous_ratio > 0.0;
  if (viscous) {
    engine.dashpot_force.resize(n, Vec3::Zero());
    engine.dashpot_torque.resize(n, Vec3::Zero());
  }
  const bool fill = viscous && !engine.config.damping.reads_dashpots;
  // Thread t drifts the blocks of its share, whose wall contacts it takes and which it finishes
  // (compute_forces_and_finish): their lines stay in its core's caches.
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    const std::size_t last = engine.split.share_first_block(t + 1, team);
    for (std::size_t b = engine.split.share_first_block(t, team); b < last; ++b) {
      const std::size_t begin = engine.split.block_start[b], end = engine.split.block_start[b + 1];
      if (built) drift_balls<Move, true>(engine, begin, end, engine.position_sums[b]);
      else drift_balls<Move, false>(engine, begin, end, engine.position_sums[b]);
      if (fill) {
        std::fill(engine.dashpot_force.begin() + begin, engine.dashpot_force.begin() + end, Vec3::Zero());
        std::fill(engine.dashpot_torque.begin() + begin, engine.dashpot_torque.begin() + end, Vec3::Zero());
      }
    }
  }
  // Summed here, in block order: a list build before the forces may cut the particles into other blocks.
  engine.largest_move2 = built ? 0.0 : INFINITY;
  engine.drift_speed2 = 0.0;
  engine.drift_potential = 0.0;
  double probe = 0.0;
  for (const PositionSums& s : engine.position_sums) {
    engine.largest_move2 = std::max(engine.largest_move2, s.moved2);
    engine.drift_speed2 = std::max(engine.drift_speed2, s.speed2);
    engine.drift_potential += s.potential;
    probe += s.probe;
  }
  engine.positions_finite = std::isfinite(probe);
}

template void kick_drift_and_measure<true>(EngineState& engine);
template void kick_drift_and_measure<false>(EngineState& engine);

}  // namespace pressdem
