#include "core/neighbour_list.hpp"

#include <algorithm>
#include <numeric>

#include <omp.h>

namespace pressdem {

bool NeighbourList::needs_rebuild(const std::vector<Vec3>& position, double wall_allowance) const {
  if (position.size() != reference_position.size() || rebuilds_ == 0) return true;
  const double limit = 0.5 * skin_ - wall_allowance;
  if (limit <= 0.0) return true;
  const double limit2 = limit * limit;
  const std::size_t n = position.size();
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved)
  for (std::size_t i = 0; i < n; ++i) moved |= (position[i] - reference_position[i]).squaredNorm() > limit2;
  return moved != 0;
}

namespace {
/// Calls visit(j) for every j > i in the 27 cells around particle i's cell, within range.
template <class Visit>
void for_each_candidate(const CellGrid& g, const ParticleStore& p, std::uint32_t i, double skin, Visit&& visit) {
  const std::uint32_t c = g.particle_cell[i];
  const int ix = static_cast<int>(c % g.nx);
  const int iy = static_cast<int>((c / g.nx) % g.ny);
  const int iz = static_cast<int>(c / (static_cast<std::uint32_t>(g.nx) * g.ny));
  const Vec3 xi = p.position[i];
  const double ri = p.radius[i];
  for (int dz = -1; dz <= 1; ++dz) {
    const int z = iz + dz;
    if (z < 0 || z >= g.nz) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      const int y = iy + dy;
      if (y < 0 || y >= g.ny) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = ix + dx;
        if (x < 0 || x >= g.nx) continue;
        const std::size_t cell = (static_cast<std::size_t>(z) * g.ny + y) * g.nx + x;
        for (std::uint32_t k = g.cell_start[cell]; k < g.cell_start[cell + 1]; ++k) {
          const std::uint32_t j = g.cell_particles[k];
          if (j <= i) continue;
          const double range = ri + p.radius[j] + skin;
          if ((p.position[j] - xi).squaredNorm() < range * range) visit(j);
        }
      }
    }
  }
}
}  // namespace

void NeighbourList::build(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  // Remember the old pairs by id before the indices change meaning.
  std::vector<std::uint32_t> old_row_id, old_partner_id;
  std::vector<Vec3> old_shear;
  if (!partner.empty() && !reference_position.empty()) {
    for (std::size_t i = 0; i + 1 < row_offset.size(); ++i)
      for (std::uint32_t e = row_offset[i]; e < row_offset[i + 1]; ++e)
        if (shear[e].squaredNorm() > 0.0) {
          old_row_id.push_back(previous_id_[i]);
          old_partner_id.push_back(previous_id_[partner[e]]);
          old_shear.push_back(shear[e]);
        }
  }

  double max_radius = 0.0;
  for (double r : particles.radius) max_radius = std::max(max_radius, r);
  grid_.build(particles.position, std::max(2.0 * max_radius + skin_, 1e-9));

  std::vector<std::uint32_t> count(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    for_each_candidate(grid_, particles, static_cast<std::uint32_t>(i), skin_, [&](std::uint32_t) { ++c; });
    count[i + 1] = c;
  }
  row_offset.resize(n + 1);
  row_offset[0] = 0;
  for (std::size_t i = 0; i < n; ++i) row_offset[i + 1] = row_offset[i] + count[i + 1];
  partner.resize(row_offset[n]);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t e = row_offset[i];
    for_each_candidate(grid_, particles, static_cast<std::uint32_t>(i), skin_, [&](std::uint32_t j) { partner[e++] = j; });
    std::sort(partner.begin() + row_offset[i], partner.begin() + row_offset[i + 1]);
  }

  reverse_offset.assign(n + 1, 0);
  for (std::uint32_t j : partner) ++reverse_offset[j + 1];
  for (std::size_t j = 0; j < n; ++j) reverse_offset[j + 1] += reverse_offset[j];
  reverse_slot.resize(partner.size());
  std::vector<std::uint32_t> fill(reverse_offset.begin(), reverse_offset.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = row_offset[i]; e < row_offset[i + 1]; ++e) reverse_slot[e] = fill[partner[e]]++;

  shear.assign(partner.size(), Vec3::Zero());
  touching.assign(partner.size(), 1);
  carry_history(particles, old_row_id, old_partner_id, old_shear);
  reference_position = particles.position;
  previous_id_ = particles.id;
  ++rebuilds_;
}

void NeighbourList::carry_history(const ParticleStore& particles, const std::vector<std::uint32_t>& old_row_id,
                                  const std::vector<std::uint32_t>& old_partner_id,
                                  const std::vector<Vec3>& old_shear) {
  if (old_shear.empty()) return;
  // Old pairs grouped by their lower id; the shear is stored as seen from the lower id.
  const std::size_t ids = particles.size();
  std::vector<std::uint32_t> start(ids + 1, 0);
  for (std::size_t k = 0; k < old_shear.size(); ++k)
    if (std::min(old_row_id[k], old_partner_id[k]) < ids) ++start[std::min(old_row_id[k], old_partner_id[k]) + 1];
  for (std::size_t a = 0; a < ids; ++a) start[a + 1] += start[a];
  std::vector<std::uint32_t> high(start.back());
  std::vector<Vec3> shear_low(start.back());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < old_shear.size(); ++k) {
    const std::uint32_t a = old_row_id[k], b = old_partner_id[k];
    const std::uint32_t lo = std::min(a, b);
    if (lo >= ids) continue;
    const std::uint32_t slot = fill[lo]++;
    high[slot] = std::max(a, b);
    shear_low[slot] = a < b ? old_shear[k] : Vec3(-old_shear[k]);
  }
  const std::size_t n = particles.size();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t a = particles.id[i];
    for (std::uint32_t e = row_offset[i]; e < row_offset[i + 1]; ++e) {
      const std::uint32_t b = particles.id[partner[e]];
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      for (std::uint32_t s = start[lo]; s < start[lo + 1]; ++s)
        if (high[s] == hi) {
          shear[e] = a == lo ? shear_low[s] : Vec3(-shear_low[s]);
          break;
        }
    }
  }
}

std::vector<std::uint32_t> NeighbourList::cell_order(const ParticleStore& particles) const {
  double max_radius = 0.0;
  for (double r : particles.radius) max_radius = std::max(max_radius, r);
  CellGrid grid;
  grid.build(particles.position, std::max(2.0 * max_radius + skin_, 1e-9));
  return grid.cell_particles;
}

std::size_t NeighbourList::memory_bytes() const noexcept {
  auto held = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return held(row_offset) + held(partner) + held(shear) + held(reverse_offset) + held(reverse_slot) + held(touching) +
         held(reference_position) + held(previous_id_) + held(grid_.cell_start) + held(grid_.cell_particles) +
         held(grid_.particle_cell);
}

}  // namespace pressdem
