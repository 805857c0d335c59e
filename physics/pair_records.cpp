#include "physics/pair_records.hpp"

#include <algorithm>
#include <array>

#include "physics/engine_state.hpp"

namespace pressdem {

void index_cross_region_records(EngineState& engine) {
  const auto& nl = engine.neighbours;
  const std::size_t n = engine.particles.size();
  LargeArray<std::uint32_t>& offset = engine.records.offset;
  offset.assign(n + 1, 0);
  // Per region: one past its farthest partner in a later region (0: none), as a storage slot.
  std::array<std::size_t, kPairRegions> reach{};
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < kPairRegions; ++r) {
    const std::size_t region_end = engine.split.region_start[r + 1];
    for (std::size_t i = engine.split.region_start[r]; i < region_end; ++i)
      for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e)
        if (const std::uint32_t j = nl.partner[e]; j >= region_end) {
#pragma omp atomic
          ++offset[j + 1];
          reach[r] = std::max<std::size_t>(reach[r], j + 1);
        }
  }
  for (std::size_t j = 0; j < n; ++j) offset[j + 1] += offset[j];
  engine.records.balls.clear();
  for (std::size_t j = 0; j < n; ++j)
    if (offset[j] != offset[j + 1]) engine.records.balls.push_back(static_cast<std::uint32_t>(j));
  // Per block: its balls with records (the gather visits only those), and the regions that write to
  // its balls (the region it lies in, and every earlier region with a partner at or past the
  // block's start).
  const std::size_t blocks = engine.split.block_count();
  engine.records.ball_start.assign(blocks + 1, 0);
  engine.records.block_regions.assign(blocks, RegionSpan{});
  std::size_t c = 0;
  std::uint32_t region = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t begin = engine.split.block_start[b], end = engine.split.block_start[b + 1];
    while (c < engine.records.balls.size() && engine.records.balls[c] < end) ++c;
    engine.records.ball_start[b + 1] = static_cast<std::uint32_t>(c);
    while (engine.split.region_first_block[region + 1] <= b) ++region;
    RegionSpan& span = engine.records.block_regions[b];
    span.first = span.last = region;
    for (std::uint32_t r = 0; r < region; ++r)
      if (reach[r] > begin) {
        span.first = r;
        break;
      }
  }
  // A partner's reverse list runs in increasing row order, so the rows of earlier regions come
  // first: the k-th slot of j's reverse list is j's k-th record.
  resize_touched(engine.records.of_entry, nl.pair_count());
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < kPairRegions; ++r) {
    const std::size_t region_end = engine.split.region_start[r + 1];
    for (std::size_t i = engine.split.region_start[r]; i < region_end; ++i)
      for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
        const std::uint32_t j = nl.partner[e];
        engine.records.of_entry[e] = j >= region_end ? offset[j] + (nl.reverse_slot[e] - nl.reverse_offset[j]) : kNoRecord;
      }
  }
  resize_touched(engine.records.terms, offset[n]);
  if (engine.config.particle_contact.viscous_ratio > 0.0) {
    resize_touched(engine.records.dashpot_force, offset[n]);
    resize_touched(engine.records.dashpot_torque, offset[n]);
  }
}

void gather_records(EngineState& engine, std::size_t b, bool dashpots) {
  auto& p = engine.particles;
  const Vec3 g = engine.config.gravity;
  // Gravity and the records are added in the order of a ball without records (force + m g, then
  // the records).
  for (std::uint32_t c = engine.records.ball_start[b]; c < engine.records.ball_start[b + 1]; ++c) {
    const std::uint32_t i = engine.records.balls[c];
    Vec3 f = p.force[i] + p.mass[i] * g;
    Vec3 tq = p.torque[i];
    for (std::uint32_t k = engine.records.offset[i]; k < engine.records.offset[i + 1]; ++k) {  // zero when apart
      const PairTerm& t = engine.records.terms[k];
      f -= t.force;
      tq += t.partner_torque;
    }
    p.force[i] = f;
    p.torque[i] = tq;
    if (dashpots) {
      Vec3 fd = engine.dashpot_force[i], md = engine.dashpot_torque[i];
      for (std::uint32_t k = engine.records.offset[i]; k < engine.records.offset[i + 1]; ++k) {
        fd -= engine.records.dashpot_force[k];
        md += engine.records.dashpot_torque[k];
      }
      engine.dashpot_force[i] = fd;
      engine.dashpot_torque[i] = md;
    }
  }
}

}  // namespace pressdem
