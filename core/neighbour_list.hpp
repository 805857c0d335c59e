#pragma once
/// Verlet neighbour list (half list, CSR) built from linked cells, carrying the tangential
/// contact history of every pair (and a law's extra history, where it keeps one) across rebuilds
/// and re-sorting (keyed by stable ids).
#include <cstdint>
#include <span>
#include <vector>

#include "core/cell_grid.hpp"
#include "core/particle_store.hpp"

namespace pressdem {

/// Cells per layer of one band of the storage order (see cell_order()). A ball's partner one layer
/// up then lies about one band layer on (a few hundred balls in a dense bed, against 10^4 in a
/// raster of the 1e6 bed), so that the balls between the pair loop's rows and their farthest
/// partners can stay in a core's own cache at any bed size. 2048 is the fastest of 1024 to 16384
/// for the 1e6 bed (ARCHITECTURE.md §6).
inline constexpr std::size_t kOrderBandCells = 2048;

class NeighbourList {
 public:
  /// skin: extra range beyond contact (m); the list stays valid while no particle moved > skin/2.
  explicit NeighbourList(double skin = 0.0) : skin_(skin) {}

  double skin() const noexcept { return skin_; }
  /// The radius of every particle at the last build (m), 0 when the radii differ (or none were
  /// built): the pair filter then needs no radius per entry.
  double common_radius() const noexcept { return common_radius_; }
  void set_skin(double skin) noexcept { skin_ = skin; }

  /// The contact law's history beyond the shear: `width` doubles per entry (0 .. kMaxExtraHistory,
  /// 0 = none, no array held); component c changes sign with the pair's order where bit c of
  /// `odd_mask` is set (a quantity of the row relative to the partner, as the shear), else it does
  /// not (a scalar such as the largest overlap). Before the first build().
  void set_extra_history(int width, unsigned odd_mask) noexcept {
    extra_width_ = width;
    extra_odd_mask_ = odd_mask;
  }
  int extra_width() const noexcept { return extra_width_; }
  unsigned extra_odd_mask() const noexcept { return extra_odd_mask_; }
  /// The factor (-1 or 1) that turns component c of an entry's extra history into its value seen
  /// from the other ball.
  double extra_flip(int c) const noexcept { return (extra_odd_mask_ >> c) & 1u ? -1.0 : 1.0; }
  /// True when entry e has a history to carry: a non-zero shear or extra history.
  bool has_history(std::size_t e) const noexcept;

  /// True when some particle moved more than skin/2 - wall_allowance since the last build
  /// (wall_allowance: how far the walls moved meanwhile, m), or when the particle count changed.
  bool needs_rebuild(std::span<const Vec3> position, double wall_allowance = 0.0) const;
  /// The same rule for the largest squared displacement since the last build, measured by the
  /// caller (m^2; infinite when the particle count changed).
  bool moved_too_far(double largest_move2, double wall_allowance = 0.0) const noexcept {
    const double limit = 0.5 * skin_ - wall_allowance;
    return rebuilds_ == 0 || limit <= 0.0 || largest_move2 > limit * limit;
  }

  /// Rebuilds the list for pairs closer than r_i + r_j + skin; pairs of the old list keep their history.
  void build(const ParticleStore& particles);

  /// Storage order that sorts the particles by cell (for ParticleStore::permute): cells of the
  /// largest radius in bands of kOrderBandCells cells per layer (CellGrid::build), each band a
  /// z-major raster; a scene of at most kOrderBandCells cells per layer is one raster. In the list's
  /// own grid object, so valid until the next build() or cell_order().
  const LargeArray<std::uint32_t>& cell_order(const ParticleStore& particles);

  std::size_t pair_count() const noexcept { return partner.size(); }
  /// Edge of the cells of the last build() or cell_order() (m).
  double cell_size() const noexcept { return grid_.cell_size; }
  std::size_t rebuild_count() const noexcept { return rebuilds_; }
  /// Bytes held by the list, its history and its cell grid (capacities).
  std::size_t memory_bytes() const noexcept;

  /// Row i holds partners j > i: entries row_offset[i] .. row_offset[i+1].
  LargeArray<std::uint32_t> row_offset{0};
  LargeArray<std::uint32_t> partner;
  /// Row particle i of each entry (for the pair loop, which walks the entries, not the rows).
  LargeArray<std::uint32_t> row;
  /// Tangential spring displacement of the row particle relative to the partner (m), per entry.
  LargeArray<Vec3> shear;
  /// The law's extra history, extra_width() doubles per entry (entry e at [e * width]); empty
  /// without one. Carried, cleared and kept like the shear.
  LargeArray<double> extra;
  /// Reverse lists: the entries in which particle j is the partner own the slots
  /// reverse_offset[j] .. reverse_offset[j+1], in increasing row order; entry e owns slot reverse_slot[e].
  LargeArray<std::uint32_t> reverse_offset{0};
  LargeArray<std::uint32_t> reverse_slot;
  /// Per entry: 1 while the pair may be in contact, so that its history and contact record may be
  /// non-zero. build() sets every entry; the contact loop clears an entry when its pair is apart.
  LargeArray<std::uint8_t> touching;
  /// Positions at the last build (m).
  LargeArray<Vec3> reference_position;

 private:
  /// Gives the new entries the shear (and extra history) of the same pairs (by ids) in
  /// old_row_id_ / old_partner_id_ / old_shear_ (/ old_extra_).
  void carry_history(const ParticleStore& particles);

  /// Entries whose balls overlap (their centres closer than the sum of the radii).
  std::size_t overlapping_entries(const ParticleStore& particles) const;
  double common_radius_ = 0.0;
  double skin_;
  int extra_width_ = 0;
  unsigned extra_odd_mask_ = 0;
  std::size_t rebuilds_ = 0;
  CellGrid grid_;
  LargeArray<std::uint32_t> previous_id_;  ///< id of each slot at the last build
  LargeArray<Vec3> cell_position_;         ///< scratch of build(): positions in cell order (m)
  LargeArray<double> cell_radius_;         ///< scratch of build(): radii in cell order (m)
  std::vector<std::vector<std::uint32_t>> thread_partners_;  ///< scratch of build(): rows found per thread
  // More scratch of build(), kept so that a rebuild allocates nothing once the sizes are reached.
  LargeArray<std::uint32_t> old_row_id_, old_partner_id_;  ///< ids of the old pairs with a shear history
  LargeArray<Vec3> old_shear_;                             ///< their shear (m)
  LargeArray<std::uint32_t> carried_start_;                ///< old pairs grouped by lower id: group offsets
  LargeArray<std::uint32_t> carried_high_;                 ///< their higher id
  LargeArray<Vec3> carried_shear_;                         ///< their shear seen from the lower id (m)
  LargeArray<double> old_extra_, carried_extra_;           ///< their extra history, as old_shear_ / carried_shear_
};

}  // namespace pressdem
