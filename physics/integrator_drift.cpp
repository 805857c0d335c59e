#include "physics/integrator.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "physics/engine_state.hpp"
#include "physics/flat_lanes.hpp"
#include "physics/plain_balls.hpp"

namespace pressdem {

/// kick_drift_and_measure() of balls begin .. end - 1; Built: the list's reference positions exist.
template <bool Move, bool Built>
void drift_balls(EngineState& engine, std::size_t begin, std::size_t end, PositionSums& sums) {
  const double dt = engine.config.dt;
  const double half_dt = 0.5 * dt;
  const double g[3] = {engine.config.gravity.x(), engine.config.gravity.y(), engine.config.gravity.z()};
  const auto [position, velocity, omega, force, torque, mass, inv_mass, inv_inertia] = plain_balls(engine.particles);
  const double* const reference = Built ? engine.neighbours.reference_position.front().data() : nullptr;
  double potential = 0, probe = 0, moved2 = 0, speed2 = 0;
  std::size_t first = begin;  // of the balls the plain loop below takes
  // N balls at a time on their components as they lie (physics/flat_lanes.hpp): the same per-ball
  // arithmetic as the loop below; the sums are taken lane-wise and so round differently.
  {
    const lanes::Doubles d;
    const std::size_t n = hn::Lanes(d);
    const lanes::Spreader<> spread;
    const lanes::ComponentSorter sort;
    const lanes::Flat<> gravity = lanes::repeat(g);
    const lanes::DoubleVec zero = hn::Zero(d), dt_n = hn::Set(d, dt), half_dt_n = hn::Set(d, half_dt);
    lanes::DoubleVec height_n = zero, probe_n = zero, moved_n = zero, speed_n = zero;
    for (; first + n <= end; first += n) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      lanes::Flat<> x = lanes::load_flat(position + c0);
      if constexpr (Move) {
        const lanes::Flat<> half_dt_inv_mass = spread(hn::Mul(half_dt_n, hn::LoadU(d, inv_mass + i)));
        const lanes::Flat<> half_dt_inv_inertia = spread(hn::Mul(half_dt_n, hn::LoadU(d, inv_inertia + i)));
        const lanes::Flat<> f = lanes::load_flat(force + c0), t = lanes::load_flat(torque + c0);
        lanes::Flat<> v = lanes::load_flat(velocity + c0), w = lanes::load_flat(omega + c0);
        for (int p = 0; p < 3; ++p) {
          v.part[p] = hn::MulAdd(half_dt_inv_mass.part[p], f.part[p], v.part[p]);
          w.part[p] = hn::MulAdd(half_dt_inv_inertia.part[p], t.part[p], w.part[p]);
          x.part[p] = hn::MulAdd(dt_n, v.part[p], x.part[p]);
        }
        lanes::store_flat(velocity + c0, v);
        lanes::store_flat(omega + c0, w);
        lanes::store_flat(position + c0, x);
        const lanes::DoubleVec u2 = lanes::fused_squared_norm(sort.component(v, 0), sort.component(v, 1), sort.component(v, 2));
        speed_n = lanes::keep_larger(speed_n, u2);
      }
      const lanes::Flat<> none{{zero, zero, zero}};
      lanes::store_flat(force + c0, none);
      lanes::store_flat(torque + c0, none);
      const lanes::Flat<> m = spread(hn::LoadU(d, mass + i));
      for (int p = 0; p < 3; ++p) {
        height_n = hn::MulAdd(hn::Mul(m.part[p], gravity.part[p]), x.part[p], height_n);
        probe_n = hn::Add(probe_n, x.part[p]);
      }
      if constexpr (Built) {
        const lanes::Flat<> ref = lanes::load_flat(reference + c0);
        lanes::Flat<> moved;
        for (int p = 0; p < 3; ++p) moved.part[p] = hn::Sub(x.part[p], ref.part[p]);
        const lanes::DoubleVec d2 = lanes::fused_squared_norm(sort.component(moved, 0), sort.component(moved, 1), sort.component(moved, 2));
        moved_n = lanes::keep_larger(moved_n, d2);  // as std::max: a NaN d2 is passed over
      }
    }
    potential = -lanes::sum_of_lanes(height_n);
    probe = lanes::sum_of_lanes(probe_n);
    moved2 = lanes::largest_of_lanes(moved_n);
    speed2 = lanes::largest_of_lanes(speed_n);
  }
#pragma omp simd reduction(+ : potential, probe) reduction(max : moved2, speed2)
  for (std::size_t i = first; i < end; ++i) {
    double x[3], height = 0, sum = 0, d2 = 0, u2 = 0;
    for (int c = 0; c < 3; ++c) {
      x[c] = position[3 * i + c];
      if constexpr (Move) {
        const double v = velocity[3 * i + c] + half_dt * inv_mass[i] * force[3 * i + c];
        omega[3 * i + c] += half_dt * inv_inertia[i] * torque[3 * i + c];
        velocity[3 * i + c] = v;
        u2 += v * v;
        x[c] += dt * v;
        position[3 * i + c] = x[c];
      }
      force[3 * i + c] = 0.0;
      torque[3 * i + c] = 0.0;
      height += g[c] * x[c];
      sum += x[c];
      if constexpr (Built) d2 += (x[c] - reference[3 * i + c]) * (x[c] - reference[3 * i + c]);
    }
    potential -= mass[i] * height;
    probe += sum;
    moved2 = std::max(moved2, d2);
    speed2 = std::max(speed2, u2);
  }
  sums = {potential, probe, moved2, speed2};
}

template <bool Move>
void kick_drift_and_measure(EngineState& engine) {
  const std::size_t n = engine.particles.size();
  const std::size_t blocks = engine.split.block_count();
  const bool built = engine.neighbours.reference_position.size() == n;
  engine.position_sums.assign(blocks, PositionSums{});
  // The step's forces are summed from zero: wall contacts (of the balls with candidates only), pairs, gather.
  const bool viscous = engine.config.wall_contact.viscous_ratio > 0.0 || engine.config.particle_contact.viscous_ratio > 0.0;
  if (viscous) {
    engine.dashpot_force.resize(n);
    engine.dashpot_torque.resize(n);
  }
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
      if (viscous) {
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
