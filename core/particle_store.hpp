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

/// All particle state, one array per field; index i is the storage slot, id[i] the stable identity.
/// Solid spheres: moment of inertia 2/5 m r^2.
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
  LargeArray<std::uint32_t> id;  ///< stable id, dense 0..size-1
  LargeArray<WallHistory> wall_history;
  LargeArray<std::uint32_t> index_of_id;  ///< storage slot of each id

  std::size_t size() const noexcept { return position.size(); }

  /// Appends a ball; returns its id. density in kg/m^3.
  std::uint32_t add(const Vec3& x, const Vec3& v, double r, double density, const Vec3& w = Vec3::Zero());

  /// Reorders every field so that new slot k holds old slot order[k]; ids and histories move along.
  void permute(std::span<const std::uint32_t> order);

  void reserve(std::size_t n);

  /// Bytes held by the fields (capacities, not sizes).
  std::size_t memory_bytes() const noexcept;
};

}  // namespace pressdem
