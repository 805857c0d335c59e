#include "physics/integrator.hpp"

#include <cmath>

#include "physics/engine_state.hpp"
#include "physics/flat_components.hpp"
#include "physics/four_lanes.hpp"
#include "physics/pair_records.hpp"
#include "physics/plain_balls.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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
#if defined(__AVX512F__) && defined(__AVX512VL__)  // the record comparison is a 256-bit mask compare
  // Eight balls at a time on their components as they lie (flat_components.hpp): the same per-ball
  // arithmetic as the loop below; the sums are taken lane-wise and so round differently.
  {
    const flat::Triple gravity = flat::repeat(g);
    const __m512d zero = _mm512_setzero_pd();
    __m512d kt = zero, kr = zero, back = zero, forward = zero, correction = zero;
    // Local damping: -magnitude for rate > 0, +magnitude for rate < 0, 0 otherwise (also for a NaN rate).
    auto opposing8 = [zero](__m512d magnitude, __m512d rate) {
      const __m512d negative = _mm512_sub_pd(zero, magnitude);
      return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(rate, zero, _CMP_GT_OQ),
                                  _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(rate, zero, _CMP_LT_OQ), magnitude), negative);
    };
    for (; first + 8 <= end; first += 8) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      const __m512d m8 = _mm512_loadu_pd(mass + i), im8 = _mm512_loadu_pd(inv_mass + i), ii8 = _mm512_loadu_pd(inv_inertia + i);
      const __mmask8 alone = _mm256_cmpeq_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(record + i)),
                                                     _mm256_loadu_si256(reinterpret_cast<const __m256i*>(record + i + 1)));
      const flat::Triple weight = flat::spread(_mm512_maskz_mov_pd(alone, m8));
      const flat::Triple m = flat::spread(m8), im = flat::spread(im8), ii = flat::spread(ii8);
      const flat::Triple half_inertia = flat::spread(_mm512_div_pd(_mm512_set1_pd(0.5), ii8));
      flat::Triple f = flat::load(force + c0), tq = flat::load(torque + c0);
      flat::Triple v = flat::load(velocity + c0), w = flat::load(omega + c0);
      for (int p = 0; p < 3; ++p) {
        f.part[p] = _mm512_fmadd_pd(weight.part[p], gravity.part[p], f.part[p]);
        if constexpr (Model != Damping::none) {
          __m512d fd, md;
          if constexpr (Model == Damping::local) {
            const __m512d a8 = _mm512_set1_pd(alpha);
            fd = opposing8(_mm512_mul_pd(a8, _mm512_abs_pd(f.part[p])), v.part[p]);
            md = opposing8(_mm512_mul_pd(a8, _mm512_abs_pd(tq.part[p])), w.part[p]);
            f.part[p] = _mm512_add_pd(f.part[p], fd);
            tq.part[p] = _mm512_add_pd(tq.part[p], md);
          } else {
            fd = _mm512_loadu_pd(dashpot_f + c0 + 8 * p);
            md = _mm512_loadu_pd(dashpot_t + c0 + 8 * p);
          }
          back = _mm512_fmadd_pd(fd, v.part[p], _mm512_fmadd_pd(md, w.part[p], back));
          const __m512d v_next = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(dt), im.part[p]), f.part[p], v.part[p]);
          const __m512d w_next = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(dt), ii.part[p]), tq.part[p], w.part[p]);
          forward = _mm512_fmadd_pd(fd, v_next, _mm512_fmadd_pd(md, w_next, forward));
        }
        if constexpr (Kick) {
          v.part[p] = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(half_dt), im.part[p]), f.part[p], v.part[p]);
          w.part[p] = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(half_dt), ii.part[p]), tq.part[p], w.part[p]);
        }
        const __m512d a = _mm512_mul_pd(im.part[p], f.part[p]), alpha_rot = _mm512_mul_pd(ii.part[p], tq.part[p]);
        const __m512d q = _mm512_set1_pd(quarter_dt2);
        kt = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(0.5), m.part[p]),
                             _mm512_fnmadd_pd(_mm512_mul_pd(q, a), a, _mm512_mul_pd(v.part[p], v.part[p])), kt);
        kr = _mm512_fmadd_pd(half_inertia.part[p],
                             _mm512_fnmadd_pd(_mm512_mul_pd(q, alpha_rot), alpha_rot, _mm512_mul_pd(w.part[p], w.part[p])), kr);
        correction = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), m.part[p]), _mm512_mul_pd(a, gravity.part[p]), correction);
      }
      correction = _mm512_fnmadd_pd(_mm512_set1_pd(g2), m8, correction);
      flat::store(force + c0, f);
      flat::store(torque + c0, tq);
      if constexpr (Kick) {
        flat::store(velocity + c0, v);
        flat::store(omega + c0, w);
      }
    }
    kinetic_t = flat::sum(kt);
    kinetic_r = flat::sum(kr);
    damp_back = flat::sum(back);
    damp_forward = flat::sum(forward);
    gravity_correction = flat::sum(correction);
  }
