#pragma once
/// Structure-of-arrays particle store with stable ids.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/large_page_allocator.hpp"
#include "core/vec3.hpp"

namespace pressdem {

/// Tangential spring history of one particle-wall contact, keyed by (wall, face).
struct WallHistorySlot {
  std::int32_t key = -1;         ///< wall_index * 8 + face feature; -1 = free slot
  Vec3 shear = Vec3::Zero();     ///< tangential spring displacement of the particle relative to the wall (m)
};

/// Wall contacts one particle can hold at once (casing + shaft + two thread faces + cover + spare).
inline constexpr int kWallSlots = 6;
using WallHistory = std::array<WallHistorySlot, kWallSlots>;

/// Doubles of history a contact law may keep per contact beyond the shear (its kExtraHistory,
/// physics/contact_law.hpp): a hysteretic law's largest overlap (1), a rolling spring's torque (3).
inline constexpr int kMaxExtraHistory = 4;
/// A ball's extra wall-contact history, slot by slot beside its WallHistory (same slots and keys).
using WallExtraHistory = std::array<std::array<double, kMaxExtraHistory>, kWallSlots>;

/// The optional per-ball fields (bits): a store holds one only when its scene needs it.
namespace OptionalField {
inline constexpr std::uint32_t insertion_time = 1u;  ///< balls inserted while the scene runs
inline constexpr std::uint32_t wall_extra_history = 2u;  ///< a contact law with extra history (kExtraHistory > 0)
inline constexpr std::uint32_t material = 4u;  ///< a scene with several materials (physics/material_table.hpp)
}  // namespace OptionalField

/// index_of_id of an id whose ball was removed.
inline constexpr std::uint32_t kNoSlot = UINT32_MAX;

/// All particle state, one array per field; index i is the storage slot, id[i] the stable identity.
/// Solid spheres: moment of inertia 2/5 m r^2. The fields and where each takes part are listed once,
/// in core/particle_fields.hpp; a new field is a member here and a line there.
class ParticleStore {
 public:
  LargeArray<Vec3> position;     ///< centre (m)
  LargeArray<Vec3> velocity;     ///< m/s
  LargeArray<Vec3> omega;        ///< angular velocity (rad/s)
  LargeArray<Vec3> force;        ///< total force of the current step (N), damping included
  LargeArray<Vec3> torque;       ///< total torque of the current step (N m), damping included
  LargeArray<double> radius;     ///< m
  LargeArray<double> mass;       ///< kg
  LargeArray<double> inv_mass;   ///< 1/kg
  LargeArray<double> inv_inertia;///< 1/(kg m^2)
  LargeArray<std::uint32_t> id;  ///< stable id, never reused: below next_id, not dense once balls were removed
  LargeArray<WallHistory> wall_history;
  LargeArray<double> insertion_time;      ///< optional (OptionalField::insertion_time): time of insertion (s)
  LargeArray<WallExtraHistory> wall_extra_history;  ///< optional (OptionalField::wall_extra_history)
  LargeArray<std::uint32_t> material;     ///< optional (OptionalField::material): the ball's material, 0 = the scene's `material`
  LargeArray<std::uint32_t> index_of_id;  ///< per id below next_id: its storage slot, kNoSlot once removed
  std::uint32_t next_id = 0;              ///< the id the next added ball gets
  std::uint32_t optional_fields = 0;      ///< OptionalField bits of the optional fields held

  std::size_t size() const noexcept { return position.size(); }

  /// True when the store holds the fields of `optional` (OptionalField bits; 0 is always held).
  bool holds(std::uint32_t optional) const noexcept { return (optional_fields & optional) == optional; }
  /// Allocates the optional fields of `optional` (zero for the balls already there).
  void enable(std::uint32_t optional);

  /// Appends a ball; returns its id (next_id). density in kg/m^3. Optional fields start at zero.
  std::uint32_t add(const Vec3& x, const Vec3& v, double r, double density, const Vec3& w = Vec3::Zero());

  /// Removes the balls of the given ids (each must be present, once); the others keep their order.
  void remove(std::span<const std::uint32_t> ids);

  /// Reorders every field so that new slot k holds old slot order[k]; ids and histories move along.
  void permute(std::span<const std::uint32_t> order);

  /// Rebuilds index_of_id (next_id entries) from the ids.
  void index_ids();

  void reserve(std::size_t n);

  /// Bytes held by the fields (capacities, not sizes).
  std::size_t memory_bytes() const noexcept;
};

}  // namespace pressdem
