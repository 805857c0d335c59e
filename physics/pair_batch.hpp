#pragma once
/// A batch of touching particle pairs in structure-of-arrays form. The step loop's pair filter fills
/// it with the touching entries of a few neighbour-list rows, complete() adds their balls' motion,
/// evaluate() evaluates all of them in one loop that the compiler vectorises (one SIMD lane per
/// contact, no branches), and the step loop books the results in list order, so that sums come out
/// in the same order as a contact-by-contact loop.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "core/thread_scratch.hpp"
#include "physics/contact_law.hpp"
#include "physics/flat_components.hpp"
#include "physics/four_lanes.hpp"

namespace pressdem {

#if defined(__AVX512F__) && defined(__AVX512VL__)
/// base[index[k]] for the eight lanes k of mask, 0 in the others (which are not read). The zero
/// source, rather than an undefined one, also keeps g++ 12 from warning.
inline __m512d gather8(const double* base, __m256i index, __mmask8 mask = 0xff) noexcept {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), mask, index, base, 8);
}

/// The x, y and z of eight balls (any indices `ball`, all valid) in a plain x, y, z array, one vector
/// each: a masked load of each ball's three components and a transpose, the same values as three
/// gathers at less than half their cost.
inline flat::Triple xyz_of(const double* xyz, __m256i ball) noexcept {
  alignas(32) std::uint32_t index[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(index), ball);
  auto two = [&](int k) {  // balls k and k + 1: x y z 0 x y z 0
    return _mm512_mask_broadcast_f64x4(_mm512_maskz_loadu_pd(0x7, xyz + 3 * std::size_t{index[k]}), 0xf0,
                                       _mm256_maskz_loadu_pd(0x7, xyz + 3 * std::size_t{index[k + 1]}));
  };
  const __m512d b01 = two(0), b23 = two(2), b45 = two(4), b67 = two(6);
  const __m512i xy = _mm512_setr_epi64(0, 4, 8, 12, 1, 5, 9, 13), z = _mm512_setr_epi64(2, 6, 10, 14, 2, 6, 10, 14);
  const __m512d xy03 = _mm512_permutex2var_pd(b01, xy, b23), xy47 = _mm512_permutex2var_pd(b45, xy, b67);
  const __m512d z03 = _mm512_permutex2var_pd(b01, z, b23), z47 = _mm512_permutex2var_pd(b45, z, b67);
  return {{_mm512_maskz_shuffle_f64x2(0xff, xy03, xy47, 0x44), _mm512_maskz_shuffle_f64x2(0xff, xy03, xy47, 0xee),
           _mm512_maskz_shuffle_f64x2(0xff, z03, z47, 0x44)}};
}

/// Eight lanes whose balls lie among five consecutive balls from `first`: their values come from
/// plain loads of those balls and a permute, the same values as by a gather at a fraction of its
/// cost (a gather of eight doubles costs several times two loads and a permute). A neighbour list's
/// row balls ascend, so a batch's rows mostly qualify.
struct NearBalls {
  std::size_t first;  ///< the lowest ball of the lanes
  __m512i offset;     ///< per lane: its ball - first (0 .. 4), 64-bit
  /// Whether the lanes' balls `ball` qualify (and if so sets `near`), given `balls` balls in all: the
  /// lowest lane's ball first, all within four of it, the loads inside the arrays.
  static bool of(__m256i ball, std::size_t balls, NearBalls& near) noexcept {
    const std::uint32_t lowest = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm256_castsi256_si128(ball)));
    if (std::size_t{lowest} + 8 > balls) return false;
    const __m256i offset = _mm256_sub_epi32(ball, _mm256_set1_epi32(static_cast<int>(lowest)));
    if (_mm256_cmple_epu32_mask(offset, _mm256_set1_epi32(4)) != 0xff) return false;
    near = {lowest, _mm512_maskz_cvtepu32_epi64(0xff, offset)};
    return true;
  }
  /// Component c of the lanes' balls in a plain x, y, z array.
  __m512d component(const double* xyz, int c) const noexcept {
    const double* window = xyz + 3 * first;  // 16 doubles: balls first .. first + 5
    const __m512i index = _mm512_add_epi64(_mm512_add_epi64(offset, _mm512_add_epi64(offset, offset)), _mm512_set1_epi64(c));
    return _mm512_permutex2var_pd(_mm512_loadu_pd(window), index, _mm512_loadu_pd(window + 8));
  }
  /// The x, y and z of the lanes' balls in a plain x, y, z array.
  flat::Triple xyz(const double* xyz) const noexcept { return {{component(xyz, 0), component(xyz, 1), component(xyz, 2)}}; }
  /// The lanes' balls' values in a per-ball array.
  __m512d value(const double* per_ball) const noexcept {
    return _mm512_maskz_permutexvar_pd(0xff, offset, _mm512_loadu_pd(per_ball + first));
  }
};
#endif

