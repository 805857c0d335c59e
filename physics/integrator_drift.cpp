#include "physics/integrator.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "physics/engine_state.hpp"
#include "physics/flat_components.hpp"
#include "physics/four_lanes.hpp"
#include "physics/plain_balls.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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
#if defined(__AVX512F__)
  // Eight balls at a time on their components as they lie (flat_components.hpp): the same per-ball
  // arithmetic as the loop below; the sums are taken lane-wise and so round differently.
  {
    const flat::Triple gravity = flat::repeat(g);
    __m512d height8 = _mm512_setzero_pd(), probe8 = _mm512_setzero_pd(), moved8 = _mm512_setzero_pd();
    __m512d speed8 = _mm512_setzero_pd();
    for (; first + 8 <= end; first += 8) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      flat::Triple x = flat::load(position + c0);
      if constexpr (Move) {
        const flat::Triple half_dt_inv_mass = flat::spread(_mm512_mul_pd(_mm512_set1_pd(half_dt), _mm512_loadu_pd(inv_mass + i)));
        const flat::Triple half_dt_inv_inertia = flat::spread(_mm512_mul_pd(_mm512_set1_pd(half_dt), _mm512_loadu_pd(inv_inertia + i)));
        const flat::Triple f = flat::load(force + c0), t = flat::load(torque + c0);
        flat::Triple v = flat::load(velocity + c0), w = flat::load(omega + c0);
        for (int p = 0; p < 3; ++p) {
          v.part[p] = _mm512_fmadd_pd(half_dt_inv_mass.part[p], f.part[p], v.part[p]);
          w.part[p] = _mm512_fmadd_pd(half_dt_inv_inertia.part[p], t.part[p], w.part[p]);
          x.part[p] = _mm512_fmadd_pd(_mm512_set1_pd(dt), v.part[p], x.part[p]);
        }
        flat::store(velocity + c0, v);
        flat::store(omega + c0, w);
        flat::store(position + c0, x);
        const flat::Triple vc = flat::by_component(v);
        const __m512d u2 = _mm512_fmadd_pd(vc.part[2], vc.part[2],
                                           _mm512_fmadd_pd(vc.part[1], vc.part[1], _mm512_mul_pd(vc.part[0], vc.part[0])));
        speed8 = _mm512_maskz_max_pd(0xff, u2, speed8);
      }
      const flat::Triple zero{{_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()}};
      flat::store(force + c0, zero);
      flat::store(torque + c0, zero);
      const flat::Triple m = flat::spread(_mm512_loadu_pd(mass + i));
      for (int p = 0; p < 3; ++p) {
        height8 = _mm512_fmadd_pd(_mm512_mul_pd(m.part[p], gravity.part[p]), x.part[p], height8);
        probe8 = _mm512_add_pd(probe8, x.part[p]);
      }
      if constexpr (Built) {
        const flat::Triple ref = flat::load(reference + c0);
        flat::Triple d;
        for (int p = 0; p < 3; ++p) d.part[p] = _mm512_sub_pd(x.part[p], ref.part[p]);
        const flat::Triple dc = flat::by_component(d);
        const __m512d d2 = _mm512_fmadd_pd(dc.part[2], dc.part[2],
                                           _mm512_fmadd_pd(dc.part[1], dc.part[1], _mm512_mul_pd(dc.part[0], dc.part[0])));
        moved8 = _mm512_maskz_max_pd(0xff, d2, moved8);  // as std::max: a NaN d2 is passed over
      }
    }
    potential = -flat::sum(height8);
    probe = flat::sum(probe8);
    moved2 = flat::largest(moved8);
    speed2 = flat::largest(speed8);
  }
#elif defined(__AVX2__) && !defined(__AVX512F__)
  // Four balls at a time on their components as they lie (four_lanes.hpp), as above.
  {
    const four::Flat gravity = four::repeat(g);
    __m256d height4 = _mm256_setzero_pd(), probe4 = _mm256_setzero_pd(), moved4 = _mm256_setzero_pd();
    __m256d speed4 = _mm256_setzero_pd();
    for (; first + 4 <= end; first += 4) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      four::Flat x = four::load(position + c0);
      if constexpr (Move) {
        const four::Flat half_dt_inv_mass = four::spread(_mm256_mul_pd(_mm256_set1_pd(half_dt), _mm256_loadu_pd(inv_mass + i)));
        const four::Flat half_dt_inv_inertia = four::spread(_mm256_mul_pd(_mm256_set1_pd(half_dt), _mm256_loadu_pd(inv_inertia + i)));
        const four::Flat f = four::load(force + c0), t = four::load(torque + c0);
        four::Flat v = four::load(velocity + c0), w = four::load(omega + c0);
        for (int p = 0; p < 3; ++p) {
          v.part[p] = _mm256_fmadd_pd(half_dt_inv_mass.part[p], f.part[p], v.part[p]);
          w.part[p] = _mm256_fmadd_pd(half_dt_inv_inertia.part[p], t.part[p], w.part[p]);
          x.part[p] = _mm256_fmadd_pd(_mm256_set1_pd(dt), v.part[p], x.part[p]);
        }
        four::store(velocity + c0, v);
        four::store(omega + c0, w);
        four::store(position + c0, x);
        const four::Xyz vc = four::by_component(v);
        const __m256d u2 = _mm256_fmadd_pd(vc.z, vc.z, _mm256_fmadd_pd(vc.y, vc.y, _mm256_mul_pd(vc.x, vc.x)));
        speed4 = _mm256_blendv_pd(speed4, u2, _mm256_cmp_pd(u2, speed4, _CMP_GT_OQ));
      }
      const four::Flat zero{{_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd()}};
      four::store(force + c0, zero);
      four::store(torque + c0, zero);
      const four::Flat m = four::spread(_mm256_loadu_pd(mass + i));
      for (int p = 0; p < 3; ++p) {
        height4 = _mm256_fmadd_pd(_mm256_mul_pd(m.part[p], gravity.part[p]), x.part[p], height4);
        probe4 = _mm256_add_pd(probe4, x.part[p]);
      }
      if constexpr (Built) {
        const four::Flat ref = four::load(reference + c0);
        four::Flat d;
        for (int p = 0; p < 3; ++p) d.part[p] = _mm256_sub_pd(x.part[p], ref.part[p]);
        const four::Xyz dc = four::by_component(d);
        const __m256d d2 = _mm256_fmadd_pd(dc.z, dc.z, _mm256_fmadd_pd(dc.y, dc.y, _mm256_mul_pd(dc.x, dc.x)));
        // As std::max(moved, d2): a NaN d2 is passed over (the comparison is false).
        moved4 = _mm256_blendv_pd(moved4, d2, _mm256_cmp_pd(d2, moved4, _CMP_GT_OQ));
      }
    }
    potential = -four::sum(height4);
    probe = four::sum(probe4);
    moved2 = four::largest(moved4);
    speed2 = four::largest(speed4);
  }
#endif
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
