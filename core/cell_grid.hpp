#pragma once
/// Uniform grid of cubic cells over the particles' bounding box (linked cells, counting-sorted).
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace pressdem {

class CellGrid {
 public:
  /// Bins `position` into cells of edge >= min_cell_size (m). The cell count is capped at about
  /// 4 cells per particle (cells grow when particles spread far apart).
  void build(const std::vector<Vec3>& position, double min_cell_size);

  std::uint32_t cell_of(const Vec3& x) const noexcept;
  /// Particles in cell c are cell_particles[cell_start[c] .. cell_start[c+1]), ascending index.
  std::vector<std::uint32_t> cell_start;
  std::vector<std::uint32_t> cell_particles;
  std::vector<std::uint32_t> particle_cell;  ///< cell index of each particle
  int nx = 1, ny = 1, nz = 1;
  Vec3 lower = Vec3::Zero();
  double cell_size = 1.0;
};

}  // namespace pressdem