/// One per thread, side by side, each on pages of its own (core/thread_scratch.hpp).
struct alignas(kThreadScratchAlignment) PairBatch {
  static constexpr int kSize = 64;
  using Lanes = std::array<double, kSize>;

  int count = 0;
  std::array<std::uint32_t, kSize> row;      ///< list row (particle i) of each lane
  std::array<std::uint32_t, kSize> partner;  ///< its partner (particle j)
  std::array<std::uint32_t, kSize> entry;    ///< list entry of each lane

  // Inputs: entry .. rj from the pair filter, the rest from complete().
  Lanes dx, dy, dz;                        ///< x_i - x_j (m)
  Lanes ri, rj;                            ///< radii (m)
  Lanes vx, vy, vz;                        ///< v_i - v_j (m/s); after evaluate(), the contact point's tangential relative velocity
  Lanes wix, wiy, wiz, wjx, wjy, wjz;      ///< angular velocities of i and j (rad/s)
  Lanes meff;                              ///< m_i m_j / (m_i + m_j) (kg), viscous model only
  Lanes sx, sy, sz;                        ///< shear of i relative to j (m): history in, updated out

  // Outputs of evaluate().
  Lanes nx, ny, nz;                        ///< unit normal from j towards i
  Lanes arm_i, arm_j;                      ///< lever arms of i and j, centre to contact point (m)
  Lanes vn;                                ///< normal rate (v_i - v_j).n at the contact (m/s), viscous law only
  Lanes fx, fy, fz;                        ///< contact force on i (N); j gets -f
  Lanes tix, tiy, tiz, tjx, tjy, tjz;      ///< torque of the contact on i and on j (N m)
  Lanes dfx, dfy, dfz;                     ///< dashpot part of f (N), viscous law only
  Lanes dtix, dtiy, dtiz, dtjx, dtjy, dtjz;///< its torques on i and j (N m), viscous law only
  Lanes normal_force, slip, stored;        ///< N, J (slip work of the step), J (spring energy)
  Lanes distance, inverse_distance;        ///< |x_i - x_j| (m) and its inverse (1/m), from evaluate()'s first loop
  Lanes old_length2, new_length2;          ///< the history's squared length before and after its projection (m^2)
  Lanes depth;                             ///< overlap r_i + r_j - |x_i - x_j| (m)
  Lanes smaller_radius;                    ///< min(r_i, r_j) (m)
  // Over all lanes, from evaluate().
  double stored_sum = 0, slip_sum = 0;     ///< J
  double largest_overlap_fraction = 0;     ///< (-), 0 when no lane has a positive one

  /// Overlap / smaller radius of lane k (-), as evaluate() rounds it for largest_overlap_fraction.
  double overlap_fraction(int k) const noexcept { return depth[k] / smaller_radius[k]; }

  /// The particles' arrays as plain components: component c of ball i is [3 i + c], of entry e [3 e + c].
  struct Sources {
    const double* velocity;        ///< m/s
    const double* omega;           ///< rad/s
    const double* mass;            ///< kg
    const double* shear;           ///< per list entry (m)
    bool small_indices;            ///< the particle count fits an int32 (the gathers' ball indices)
    std::size_t balls;             ///< particle count (the lengths of the per-ball arrays)
  };