#elif defined(__AVX2__) && !defined(__AVX512F__)
  // Four balls at a time on their components as they lie (four_lanes.hpp), as above.
  {
    const four::Flat gravity = four::repeat(g);
    const __m256d zero = _mm256_setzero_pd();
    __m256d kt = zero, kr = zero, back = zero, forward = zero, correction = zero;
    auto opposing4 = [zero](__m256d magnitude, __m256d rate) {
      const __m256d negative = _mm256_sub_pd(zero, magnitude);
      return _mm256_blendv_pd(_mm256_and_pd(_mm256_cmp_pd(rate, zero, _CMP_LT_OQ), magnitude), negative,
                              _mm256_cmp_pd(rate, zero, _CMP_GT_OQ));
    };
    auto set = [](double value) { return _mm256_set1_pd(value); };
    for (; first + 4 <= end; first += 4) {
      const std::size_t i = first;
      const std::size_t c0 = 3 * i;
      const __m256d m4 = _mm256_loadu_pd(mass + i), im4 = _mm256_loadu_pd(inv_mass + i), ii4 = _mm256_loadu_pd(inv_inertia + i);
      const __m128i here = _mm_loadu_si128(reinterpret_cast<const __m128i*>(record + i));
      const __m128i next = _mm_loadu_si128(reinterpret_cast<const __m128i*>(record + i + 1));
      const __m256d alone = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(here, next)));
      const __m256d weight4 = _mm256_and_pd(alone, m4), half_inertia4 = _mm256_div_pd(set(0.5), ii4);
      // One third of the balls' components at a time (part p: components 4 p .. 4 p + 3 of the
      // four balls), loaded and stored within the part, so that few values stay live across parts.
      for (int p = 0; p < 3; ++p) {
        auto spread = [p](__m256d per_ball) { return four::spread(per_ball).part[p]; };
        const __m256d m = spread(m4), im = spread(im4), ii = spread(ii4);
        const std::size_t c = c0 + 4 * static_cast<std::size_t>(p);
        __m256d f = _mm256_loadu_pd(force + c), tq = _mm256_loadu_pd(torque + c);
        __m256d v = _mm256_loadu_pd(velocity + c), w = _mm256_loadu_pd(omega + c);
        f = _mm256_fmadd_pd(spread(weight4), gravity.part[p], f);
        if constexpr (Model != Damping::none) {
          __m256d fd, md;
          if constexpr (Model == Damping::local) {
            const __m256d magnitude_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffff));
            fd = opposing4(_mm256_mul_pd(set(alpha), _mm256_and_pd(magnitude_mask, f)), v);
            md = opposing4(_mm256_mul_pd(set(alpha), _mm256_and_pd(magnitude_mask, tq)), w);
            f = _mm256_add_pd(f, fd);
            tq = _mm256_add_pd(tq, md);
          } else {
            fd = _mm256_loadu_pd(dashpot_f + c);
            md = _mm256_loadu_pd(dashpot_t + c);
          }
          back = _mm256_fmadd_pd(fd, v, _mm256_fmadd_pd(md, w, back));
          const __m256d v_next = _mm256_fmadd_pd(_mm256_mul_pd(set(dt), im), f, v);
          const __m256d w_next = _mm256_fmadd_pd(_mm256_mul_pd(set(dt), ii), tq, w);
          forward = _mm256_fmadd_pd(fd, v_next, _mm256_fmadd_pd(md, w_next, forward));
        }
        if constexpr (Kick) {
          v = _mm256_fmadd_pd(_mm256_mul_pd(set(half_dt), im), f, v);
          w = _mm256_fmadd_pd(_mm256_mul_pd(set(half_dt), ii), tq, w);
        }
        const __m256d a = _mm256_mul_pd(im, f), alpha_rot = _mm256_mul_pd(ii, tq);
        const __m256d q = set(quarter_dt2);
        kt = _mm256_fmadd_pd(_mm256_mul_pd(set(0.5), m), _mm256_fnmadd_pd(_mm256_mul_pd(q, a), a, _mm256_mul_pd(v, v)), kt);
        kr = _mm256_fmadd_pd(spread(half_inertia4),
                             _mm256_fnmadd_pd(_mm256_mul_pd(q, alpha_rot), alpha_rot, _mm256_mul_pd(w, w)), kr);
        correction = _mm256_fmadd_pd(_mm256_mul_pd(set(2.0), m), _mm256_mul_pd(a, gravity.part[p]), correction);
        _mm256_storeu_pd(force + c, f);
        _mm256_storeu_pd(torque + c, tq);
        if constexpr (Kick) {
          _mm256_storeu_pd(velocity + c, v);
          _mm256_storeu_pd(omega + c, w);
        }
      }
      correction = _mm256_fnmadd_pd(set(g2), m4, correction);
    }
    kinetic_t = four::sum(kt);
    kinetic_r = four::sum(kr);
    damp_back = four::sum(back);
    damp_forward = four::sum(forward);
    gravity_correction = four::sum(correction);
  }
#endif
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
