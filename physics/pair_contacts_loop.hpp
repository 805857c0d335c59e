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
#include "physics/flat_components.hpp"
#include "physics/four_lanes.hpp"
#include "physics/pair_batch.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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
/// partner, dx .. dz, ri, rj), in list order, until the batch has no room for one more group of
/// entries (eight with AVX-512, four with AVX2, one otherwise) or the entries end at `end`, and
/// returns the first entry not looked at; clears the history and record of the entries that
/// touched and are now apart. Eight entries at a time with AVX-512, four with AVX2 only, one at a
/// time otherwise or unless small: the particle count fits an int32 (the AVX-512 gathers' ball
/// indices; entry indices travel as 32-bit lanes, any uint32 value).
template <bool Viscous>
std::uint32_t take_touching(EngineState& engine, std::uint32_t first, std::uint32_t end, [[maybe_unused]] bool small,
                            PairBatch& batch) {
  const auto [x, v, w, radius, mass, id, force, torque, row, partner, shear, touching, record_of, terms,
              dashpot_force, dashpot_torque, record_dashpot_force, record_dashpot_torque] = pair_arrays(engine);
  // A pair found apart that touched before has its history and record cleared.
  auto end_contact = [&](std::uint32_t e) {
    touching[e] = 0;
    shear[e].setZero();
    if (const std::uint32_t record = record_of[e]; record != kNoRecord) {
      terms[record] = PairTerm{};
      if constexpr (Viscous) {
        record_dashpot_force[record].setZero();
        record_dashpot_torque[record].setZero();
      }
    }
  };
  std::uint32_t e = first;
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__)
  // Eight entries at a time (the last group masked): the row balls from a window where they lie
  // close together (NearBalls), the other balls' positions by xyz_of and radii by gathers, the
  // squared distance rounded as the scalar loop below rounds it ((dx^2 + dy^2) + dz^2, the last term
  // fused), a compress of the touching ones into the batch (eight lanes stored, the ones past the
  // count overwritten later).
  if (small) {
    const double* const xs = x->data();  // the caller has entries, so balls
    for (; e < end && batch.count <= PairBatch::kSize - 8; e += 8) {
      const __mmask8 lanes = end - e >= 8 ? 0xff : static_cast<__mmask8>((1u << (end - e)) - 1u);
      const __m256i ek = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(e)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
      const __m256i ik = _mm256_maskz_loadu_epi32(lanes, row + e), jk = _mm256_maskz_loadu_epi32(lanes, partner + e);
      auto at = [lanes](const double* base, __m256i index) { return gather8(base, index, lanes); };
      NearBalls near;
      const bool rows_near = lanes == 0xff && NearBalls::of(ik, engine.particles.size(), near);
      constexpr int kNearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;  // explicit rounding: never fused
      const flat::Triple xi = rows_near ? near.xyz(xs) : xyz_of(xs, ik), xj = xyz_of(xs, jk);  // masked lanes: ball 0
      const __m512d dx = _mm512_sub_pd(xi.part[0], xj.part[0]);
      const __m512d dy = _mm512_sub_pd(xi.part[1], xj.part[1]);
      const __m512d dz = _mm512_sub_pd(xi.part[2], xj.part[2]);
      const __m512d dxy = _mm512_maskz_add_round_pd(0xff, _mm512_maskz_mul_round_pd(0xff, dx, dx, kNearest),
                                                     _mm512_maskz_mul_round_pd(0xff, dy, dy, kNearest), kNearest);
      const __m512d d2 = _mm512_fmadd_pd(dz, dz, dxy);
      const __m512d ri = rows_near ? near.value(radius) : at(radius, ik), rj = at(radius, jk);
      const __m512d reach = _mm512_add_pd(ri, rj);
      const __mmask8 touches = _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
      const int k = batch.count;
      auto keep32 = [touches, k](std::array<std::uint32_t, PairBatch::kSize>& lane, __m256i value) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(lane.data() + k), _mm256_maskz_compress_epi32(touches, value));
      };
      auto keep64 = [touches, k](PairBatch::Lanes& lane, __m512d value) {
        _mm512_storeu_pd(lane.data() + k, _mm512_maskz_compress_pd(touches, value));
      };
      keep32(batch.entry, ek);
      keep32(batch.row, ik);
      keep32(batch.partner, jk);
      keep64(batch.dx, dx);
      keep64(batch.dy, dy);
      keep64(batch.dz, dz);
      keep64(batch.ri, ri);
      keep64(batch.rj, rj);
      batch.count += std::popcount(static_cast<unsigned>(touches));
      const __m128i was = _mm_maskz_loadu_epi8(lanes, touching + e);
      for (unsigned ended = _mm_cmpneq_epi8_mask(was, _mm_setzero_si128()) & ~touches & lanes; ended; ended &= ended - 1)
        end_contact(e + static_cast<std::uint32_t>(std::countr_zero(ended)));
    }
    return std::min(e, end);
  }