  /// Completes lanes 0 .. count - 1, whose entry, row, partner, dx .. dz, ri and rj the pair filter
  /// wrote: the velocities, spins, shear (and for Viscous the effective masses) of their balls and
  /// entries. Without branches on the lanes: eight at a time where the target has AVX-512, four where
  /// it has AVX2 only, when from.small_indices holds (g++ does not vectorise the plain loop), else one
  /// at a time. All give the same lanes bit for bit.
  template <bool Viscous>
  void complete(const Sources& from) noexcept {
    const double* __restrict const v = from.velocity;
    const double* __restrict const w = from.omega;
    const double* __restrict const m = from.mass;
    const double* __restrict const hist = from.shear;
    int k = 0;
#if defined(__AVX512F__) && defined(__AVX512VL__)
    // Eight lanes at a time (from.small_indices: the gathers' ball indices fit an int32): the row balls
    // from a window where they lie close together, the other balls' and the entries' x, y, z by
    // xyz_of, eight consecutive entries' shear from plain loads.
    if (from.small_indices)
      for (; k + 8 <= count; k += 8) {
        const __m256i ek = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(entry.data() + k));
        const __m256i ik = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row.data() + k));
        const __m256i jk = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(partner.data() + k));
        NearBalls near;
        const bool rows_near = NearBalls::of(ik, from.balls, near);
        const flat::Triple vi = rows_near ? near.xyz(v) : xyz_of(v, ik), wi = rows_near ? near.xyz(w) : xyz_of(w, ik);
        const flat::Triple vj = xyz_of(v, jk), wj = xyz_of(w, jk);
        _mm512_storeu_pd(vx.data() + k, _mm512_sub_pd(vi.part[0], vj.part[0]));
        _mm512_storeu_pd(vy.data() + k, _mm512_sub_pd(vi.part[1], vj.part[1]));
        _mm512_storeu_pd(vz.data() + k, _mm512_sub_pd(vi.part[2], vj.part[2]));
        _mm512_storeu_pd(wix.data() + k, wi.part[0]);
        _mm512_storeu_pd(wiy.data() + k, wi.part[1]);
        _mm512_storeu_pd(wiz.data() + k, wi.part[2]);
        _mm512_storeu_pd(wjx.data() + k, wj.part[0]);
        _mm512_storeu_pd(wjy.data() + k, wj.part[1]);
        _mm512_storeu_pd(wjz.data() + k, wj.part[2]);
        if constexpr (Viscous) {
          const __m512d mi = rows_near ? near.value(m) : gather8(m, ik), mj = gather8(m, jk);
          _mm512_storeu_pd(meff.data() + k, _mm512_div_pd(_mm512_mul_pd(mi, mj), _mm512_add_pd(mi, mj)));
        }
        const std::uint32_t e0 = entry[k];
        const __m256i consecutive = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(e0)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        const flat::Triple s = _mm256_cmpeq_epi32_mask(ek, consecutive) == 0xff
                                   ? flat::by_component(flat::load(hist + 3 * std::size_t{e0}))
                                   : xyz_of(hist, ek);
        _mm512_storeu_pd(sx.data() + k, s.part[0]);
        _mm512_storeu_pd(sy.data() + k, s.part[1]);
        _mm512_storeu_pd(sz.data() + k, s.part[2]);
      }
