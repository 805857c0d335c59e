#include "core/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>

#include <omp.h>

#include "core/counting_sort.hpp"

namespace pressdem {

bool NeighbourList::needs_rebuild(std::span<const Vec3> position, double wall_allowance) const {
  if (position.size() != reference_position.size()) return true;
  const std::size_t n = position.size();
  double moved2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : moved2)
  for (std::size_t i = 0; i < n; ++i) moved2 = std::max(moved2, (position[i] - reference_position[i]).squaredNorm());
  return moved_too_far(moved2, wall_allowance);
}

namespace {
/// Appends to `out` every j > i within r_i + r_j + skin of particle i, searching the 27 cells around
/// i's cell; positions and radii are read in cell order (`cell_x`, `cell_r`), contiguous per x-run of
/// three cells. The partners come out sorted by index. g is numbered as a raster (band_cells 0).
void append_partners(const CellGrid& g, std::span<const Vec3> cell_x, std::span<const double> cell_r,
                     const Vec3& xi, double ri, std::uint32_t i, double skin, std::vector<std::uint32_t>& out) {
  const std::size_t first = out.size();
  const std::uint32_t c = g.particle_cell[i];
  const int ix = static_cast<int>(c % g.nx);
  const int iy = static_cast<int>((c / g.nx) % g.ny);
  const int iz = static_cast<int>(c / (static_cast<std::uint32_t>(g.nx) * g.ny));
  const int x0 = std::max(ix - 1, 0), x1 = std::min(ix + 1, g.nx - 1);
  for (int z = std::max(iz - 1, 0); z <= std::min(iz + 1, g.nz - 1); ++z)
    for (int y = std::max(iy - 1, 0); y <= std::min(iy + 1, g.ny - 1); ++y) {
      const std::size_t row = (static_cast<std::size_t>(z) * g.ny + y) * g.nx;
      const std::uint32_t begin = g.cell_start[row + x0], end = g.cell_start[row + x1 + 1];
      // Without a branch per candidate (about half of them pass, unpredictably): every candidate is
      // written, the end advances only past the ones in range.
      std::size_t size = out.size();
      out.resize(size + (end - begin));
      std::uint32_t* const slot = out.data();
      for (std::uint32_t k = begin; k < end; ++k) {
        const double range = ri + cell_r[k] + skin;
        const std::uint32_t j = g.cell_particles[k];
        slot[size] = j;
        size += static_cast<std::size_t>(((cell_x[k] - xi).squaredNorm() < range * range) & (j > i));
      }
      out.resize(size);
    }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}
}  // namespace

