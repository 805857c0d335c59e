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

#include "core/thread_scratch.hpp"
#include "physics/contact_law.hpp"
#include "physics/extra_history_lanes.hpp"
#include "physics/gather_lanes.hpp"
#include "physics/material_table.hpp"
#include "physics/rolling_resistance.hpp"

namespace pressdem {

/// One per thread, side by side, each on pages of its own (core/thread_scratch.hpp).
struct alignas(kThreadScratchAlignment) PairBatch {
  static constexpr int kSize = 64;
  using Lanes = std::array<double, kSize>;

  int count = 0;
  std::array<std::uint32_t, kSize> row;      ///< list row (particle i) of each lane
  std::array<std::uint32_t, kSize> partner;  ///< its partner (particle j)
  std::array<std::uint32_t, kSize> entry;    ///< list entry of each lane
  std::array<std::uint32_t, kSize> kind;     ///< its material pair (MaterialTable::pair_kind), Law::kMaterialPairs only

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
  Lanes vn;                                ///< normal rate (v_i - v_j).n at the contact (m/s), viscous law or Law::kReadsNormalRate only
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
    bool small_indices;            ///< the particle count fits an int32 (NearBalls's lane offsets)
    std::size_t balls;             ///< particle count (the lengths of the per-ball arrays)
  };

