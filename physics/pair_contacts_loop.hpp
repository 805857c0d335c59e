#pragma once
/// The pair loop (ARCHITECTURE.md §5, §10), a template on the contact law: the pair filter
/// (take_touching), the batches' completion and evaluation (physics/pair_batch.hpp) and the booking.
/// Instantiated once per registered law (physics/contact_model_registry.cpp), so that the law's
/// stages inline into the batch's loops.
#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include <omp.h>

#include "physics/contact_law.hpp"
#include "physics/engine_state.hpp"
#include "physics/gather_lanes.hpp"
#include "physics/pair_batch.hpp"

namespace pressdem {

namespace pair_loop {

/// How far ahead of the pair filter the list entries' lines are prefetched (entries): about two
/// batches of touching pairs.
constexpr std::uint32_t kPrefetchEntries = 128;

/// Plain pointers to the arrays of the pair loop, so that its loops keep them in registers (no
/// loop of the pair phase resizes an array).
struct PairArrays {
  const Vec3 *x, *v, *w;
  const double *radius, *mass;
  const std::uint32_t* id;
  Vec3 *force, *torque;
  const std::uint32_t *row, *partner;   ///< per list entry
  Vec3* shear;                          ///< per list entry
  std::uint8_t* touching;               ///< per list entry
  const std::uint32_t* record_of;       ///< per list entry: its record or kNoRecord
  PairTerm* terms;                      ///< per record
  Vec3 *dashpot_force, *dashpot_torque; ///< per particle, viscous model only
  Vec3 *record_dashpot_force, *record_dashpot_torque;  ///< per record, viscous ball-ball law only
};

inline PairArrays pair_arrays(EngineState& engine) noexcept {
  auto& p = engine.particles;
  auto& nl = engine.neighbours;
  return {p.position.data(), p.velocity.data(), p.omega.data(), p.radius.data(), p.mass.data(), p.id.data(),
          p.force.data(),    p.torque.data(),   nl.row.data(),   nl.partner.data(), nl.shear.data(),
          nl.touching.data(), engine.records.of_entry.data(), engine.records.terms.data(), engine.dashpot_force.data(),
          engine.dashpot_torque.data(), engine.records.dashpot_force.data(), engine.records.dashpot_torque.data()};
}

/// The pair filter: appends the list entries from `first` on that touch to batch (entry, row,
/// partner, dx .. dz, ri, rj), in list order, until the batch has no room for N more (or is full)
/// or the entries end at `end`,
/// and returns the first entry not looked at; clears the history and record of the entries that
/// touched and are now apart. N entries at a time (the vector width) while the batch has room for
/// N more, the last fewer than N entries one at a time; all one at a time unless small: the
/// particle count fits an int32 (NearBalls's lane offsets; entry indices travel as 32-bit lanes).
/// Extra: the law's extra history per entry (Law::kExtraHistory), cleared with the shear.
template <bool Viscous, int Extra = 0>
std::uint32_t take_touching(EngineState& engine, std::uint32_t first, std::uint32_t end, [[maybe_unused]] bool small,
                            PairBatch& batch) {
  const auto [x, v, w, radius, mass, id, force, torque, row, partner, shear, touching, record_of, terms,
              dashpot_force, dashpot_torque, record_dashpot_force, record_dashpot_torque] = pair_arrays(engine);
  // A pair found apart that touched before has its history and record cleared.
  auto end_contact = [&](std::uint32_t e) {
    touching[e] = 0;
    shear[e].setZero();
    if constexpr (Extra > 0) std::fill_n(engine.neighbours.extra.data() + std::size_t{Extra} * e, Extra, 0.0);
    if (const std::uint32_t record = record_of[e]; record != kNoRecord) {
      terms[record] = PairTerm{};
      if constexpr (Viscous) {
        record_dashpot_force[record].setZero();
        record_dashpot_torque[record].setZero();
      }
    }
  };
  std::uint32_t e = first;
  // N entries at a time (physics/gather_lanes.hpp; the last group, shorter, by the loop below): the
  // row balls from a window where they lie close together (NearBalls), the other balls' positions
  // and radii by gathers, the squared distance rounded as the loop below rounds it ((dx^2 + dy^2) +
  // dz^2, the last term fused), a compress of the touching ones into the batch (N lanes stored,
  // the ones past the count overwritten later).
  if (small) {
    using namespace lanes;
    const Doubles d;
    const Uint32s du;
    const Uint8s d8;
    const std::uint32_t n = static_cast<std::uint32_t>(hn::Lanes(d));
    const double* const xs = x->data();  // the caller has entries, so balls
    int count = batch.count;  // a local: the lane stores (std::uint32_t) may alias the member (int)
    // Balls of one size (the list knows it from its build): no radius per entry to gather.
    const double common = engine.neighbours.common_radius();
    for (; end - e >= n && count <= PairBatch::kSize - static_cast<int>(n); e += n) {
      const Uint32Vec ek = hn::Iota(du, e), ik = hn::LoadU(du, row + e), jk = hn::LoadU(du, partner + e);
      NearBalls near;
      const bool rows_near = NearBalls::of(ik, engine.particles.size(), near);
      const Xyz xi = rows_near ? near.xyz(xs) : xyz_of(xs, ik), xj = xyz_of(xs, jk);
      const DoubleVec dx = hn::Sub(xi.x, xj.x), dy = hn::Sub(xi.y, xj.y), dz = hn::Sub(xi.z, xj.z);
      const DoubleVec d2 = squared_distance(dx, dy, dz);
      DoubleVec ri = hn::Set(d, common), rj = ri;
      if (common == 0.0) {
        ri = rows_near ? near.value(radius) : value_of(radius, ik);
        rj = value_of(radius, jk);
      }
      const DoubleVec reach = hn::Add(ri, rj);
      const unsigned touches = mask_bits(d, hn::Lt(d2, hn::Mul(reach, reach)));
      if (touches != 0) {  // none touch: most groups of a loose packing (the 2 mm press) store nothing
        const int k = count;
        compress_to(du, batch.entry.data() + k, touches, ek);
        compress_to(du, batch.row.data() + k, touches, ik);
        compress_to(du, batch.partner.data() + k, touches, jk);
        compress_to(d, batch.dx.data() + k, touches, dx);
        compress_to(d, batch.dy.data() + k, touches, dy);
        compress_to(d, batch.dz.data() + k, touches, dz);
        if (common == 0.0) {
          compress_to(d, batch.ri.data() + k, touches, ri);
          compress_to(d, batch.rj.data() + k, touches, rj);
        } else {
          hn::StoreU(ri, d, batch.ri.data() + k);
          hn::StoreU(rj, d, batch.rj.data() + k);
        }
        count += std::popcount(touches);
      }
      const unsigned was = mask_bits(d8, hn::Ne(hn::LoadU(d8, touching + e), hn::Zero(d8)));  // touched before
      for (unsigned ended = was & ~touches; ended; ended &= ended - 1)
        end_contact(e + static_cast<std::uint32_t>(std::countr_zero(ended)));
    }
    batch.count = count;
    // The batch ends where the N-lane groups leave it (with room for fewer than N more), as every
    // build ends it: the batch boundaries, and so the lanes a compiler-vectorised loop over the
    // batch leaves to its scalar remainder, do not depend on how the rest is taken.
    if (e < end && count > PairBatch::kSize - static_cast<int>(n)) return e;
  }
  // One entry at a time, each written to the next lane and counted only if it touches (no branch:
  // rows of a few entries and scattered apart pairs would mispredict one); the squared distance on
  // one Highway lane, rounded as in the N lanes above.
  const hn::CappedTag<double, 1> one;
  for (; e < end && batch.count < PairBatch::kSize; ++e) {
    const std::uint32_t i = row[e], j = partner[e];
    const double reach = radius[i] + radius[j];
    const Vec3 d = x[i] - x[j];
    const double d2 = hn::GetLane(lanes::squared_distance(hn::Set(one, d.x()), hn::Set(one, d.y()), hn::Set(one, d.z())));
    const bool touches = d2 < reach * reach;
    const int k = batch.count;
    batch.entry[k] = e;
    batch.row[k] = i;
    batch.partner[k] = j;
    batch.dx[k] = d.x();
    batch.dy[k] = d.y();
    batch.dz[k] = d.z();
    batch.ri[k] = radius[i];
    batch.rj[k] = radius[j];
    batch.count += touches;
    if (!touches & (touching[e] != 0)) end_contact(e);
  }
  return e;
}

/// The pairs of pair region r with the contact law Law (batch: the calling thread's scratch, s: the
/// region's sums); Observed: tell the observer of every touching pair.
template <class Law, bool Viscous, bool Observed>
void compute_pair_region(EngineState& engine, std::size_t r, PairBatch& batch, BlockSums& s) {
  const std::size_t n = engine.particles.size();
  const double dt = engine.initialised ? engine.config.dt : 0.0;
  const ContactParameters& parameters = engine.config.particle_contact;
  const auto [x, v, w, radius, mass, id, force, torque, row, partner, shear, touching, record_of, terms,
              dashpot_force, dashpot_torque, record_dashpot_force, record_dashpot_torque] = pair_arrays(engine);
  ContactObserver* const observer = engine.observer;
  constexpr int kExtra = Law::kExtraHistory;  // the law's history beyond the shear, per entry
  [[maybe_unused]] ExtraLanesOf<Law, PairBatch::kSize> extra_lanes;
  [[maybe_unused]] double* const extra = engine.neighbours.extra.data();
  const MaterialTable& materials = engine.config.materials;  // read by a law with material pairs only
  [[maybe_unused]] const std::uint32_t* const material = engine.particles.material.data();

  // Batch after batch of the region's touching entries, in list order.
  const std::uint32_t first = engine.neighbours.row_offset[engine.split.region_start[r]];
  const std::size_t region_end = engine.split.region_start[r + 1];
  const std::uint32_t end = engine.neighbours.row_offset[region_end];
  if (first == end) return;  // no entries (and maybe no balls): nothing to clear or to book
  const bool small = n <= static_cast<std::size_t>(INT32_MAX);
  const PairBatch::Sources sources{v->data(), w->data(), mass, shear->data(), small, n};
  // The observer's lane of this region: after the wall blocks' lanes (prepare_wall_contacts).
  [[maybe_unused]] const int lane = static_cast<int>(engine.split.block_count() + r);
  // The list entries stream from memory once a scene outgrows the caches: their lines are asked
  // for kPrefetchEntries entries ahead of the pair filter, which the hardware's prefetchers alone
  // do not reach in time (ARCHITECTURE.md §10). Sixteen entries at a time: one line
  // of partners and of rows, six of shears, and a quarter of a line of touching flags.
  std::uint32_t fetched = first;  // the entries before it were asked for
  for (std::uint32_t e = first; e < end;) {
    batch.count = 0;
    for (const std::uint32_t ahead = std::min<std::uint32_t>(e + kPrefetchEntries, end); fetched < ahead; fetched += 16) {
      __builtin_prefetch(partner + fetched);
      __builtin_prefetch(row + fetched);
      if ((fetched & 63) < 16) __builtin_prefetch(touching + fetched, 1);  // once per 64 entries' line
      for (int line = 0; line < 6; ++line) __builtin_prefetch(shear[fetched].data() + 8 * line, 1);  // 16 entries' 384 bytes
    }
    e = take_touching<Viscous, kExtra>(engine, e, end, small, batch);
    const int lanes = batch.count;
    if (lanes == 0) continue;
    batch.complete<Viscous>(sources);
    if constexpr (kExtra > 0) extra_lanes.template gather_from<kExtra>(extra, batch.entry.data(), lanes);
    if constexpr (Law::kRollingSpring)
      for (int k = 0; k < lanes; ++k) {  // I_r = 1 / (1 / (I_i + m_i r_i^2) + 1 / (I_j + m_j r_j^2))
        const std::uint32_t i = batch.row[k], j = batch.partner[k];
        const double* const inv_inertia = engine.particles.inv_inertia.data();
        const double about_i = 1.0 / inv_inertia[i] + mass[i] * radius[i] * radius[i];
        const double about_j = 1.0 / inv_inertia[j] + mass[j] * radius[j] * radius[j];
        extra_lanes.rolling_inertia[k] = about_i * about_j / (about_i + about_j);
      }
    if constexpr (Law::kMaterialPairs)
      for (int k = 0; k < lanes; ++k) batch.kind[k] = materials.pair_kind(material[batch.row[k]], material[batch.partner[k]]);
    batch.evaluate<Viscous, Law>(parameters, dt, &extra_lanes, materials.pair.data());
    s.spring += batch.stored_sum;
    s.slip += batch.slip_sum;
    if constexpr (kExtra > 0) {
      // The sum in a register, lane after lane as before: through memory, each addition would wait
      // on the store of the one before (s may alias the history).
      double dissipated = s.dissipated;
      extra_lanes.template scatter_to<kExtra>(extra, batch.entry.data(), lanes);
      for (int k = 0; k < lanes; ++k) dissipated += extra_lanes.dissipated[k];
      s.dissipated = dissipated;
    }
    if (batch.largest_overlap_fraction > s.overlap) {  // the first lane with the largest overlap
      int k = 0;
      while (k + 1 < lanes && batch.overlap_fraction(k) != batch.largest_overlap_fraction) ++k;
      s.overlap = batch.largest_overlap_fraction;
      s.overlap_a = id[batch.row[k]];
      s.overlap_b = id[batch.partner[k]];
      s.overlap_wall = -1;
    }
    // Books the lanes in list order: the row's share onto its own force and torque, the partner's
    // share onto the partner when it lies in this region, else into the entry's record (summed in
    // the gather).
    for (int k = 0; k < lanes; ++k) {
      const std::uint32_t i = batch.row[k], e = batch.entry[k], j = batch.partner[k];
      shear[e] = Vec3(batch.sx[k], batch.sy[k], batch.sz[k]);
      touching[e] = 1;
      const Vec3 fk(batch.fx[k], batch.fy[k], batch.fz[k]);
      const Vec3 tj(batch.tjx[k], batch.tjy[k], batch.tjz[k]);
      // Only an entry whose partner lies past the region has a record: its index is read only
      // then, so the loop does not stream the record indices of the entries inside the region.
      const bool inside = j < region_end;
      const std::uint32_t record = inside ? kNoRecord : record_of[e];
      if (inside) {
        force[j] -= fk;
        torque[j] += tj;
      } else {
        terms[record] = {fk, tj};
      }
      force[i] += fk;
      torque[i] += Vec3(batch.tix[k], batch.tiy[k], batch.tiz[k]);
      if constexpr (Viscous) {
        const Vec3 dfk(batch.dfx[k], batch.dfy[k], batch.dfz[k]);
        const Vec3 dtj(batch.dtjx[k], batch.dtjy[k], batch.dtjz[k]);
        if (inside) {
          dashpot_force[j] -= dfk;
          dashpot_torque[j] += dtj;
        } else {
          record_dashpot_force[record] = dfk;
          record_dashpot_torque[record] = dtj;
        }
        dashpot_force[i] += dfk;
        dashpot_torque[i] += Vec3(batch.dtix[k], batch.dtiy[k], batch.dtiz[k]);
      }
    }
    if constexpr (Observed)
      observer->on_pairs(lane, {lanes, batch.row.data(), batch.partner.data(), x, batch.arm_i.data(), batch.nx.data(),
                                batch.ny.data(), batch.nz.data(), batch.normal_force.data(), batch.slip.data()});
  }
}

}  // namespace pair_loop

/// The pairs of pair region r by the calling thread with the contact law Law: instantiates the
/// loop for the law's viscous form and the observer (ContactModel::pair_region,
/// physics/contact_model_loops.hpp).
template <class Law>
void pair_contacts_of_region_as(EngineState& engine, std::size_t r) {
  using pair_loop::compute_pair_region;
  const bool observed = engine.initialised && engine.observer != nullptr;
  PairBatch& batch = engine.pair_contacts.batches[omp_get_thread_num()];
  BlockSums& s = engine.pair_contacts.sums[r];
  if (engine.config.particle_contact.viscous_ratio > 0.0) {
    if (observed) compute_pair_region<Law, true, true>(engine, r, batch, s);
    else compute_pair_region<Law, true, false>(engine, r, batch, s);
  } else {
    if (observed) compute_pair_region<Law, false, true>(engine, r, batch, s);
    else compute_pair_region<Law, false, false>(engine, r, batch, s);
  }
}

}  // namespace pressdem