void NeighbourList::build(const ParticleStore& particles) {
  const std::size_t n = particles.size();
  // Remember the old pairs by id before the indices change meaning.
  old_row_id_.clear();
  old_partner_id_.clear();
  old_shear_.clear();
  old_extra_.clear();
  const std::size_t width = static_cast<std::size_t>(extra_width_);
  if (!partner.empty() && !reference_position.empty()) {
    for (std::size_t i = 0; i + 1 < row_offset.size(); ++i)
      for (std::uint32_t e = row_offset[i]; e < row_offset[i + 1]; ++e)
        if (shear[e].squaredNorm() > 0.0 || (width > 0 && has_history(e))) {
          old_row_id_.push_back(previous_id_[i]);
          old_partner_id_.push_back(previous_id_[partner[e]]);
          old_shear_.push_back(shear[e]);
          for (std::size_t c = 0; c < width; ++c) old_extra_.push_back(extra[width * e + c]);
        }
  }

  double max_radius = 0.0, min_radius = INFINITY;
  for (double r : particles.radius) max_radius = std::max(max_radius, r), min_radius = std::min(min_radius, r);
  common_radius_ = n > 0 && min_radius == max_radius ? max_radius : 0.0;
  grid_.build(particles.position, std::max(2.0 * max_radius + skin_, 1e-9));
  cell_position_.resize(n);
  cell_radius_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) {
    cell_position_[k] = particles.position[grid_.cell_particles[k]];
    cell_radius_[k] = particles.radius[grid_.cell_particles[k]];
  }

  // One search per particle: each thread fills the rows of its contiguous share into its own
  // buffer, then the buffers are copied into place (the rows do not depend on the thread count).
  row_offset.resize(n + 1);
  row_offset[0] = 0;
  const int threads = omp_get_max_threads();
  if (thread_partners_.size() < static_cast<std::size_t>(threads)) thread_partners_.resize(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    const std::size_t begin = n * t / team, end = n * (t + 1) / team;
    // The thread's buffer is moved into a local vector for the search: the vectors of
    // thread_partners_ lie side by side, and resizing them in place from several threads would make
    // their cores pass the shared cache line back and forth (false sharing) at every x-run.
    std::vector<std::uint32_t> mine = std::move(thread_partners_[t]);
    mine.clear();
    for (std::size_t i = begin; i < end; ++i) {
      const std::size_t before = mine.size();
      append_partners(grid_, cell_position_, cell_radius_, particles.position[i], particles.radius[i],
                      static_cast<std::uint32_t>(i), skin_, mine);
      row_offset[i + 1] = static_cast<std::uint32_t>(mine.size() - before);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < n; ++i) row_offset[i + 1] += row_offset[i];
      resize_touched(partner, row_offset[n]);
      resize_touched(row, row_offset[n]);
      resize_touched(shear, row_offset[n]);
      resize_touched(touching, row_offset[n]);
      if (width > 0) resize_touched(extra, width * row_offset[n]);
    }
    const std::ptrdiff_t first = row_offset[begin], last = row_offset[end];
    std::copy(mine.begin(), mine.end(), partner.begin() + first);
    for (std::size_t i = begin; i < end; ++i)
      std::fill(row.begin() + row_offset[i], row.begin() + row_offset[i + 1], static_cast<std::uint32_t>(i));
    std::fill(shear.begin() + first, shear.begin() + last, Vec3::Zero());
    if (width > 0)
      std::fill(extra.begin() + static_cast<std::ptrdiff_t>(width) * first,
                extra.begin() + static_cast<std::ptrdiff_t>(width) * last, 0.0);
    std::fill(touching.begin() + first, touching.begin() + last, std::uint8_t{1});
    thread_partners_[t] = std::move(mine);  // its capacity serves the next build
  }

  resize_touched(reverse_slot, partner.size());
  counting_sort(partner.size(), n, reverse_offset, [&](std::size_t e) { return partner[e]; },
                [&](std::size_t e, std::uint32_t slot) { reverse_slot[e] = slot; });

  carry_history(particles);
  reference_position.resize(n);
  previous_id_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    reference_position[i] = particles.position[i];
    previous_id_[i] = particles.id[i];
  }
  // The next build gathers the pairs with a shear history and groups them by id (carry_history).
  // The first build, before the step loop, makes their room for about as many as touch now; later
  // builds keep the room the gather and the grouping have grown to.
  if (rebuilds_ == 0) {
    const std::size_t histories = overlapping_entries(particles);
    for (auto* v : {&old_row_id_, &old_partner_id_, &carried_high_}) reserve_touched(*v, histories);
    for (auto* v : {&old_shear_, &carried_shear_}) reserve_touched(*v, histories);
    if (width > 0)
      for (auto* v : {&old_extra_, &carried_extra_}) reserve_touched(*v, width * histories);
    reserve_touched(carried_start_, particles.next_id + 2);
  }
  ++rebuilds_;
}

std::size_t NeighbourList::overlapping_entries(const ParticleStore& particles) const {
  const std::size_t n = particles.size();
  std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = row_offset[i]; e < row_offset[i + 1]; ++e) {
      const std::uint32_t j = partner[e];
      const double reach = particles.radius[i] + particles.radius[j];
      count += (particles.position[i] - particles.position[j]).squaredNorm() < reach * reach;
    }
  return count;
}