#elif defined(__AVX2__) && !defined(__AVX512F__)
  // Four entries at a time (the last group's missing lanes read ball 0 and are masked off): the
  // balls' positions by four_lanes.hpp's xyz_of, the squared distance rounded as the plain loop below
  // rounds it ((dx^2 + dy^2) + dz^2, the last term fused), the touching ones compressed into the
  // batch (four lanes stored, the ones past the count overwritten later). The partners' position
  // and radius lines are requested 64 entries ahead (the 2 mm press's pair contacts, alternating
  // runs with and without: ARCHITECTURE.md §10).
  if (small) {
    constexpr std::uint32_t kPrefetchAhead = 64;
    const double* const xs = x->data();  // the caller has entries, so balls
    int count = batch.count;  // a local: the lane stores (std::uint32_t) may alias the member (int)
    for (; e < end && count <= PairBatch::kSize - 4; e += 4) {
      const std::uint32_t lanes = std::min<std::uint32_t>(4, end - e);
      const __m128i lane_mask = _mm_cmpgt_epi32(_mm_set1_epi32(static_cast<int>(lanes)), _mm_setr_epi32(0, 1, 2, 3));
      const __m128i ek = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(e)), _mm_setr_epi32(0, 1, 2, 3));
      auto indices = [&](const std::uint32_t* from) {  // masked lanes: ball 0
        return _mm_maskload_epi32(reinterpret_cast<const int*>(from + e), lane_mask);
      };
      const __m128i i4 = indices(row), j4 = indices(partner);
      if (e + kPrefetchAhead + 4 <= end)  // the partners' lines, ahead of their loads
        for (std::uint32_t a = 0; a < 4; ++a) {
          const std::uint32_t j = partner[e + kPrefetchAhead + a];
          __builtin_prefetch(xs + 3 * std::size_t{j});
          __builtin_prefetch(radius + j);
        }
      alignas(16) std::uint32_t ik[4], jk[4];  // whole-vector stores, so the lane loads below forward
      _mm_store_si128(reinterpret_cast<__m128i*>(ik), i4);
      _mm_store_si128(reinterpret_cast<__m128i*>(jk), j4);
      const four::Xyz xi = four::xyz_of(xs, ik), xj = four::xyz_of(xs, jk);
      const __m256d dx = _mm256_sub_pd(xi.x, xj.x), dy = _mm256_sub_pd(xi.y, xj.y), dz = _mm256_sub_pd(xi.z, xj.z);
      const __m256d d2 = four::squared_norm(dx, dy, dz);
      const __m256d ri = four::value_of(radius, ik), rj = four::value_of(radius, jk);
      const __m256d reach = _mm256_add_pd(ri, rj);
      const unsigned touches = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ))) &
                               ((1u << lanes) - 1u);
      if (touches != 0) {  // none touch: most groups of a loose packing (the 2 mm press) store nothing
        const int k = count;
        four::compress_store(batch.entry.data() + k, touches, ek);
        four::compress_store(batch.row.data() + k, touches, i4);
        four::compress_store(batch.partner.data() + k, touches, j4);
        four::compress_store(batch.dx.data() + k, touches, dx);
        four::compress_store(batch.dy.data() + k, touches, dy);
        four::compress_store(batch.dz.data() + k, touches, dz);
        four::compress_store(batch.ri.data() + k, touches, ri);
        four::compress_store(batch.rj.data() + k, touches, rj);
        count += std::popcount(touches);
      }
      unsigned was = 0;  // bit per lane: the entry touched in the previous step
      if (lanes == 4) {
        std::uint32_t bytes;
        std::memcpy(&bytes, touching + e, sizeof bytes);
        const __m128i apart = _mm_cmpeq_epi8(_mm_cvtsi32_si128(static_cast<int>(bytes)), _mm_setzero_si128());
        was = ~static_cast<unsigned>(_mm_movemask_epi8(apart)) & 0xfu;
      } else {
        for (std::uint32_t lane = 0; lane < lanes; ++lane) was |= static_cast<unsigned>(touching[e + lane] != 0) << lane;
      }
      for (unsigned ended = was & ~touches; ended; ended &= ended - 1)
        end_contact(e + static_cast<std::uint32_t>(std::countr_zero(ended)));
    }
    batch.count = count;
    return std::min(e, end);
  }
#endif
  // One entry at a time, each written to the next lane and counted only if it touches (no branch:
  // rows of a few entries and scattered apart pairs would mispredict one).
  for (; e < end && batch.count < PairBatch::kSize; ++e) {
    const std::uint32_t i = row[e], j = partner[e];
    const double reach = radius[i] + radius[j];
    const Vec3 d = x[i] - x[j];
    const bool touches = d.squaredNorm() < reach * reach;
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
    e = take_touching<Viscous>(engine, e, end, small, batch);
    const int lanes = batch.count;
    if (lanes == 0) continue;
    batch.complete<Viscous>(sources);
    batch.evaluate<Viscous, Law>(parameters, dt);
    s.spring += batch.stored_sum;
    s.slip += batch.slip_sum;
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
