#include "physics/contact_history.hpp"

#include <algorithm>
#include <utility>

namespace pressdem {

std::vector<PairHistoryRecord> pair_history_records(const ParticleStore& particles, const NeighbourList& list) {
  std::vector<PairHistoryRecord> records;
  const auto& nl = list;
  for (std::size_t i = 0; i + 1 < nl.row_offset.size(); ++i)
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e)
      if (nl.shear[e].squaredNorm() > 0.0)
        records.push_back({particles.id[i], particles.id[nl.partner[e]], nl.shear[e]});
  return records;
}

void restore_pair_history(const ParticleStore& particles, NeighbourList& list,
                          const std::vector<PairHistoryRecord>& records) {
  // The records grouped by their lower id, each shear seen from the lower id.
  std::vector<std::vector<std::pair<std::uint32_t, Vec3>>> by_low(particles.next_id);
  for (const PairHistoryRecord& r : records) {
    const bool a_low = r.id_a < r.id_b;
    by_low[a_low ? r.id_a : r.id_b].push_back({a_low ? r.id_b : r.id_a, a_low ? r.shear : Vec3(-r.shear)});
  }
  auto& nl = list;
  for (std::size_t i = 0; i + 1 < nl.row_offset.size(); ++i)
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
      const std::uint32_t a = particles.id[i], b = particles.id[nl.partner[e]];
      for (const auto& [high, shear] : by_low[std::min(a, b)])
        if (high == std::max(a, b)) nl.shear[e] = a < b ? shear : Vec3(-shear);
    }
}

}  // namespace pressdem