bool NeighbourList::has_history(std::size_t e) const noexcept {
  if (shear[e].squaredNorm() > 0.0) return true;
  const std::size_t width = static_cast<std::size_t>(extra_width_);
  for (std::size_t c = 0; c < width; ++c)
    if (extra[width * e + c] != 0.0) return true;
  return false;
}

void NeighbourList::carry_history(const ParticleStore& particles) {
  if (old_shear_.empty()) return;
  const std::size_t width = static_cast<std::size_t>(extra_width_);
  // Old pairs grouped by their lower id; the shear is stored as seen from the lower id. Pairs whose
  // lower id no longer exists go to a last group, `ids`, that no lookup reads.
  const std::size_t ids = particles.next_id;
  const LargeArray<std::uint32_t>& start = carried_start_;
  auto lower_id = [&](std::size_t k) {
    return std::min<std::size_t>(std::min(old_row_id_[k], old_partner_id_[k]), ids);
  };
  carried_high_.resize(old_shear_.size());
  carried_shear_.resize(old_shear_.size());
  carried_extra_.resize(width * old_shear_.size());
  counting_sort(old_shear_.size(), ids + 1, carried_start_, lower_id, [&](std::size_t k, std::uint32_t slot) {
    const std::uint32_t a = old_row_id_[k], b = old_partner_id_[k];
    carried_high_[slot] = std::max(a, b);
    carried_shear_[slot] = a < b ? old_shear_[k] : Vec3(-old_shear_[k]);
    for (std::size_t c = 0; c < width; ++c)
      carried_extra_[width * slot + c] = a < b ? old_extra_[width * k + c] : extra_flip(int(c)) * old_extra_[width * k + c];
  });
  const std::size_t n = particles.size();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t a = particles.id[i];
    for (std::uint32_t e = row_offset[i]; e < row_offset[i + 1]; ++e) {
      const std::uint32_t b = particles.id[partner[e]];
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      for (std::uint32_t s = start[lo]; s < start[lo + 1]; ++s)
        if (carried_high_[s] == hi) {
          shear[e] = a == lo ? carried_shear_[s] : Vec3(-carried_shear_[s]);
          for (std::size_t c = 0; c < width; ++c)
            extra[width * e + c] = a == lo ? carried_extra_[width * s + c] : extra_flip(int(c)) * carried_extra_[width * s + c];
          break;
        }
    }
  }
}

const LargeArray<std::uint32_t>& NeighbourList::cell_order(const ParticleStore& particles) {
  double max_radius = 0.0;
  for (double r : particles.radius) max_radius = std::max(max_radius, r);
  // Cells of one radius hold at most one ball (two centres closer than the cell's diagonal, sqrt(3)
  // radii, would overlap by more than 13 %) unless the grid's cap on the cell count enlarges them, so
  // each band is a raster of its balls' positions and a lattice keeps its own row order within a band
  // (whereas cells of the list's size, 2 radii + skin, take two lattice rows now and then, and the
  // rows then interleave). The list build rebuilds the grid with its own cell size, as a raster.
  grid_.build(particles.position, std::max(max_radius, 1e-9), kOrderBandCells);
  return grid_.cell_particles;
}

std::size_t NeighbourList::memory_bytes() const noexcept {
  auto held = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return held(row_offset) + held(partner) + held(row) + held(shear) + held(reverse_offset) + held(reverse_slot) + held(touching) +
         held(reference_position) + held(previous_id_) + held(grid_.cell_start) + held(grid_.cell_particles) +
         held(grid_.particle_cell) + held(cell_position_) + held(cell_radius_) + held(thread_partners_) +
         held(old_row_id_) + held(old_partner_id_) + held(old_shear_) + held(carried_start_) +
         held(carried_high_) + held(carried_shear_) + held(extra) + held(old_extra_) + held(carried_extra_) +
         std::accumulate(thread_partners_.begin(), thread_partners_.end(), std::size_t{0},
                         [&](std::size_t sum, const auto& v) { return sum + held(v); });
}

}  // namespace pressdem
