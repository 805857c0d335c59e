#pragma once
/// Uniform grid of cubic cells over the particles' bounding box (linked cells, counting-sorted).
#include <cstdint>
#include <span>

#include "core/large_page_allocator.hpp"
#include "core/vec3.hpp"

namespace pressdem {

class CellGrid {
 public:
  /// Bins `position` into cells of edge >= min_cell_size (m). The cell count is capped at about
  /// 4 cells per particle (cells grow when particles spread far apart).
  /// band_cells: 0 numbers the cells as a z-major raster (x fastest, then y, then z). Otherwise the
  /// rows of cells are split along y into bands of ceil(band_cells / nx) rows, and the cells are
  /// numbered band after band, each band a z-major raster of its own rows: a cell's neighbour one
  /// layer up then lies about band_cells cells on (instead of nx * ny). A grid of one band (ny rows
  /// or fewer per band) is numbered as the raster.
  void build(std::span<const Vec3> position, double min_cell_size, std::size_t band_cells = 0);

  /// The cell of x in this grid's numbering.
  std::uint32_t cell_of(const Vec3& x) const noexcept;
  /// Particles in cell c are cell_particles[cell_start[c] .. cell_start[c+1]), ascending index.
  LargeArray<std::uint32_t> cell_start;
  LargeArray<std::uint32_t> cell_particles;
  LargeArray<std::uint32_t> particle_cell;  ///< cell index of each particle
  int nx = 1, ny = 1, nz = 1;
  int band_rows = 1;  ///< rows of cells (along y) per band; ny when the numbering is the raster
  Vec3 lower = Vec3::Zero();
  double cell_size = 1.0;
};

}  // namespace pressdem