#elif defined(__AVX2__) && !defined(__AVX512F__)
    // Four lanes at a time (from.small_indices, as for the eight-lane path): the balls' and the
    // entries' x, y, z by four_lanes.hpp's xyz_of.
    if (from.small_indices)
      for (; k + 4 <= count; k += 4) {
        const std::uint32_t *ik = row.data() + k, *jk = partner.data() + k, *ek = entry.data() + k;
        const four::Xyz vi = four::xyz_of(v, ik), vj = four::xyz_of(v, jk);
        const four::Xyz wi = four::xyz_of(w, ik), wj = four::xyz_of(w, jk), s = four::xyz_of(hist, ek);
        _mm256_storeu_pd(vx.data() + k, _mm256_sub_pd(vi.x, vj.x));
        _mm256_storeu_pd(vy.data() + k, _mm256_sub_pd(vi.y, vj.y));
        _mm256_storeu_pd(vz.data() + k, _mm256_sub_pd(vi.z, vj.z));
        _mm256_storeu_pd(wix.data() + k, wi.x);
        _mm256_storeu_pd(wiy.data() + k, wi.y);
        _mm256_storeu_pd(wiz.data() + k, wi.z);
        _mm256_storeu_pd(wjx.data() + k, wj.x);
        _mm256_storeu_pd(wjy.data() + k, wj.y);
        _mm256_storeu_pd(wjz.data() + k, wj.z);
        if constexpr (Viscous) {
          const __m256d mi = four::value_of(m, ik), mj = four::value_of(m, jk);
          _mm256_storeu_pd(meff.data() + k, _mm256_div_pd(_mm256_mul_pd(mi, mj), _mm256_add_pd(mi, mj)));
        }
        _mm256_storeu_pd(sx.data() + k, s.x);
        _mm256_storeu_pd(sy.data() + k, s.y);
        _mm256_storeu_pd(sz.data() + k, s.z);
      }
