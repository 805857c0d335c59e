#include "core/cell_grid.hpp"

#include <algorithm>
#include <cmath>

#include "core/counting_sort.hpp"

namespace pressdem {

void CellGrid::build(std::span<const Vec3> position, double min_cell_size, std::size_t band_cells) {
  const std::size_t n = position.size();
  Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
  if (n > 0) {
    lo = hi = position[0];
    for (const Vec3& x : position) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  }
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-12));
  cell_size = min_cell_size;
  const double max_cells = 4.0 * static_cast<double>(std::max<std::size_t>(n, 1)) + 27.0;
  auto count_cells = [&](double h) {
    return std::floor(extent.x() / h + 1) * std::floor(extent.y() / h + 1) * std::floor(extent.z() / h + 1);
  };
  while (count_cells(cell_size) > max_cells) cell_size *= 1.25;
  nx = static_cast<int>(extent.x() / cell_size) + 1;
  ny = static_cast<int>(extent.y() / cell_size) + 1;
  nz = static_cast<int>(extent.z() / cell_size) + 1;
  lower = lo;
  band_rows = ny;
  if (band_cells > 0)
    band_rows = static_cast<int>(std::min<std::size_t>(ny, (band_cells + static_cast<std::size_t>(nx) - 1) / nx));
  const std::size_t cells = static_cast<std::size_t>(nx) * ny * nz;

  particle_cell.resize(n);
  // Capacity for the most cells any build may take, so that later builds allocate nothing.
  cell_start.reserve(static_cast<std::size_t>(max_cells) + 1);
  for (std::size_t i = 0; i < n; ++i) particle_cell[i] = cell_of(position[i]);
  cell_particles.resize(n);
  counting_sort(n, cells, cell_start, [&](std::size_t i) { return particle_cell[i]; },
                [&](std::size_t i, std::uint32_t slot) { cell_particles[slot] = static_cast<std::uint32_t>(i); });
}

std::uint32_t CellGrid::cell_of(const Vec3& x) const noexcept {
  auto clampi = [](double v, int nmax) { return std::clamp(static_cast<int>(v), 0, nmax - 1); };
  const int ix = clampi((x.x() - lower.x()) / cell_size, nx);
  const int iy = clampi((x.y() - lower.y()) / cell_size, ny);
  const int iz = clampi((x.z() - lower.z()) / cell_size, nz);
  // Bands 0 .. band - 1 hold band_rows rows each; this band holds the rest of them up to band_rows.
  const int band = iy / band_rows, first_row = band * band_rows;
  const std::size_t rows = static_cast<std::size_t>(std::min(band_rows, ny - first_row));
  const std::size_t before = static_cast<std::size_t>(first_row) * nx * nz;
  return static_cast<std::uint32_t>(before + (iz * rows + static_cast<std::size_t>(iy - first_row)) * nx + ix);
}

}  // namespace pressdem