  /// Completes lanes 0 .. count - 1, whose entry, row, partner, dx .. dz, ri and rj the pair filter
  /// wrote: the velocities, spins, shear (and for Viscous the effective masses) of their balls and
  /// entries. Without branches on the lanes: N at a time (the vector width) when from.small_indices
  /// holds (g++ does not vectorise the plain loop), the rest one at a time. Both give the same lanes
  /// bit for bit.
  template <bool Viscous>
  void complete(const Sources& from) noexcept {
    const double* __restrict const v = from.velocity;
    const double* __restrict const w = from.omega;
    const double* __restrict const m = from.mass;
    const double* __restrict const hist = from.shear;
    int k = 0;
    // N lanes at a time (from.small_indices: NearBalls's offsets fit an int32; physics/gather_lanes.hpp):
    // the row balls from a window where they lie close together, the other balls' and the entries'
    // x, y, z by gathers, N consecutive entries' shear from plain loads.
    if (from.small_indices) {
      using namespace lanes;
      const Doubles d;
      const Uint32s du;
      const int n = static_cast<int>(hn::Lanes(d));
      for (; k + n <= count; k += n) {
        const Uint32Vec ek = hn::LoadU(du, entry.data() + k), ik = hn::LoadU(du, row.data() + k);
        const Uint32Vec jk = hn::LoadU(du, partner.data() + k);
        NearBalls near;
        const bool rows_near = NearBalls::of(ik, from.balls, near);
        const Xyz vi = rows_near ? near.xyz(v) : xyz_of(v, ik), wi = rows_near ? near.xyz(w) : xyz_of(w, ik);
        const Xyz vj = xyz_of(v, jk), wj = xyz_of(w, jk);
        hn::StoreU(hn::Sub(vi.x, vj.x), d, vx.data() + k);
        hn::StoreU(hn::Sub(vi.y, vj.y), d, vy.data() + k);
        hn::StoreU(hn::Sub(vi.z, vj.z), d, vz.data() + k);
        hn::StoreU(wi.x, d, wix.data() + k);
        hn::StoreU(wi.y, d, wiy.data() + k);
        hn::StoreU(wi.z, d, wiz.data() + k);
        hn::StoreU(wj.x, d, wjx.data() + k);
        hn::StoreU(wj.y, d, wjy.data() + k);
        hn::StoreU(wj.z, d, wjz.data() + k);
        if constexpr (Viscous) {
          const DoubleVec mi = rows_near ? near.value(m) : value_of(m, ik), mj = value_of(m, jk);
          hn::StoreU(hn::Div(hn::Mul(mi, mj), hn::Add(mi, mj)), d, meff.data() + k);
        }
        const std::uint32_t e0 = entry[k];
        Xyz s;
        if (hn::AllTrue(du, hn::Eq(ek, hn::Iota(du, e0)))) hn::LoadInterleaved3(d, hist + 3 * std::size_t{e0}, s.x, s.y, s.z);
        else s = xyz_of(hist, ek);
        hn::StoreU(s.x, d, sx.data() + k);
        hn::StoreU(s.y, d, sy.data() + k);
        hn::StoreU(s.z, d, sz.data() + k);
      }
    }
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
  /// rounds as in one loop. A law with extra history (Law::kExtraHistory > 0) reads and writes it
  /// in `extra`, lane by lane, with the work it dissipated. A law with material pairs
  /// (Law::kMaterialPairs) takes lane k's parameters from table[kind[k]] instead.
  template <bool ViscousLaw, class Law = LinearContactLaw>
  void evaluate(const ContactParameters& parameters, double dt,
                [[maybe_unused]] ExtraLanesOf<Law, kSize>* __restrict__ extra = nullptr,
                [[maybe_unused]] const ContactParameters* __restrict__ table = nullptr) noexcept {
    const Law uniform{parameters};  // a local law cannot alias the lanes: the loops vectorise
    const Law& law = uniform;       // the first stages read no parameter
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
      if constexpr (ViscousLaw || Law::kReadsNormalRate) vn[k] = c.vn;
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
    // The law's extra history lanes are another object than the batch's, which g++ cannot prove (it
    // would test every pair of arrays at run time, beyond its limit of ten): no lane depends on another.
#pragma GCC ivdep
    for (int k = 0; k < count; ++k) {
      [[maybe_unused]] Law paired;
      const Law& law = lane_law(uniform, table, kind[k], paired);
      const double ux = nx[k], uy = ny[k], uz = nz[k], ai = arm_i[k], aj = arm_j[k];
      ContactLane c{ux, uy, uz, depth[k], vx[k], vy[k], vz[k], meff[k], sx[k], sy[k], sz[k]};
      c.effective_radius = ri[k] * rj[k] / (ri[k] + rj[k]);  // read by Hertz laws only
      if constexpr (ViscousLaw || Law::kReadsNormalRate) c.vn = vn[k];
      if constexpr (Law::kExtraHistory > 0) extra->template load<Law::kExtraHistory>(k, c);
      law.template spring_forces<ViscousLaw>(c, dt);
      if constexpr (Law::kExtraHistory > 0) extra->template store<Law::kExtraHistory>(k, c);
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
      if constexpr (Law::kRollingSpring) {  // the EPSD rolling torque on i; j gets its opposite
        constexpr int h = Law::kRollingHistory;
        const double kn_now = law.normal_stiffness_at(depth[k], c.effective_radius);
        double kn_before = kn_now;
        if constexpr (Law::kReadsNormalRate) kn_before = law.normal_stiffness_at(depth[k] + c.vn * dt, c.effective_radius);
        const EpsdContact contact{ux, uy, uz, c.effective_radius, c.normal_force, kn_now, kn_before,
                                  law.rolling_friction, law.rolling_damping, extra->rolling_inertia[k]};
        double mx, my, mz, spring, dissipated;
        epsd_rolling_torque(wix[k] - wjx[k], wiy[k] - wjy[k], wiz[k] - wjz[k], contact, dt, extra->history[h][k],
                            extra->history[h + 1][k], extra->history[h + 2][k], mx, my, mz, spring, dissipated);
        tix[k] += mx, tiy[k] += my, tiz[k] += mz;
        tjx[k] -= mx, tjy[k] -= my, tjz[k] -= mz;
        c.slip_energy += dissipated;
        c.stored_energy += spring;
      } else if constexpr (Law::kRollingTorque) {  // the rolling torque on i; j gets its opposite
        constexpr int h = Law::kRollingHistory;
        double mx, my, mz, work;
        constant_rolling_torque(wix[k] - wjx[k], wiy[k] - wjy[k], wiz[k] - wjz[k], c.effective_radius, c.normal_force,
                                law.rolling_friction, dt, extra->history[h][k], extra->history[h + 1][k],
                                extra->history[h + 2][k], mx, my, mz, work);
        tix[k] += mx, tiy[k] += my, tiz[k] += mz;
        tjx[k] -= mx, tjy[k] -= my, tjz[k] -= mz;
        c.slip_energy += work;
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