#endif
    for (; k < count; ++k) {
      const std::size_t e = entry[k], i = row[k], j = partner[k];
      vx[k] = v[3 * i] - v[3 * j];
      vy[k] = v[3 * i + 1] - v[3 * j + 1];
      vz[k] = v[3 * i + 2] - v[3 * j + 2];
      wix[k] = w[3 * i];
      wiy[k] = w[3 * i + 1];
      wiz[k] = w[3 * i + 2];
      wjx[k] = w[3 * j];
      wjy[k] = w[3 * j + 1];
      wjz[k] = w[3 * j + 2];
      if constexpr (Viscous) meff[k] = m[i] * m[j] / (m[i] + m[j]);
      sx[k] = hist[3 * e];
      sy[k] = hist[3 * e + 1];
      sz[k] = hist[3 * e + 2];
    }
  }

  /// Evaluates every lane with the contact law Law (physics/contact_law.hpp) built from parameters.
  /// ViscousLaw must be parameters.viscous_ratio > 0. Four loops over the lanes, each with at most
  /// one chain of a division and a square root, so that the processor overlaps many lanes' chains:
  /// the distance and its inverse; the geometry and the history's projection (Law::project_motion);
  /// the history's rescaling (Law::history_rescale); the forces (Law::spring_forces). Every value
  /// rounds as in one loop.
  template <bool ViscousLaw, class Law = LinearContactLaw>
  void evaluate(const ContactParameters& parameters, double dt) noexcept {
    const Law law{parameters};  // a local law cannot alias the lanes: the loops vectorise
    for (int k = 0; k < count; ++k) {
      distance[k] = std::sqrt(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]);
      inverse_distance[k] = 1.0 / distance[k];
    }
    for (int k = 0; k < count; ++k) {
      const double dist = distance[k];
      const double inv_dist = inverse_distance[k];
      const double ux = dx[k] * inv_dist, uy = dy[k] * inv_dist, uz = dz[k] * inv_dist;
      const double overlap = ri[k] + rj[k] - dist;
      const double ai = ri[k] - 0.5 * overlap, aj = rj[k] - 0.5 * overlap;
      // Relative velocity of the contact point: v_i - v_j - (a_i w_i + a_j w_j) x n.
      const double ax = ai * wix[k] + aj * wjx[k], ay = ai * wiy[k] + aj * wjy[k], az = ai * wiz[k] + aj * wjz[k];
      ContactLane c{ux,
                    uy,
                    uz,
                    overlap,
                    vx[k] - (ay * uz - az * uy),
                    vy[k] - (az * ux - ax * uz),
                    vz[k] - (ax * uy - ay * ux),
                    0.0,
                    sx[k],
                    sy[k],
                    sz[k]};
      law.project_motion(c, old_length2[k], new_length2[k]);
      nx[k] = ux;
      ny[k] = uy;
      nz[k] = uz;
      depth[k] = overlap;
      smaller_radius[k] = std::min(ri[k], rj[k]);
      arm_i[k] = ai;
      arm_j[k] = aj;
      vx[k] = c.vx;
      vy[k] = c.vy;
      vz[k] = c.vz;
      if constexpr (ViscousLaw) vn[k] = c.vn;
      sx[k] = c.sx;
      sy[k] = c.sy;
      sz[k] = c.sz;
    }
    for (int k = 0; k < count; ++k) {
      const double rescale = Law::history_rescale(old_length2[k], new_length2[k]);
      sx[k] *= rescale;
      sy[k] *= rescale;
      sz[k] *= rescale;
    }
    for (int k = 0; k < count; ++k) {
      const double ux = nx[k], uy = ny[k], uz = nz[k], ai = arm_i[k], aj = arm_j[k];
      ContactLane c{ux, uy, uz, depth[k], vx[k], vy[k], vz[k], meff[k], sx[k], sy[k], sz[k]};
      if constexpr (ViscousLaw) c.vn = vn[k];
      law.template spring_forces<ViscousLaw>(c, dt);
      sx[k] = c.sx;
      sy[k] = c.sy;
      sz[k] = c.sz;
      fx[k] = c.fx;
      fy[k] = c.fy;
      fz[k] = c.fz;
      // Torques of a force g about the two centres: (-a n) x g, with a the centre's lever arm.
      auto torques = [&](double gx, double gy, double gz, Lanes& ix, Lanes& iy, Lanes& iz, Lanes& jx, Lanes& jy,
                         Lanes& jz) {
        const double cx = uy * gz - uz * gy, cy = uz * gx - ux * gz, cz = ux * gy - uy * gx;
        ix[k] = -ai * cx, iy[k] = -ai * cy, iz[k] = -ai * cz;
        jx[k] = -aj * cx, jy[k] = -aj * cy, jz[k] = -aj * cz;
      };
      torques(c.fx, c.fy, c.fz, tix, tiy, tiz, tjx, tjy, tjz);
      if constexpr (ViscousLaw) {
        dfx[k] = c.dx, dfy[k] = c.dy, dfz[k] = c.dz;
        torques(c.dx, c.dy, c.dz, dtix, dtiy, dtiz, dtjx, dtjy, dtjz);
      }
      normal_force[k] = c.normal_force;
      slip[k] = c.slip_energy;
      stored[k] = c.stored_energy;
    }
    // The largest overlap fraction, without a division per lane where every lane has the same
    // smaller radius r: a division by r rounds monotonically, so the largest of the rounded
    // fractions is the largest depth divided by r (and 0 / r = 0 when none is positive).
    double stored_total = 0, slip_total = 0, deepest = 0;
    int mixed = 0;  // a lane's smaller radius differs from lane 0's (or is NaN)
    const double r0 = count > 0 ? smaller_radius[0] : 0.0;
#pragma omp simd reduction(+ : stored_total, slip_total) reduction(max : deepest) reduction(| : mixed)
    for (int k = 0; k < count; ++k) {
      stored_total += stored[k];
      slip_total += slip[k];
      deepest = std::max(deepest, depth[k]);
      mixed |= smaller_radius[k] != r0;
    }
    double largest = 0;
    if (!mixed && count > 0) {
      largest = deepest / r0;
    } else {
#pragma omp simd reduction(max : largest)
      for (int k = 0; k < count; ++k) largest = std::max(largest, depth[k] / smaller_radius[k]);
    }
    stored_sum = stored_total;
    slip_sum = slip_total;
    largest_overlap_fraction = largest;
  }
};

}  // namespace pressdem
