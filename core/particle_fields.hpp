#pragma once
/// The per-ball field manifest: every field of ParticleStore declared once, with its name, unit,
/// element type (and so its components) and where it is used: moved by a re-sort, written to
/// checkpoints, written to snapshots, counted in memory (ARCHITECTURE.md §2). ParticleStore's
/// add/permute/reserve/memory_bytes, the checkpoint's per-ball part (io/checkpoint.cpp) and the
/// snapshots (io/results_file.cpp) iterate this list instead of naming fields. An optional field
/// (`optional` != 0) holds memory and takes part only in a store that enabled it
/// (ParticleStore::enable).
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>

#include "core/particle_store.hpp"

namespace pressdem {

/// Where a field takes part (bits of ParticleField::uses).
enum FieldUse : unsigned {
  kPermuted = 1u,      ///< moves with its ball at a re-sort (ParticleStore::permute)
  kCheckpointed = 2u,  ///< written to and read from checkpoints
  kSnapshotted = 4u,   ///< written to the particle snapshots of results.h5, in id order
  kCounted = 8u,       ///< counted in memory_bytes() and bytes_per_ball()
};

/// Components of one element of a field, for the snapshots and the documentation.
template <class T>
inline constexpr int kComponents = 1;
template <>
inline constexpr int kComponents<Vec3> = 3;
template <>
inline constexpr int kComponents<WallHistory> = 4 * kWallSlots;  // key and three shear components per slot
template <>
inline constexpr int kComponents<WallExtraHistory> = kMaxExtraHistory * kWallSlots;

/// One per-ball field: the array member of ParticleStore holding it.
template <class T>
struct ParticleField {
  using Element = T;
  LargeArray<T> ParticleStore::*member;
  const char* name;
  const char* unit;      ///< SI unit, "1" for counts and ids, "-" for structured data
  unsigned uses;         ///< FieldUse bits
  std::uint32_t optional = 0;  ///< OptionalField bit that enables it; 0 = in every store
  static constexpr int components = kComponents<T>;
};

inline constexpr unsigned kStateField = kPermuted | kCheckpointed | kCounted;

/// The manifest, in checkpoint order (PRESSDEM-CKPT-6 writes the checkpointed fields in this order).
/// index_of_id is indexed by id, not by slot: rebuilt from `id` after a re-sort or a checkpoint read.
inline constexpr auto kParticleFields = std::make_tuple(
    ParticleField<Vec3>{&ParticleStore::position, "position", "m", kStateField | kSnapshotted},
    ParticleField<Vec3>{&ParticleStore::velocity, "velocity", "m/s", kStateField | kSnapshotted},
    ParticleField<Vec3>{&ParticleStore::omega, "omega", "rad/s", kStateField | kSnapshotted},
    ParticleField<Vec3>{&ParticleStore::force, "force", "N", kStateField},
    ParticleField<Vec3>{&ParticleStore::torque, "torque", "N m", kStateField},
    ParticleField<double>{&ParticleStore::radius, "radius", "m", kStateField | kSnapshotted},
    ParticleField<double>{&ParticleStore::mass, "mass", "kg", kStateField},
    ParticleField<double>{&ParticleStore::inv_mass, "inv_mass", "1/kg", kStateField},
    ParticleField<double>{&ParticleStore::inv_inertia, "inv_inertia", "1/(kg m^2)", kStateField},
    ParticleField<std::uint32_t>{&ParticleStore::id, "id", "1", kStateField | kSnapshotted},
    ParticleField<WallHistory>{&ParticleStore::wall_history, "wall_history", "-", kStateField},
    ParticleField<double>{&ParticleStore::insertion_time, "insertion_time", "s", kStateField | kSnapshotted,
                          OptionalField::insertion_time},
    ParticleField<WallExtraHistory>{&ParticleStore::wall_extra_history, "wall_extra_history", "-", kStateField,
                                    OptionalField::wall_extra_history},
    ParticleField<std::uint32_t>{&ParticleStore::material, "material", "1", kStateField | kSnapshotted,
                                 OptionalField::material},
    ParticleField<std::uint32_t>{&ParticleStore::index_of_id, "index_of_id", "1", kCounted});

/// Calls f(field) for each field of the manifest, in manifest order.
template <class F>
constexpr void for_each_particle_field(F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, kParticleFields);
}

/// Calls f(field, array) for each field of `store` with all the `uses` bits that the store holds
/// (every field without an optional bit, and the optional fields it enabled).
template <class Store, class F>
void for_each_field_of(Store& store, unsigned uses, F&& f) {
  for_each_particle_field([&](const auto& field) {
    if ((field.uses & uses) == uses && store.holds(field.optional)) f(field, store.*(field.member));
  });
}

/// Bytes one ball costs in the counted fields of a store with the optional fields `optional`
/// (OptionalField bits), for memory estimates.
constexpr std::size_t bytes_per_ball(std::uint32_t optional = 0) {
  std::size_t bytes = 0;
  for_each_particle_field([&](const auto& field) {
    using T = typename std::remove_cvref_t<decltype(field)>::Element;
    if ((field.uses & kCounted) && (field.optional == 0 || (optional & field.optional) == field.optional))
      bytes += sizeof(T);
  });
  return bytes;
}

}  // namespace pressdem
