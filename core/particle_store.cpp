#include "core/particle_store.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/particle_fields.hpp"

namespace pressdem {

namespace {
/// The value an optional field starts at.
template <class T>
T zero_of() {
  if constexpr (std::is_same_v<T, Vec3>)
    return Vec3::Zero();
  else
    return T{};
}

/// Gives every held per-slot field that is shorter than the store (the optional ones add() does not
/// name) its starting value up to size() balls.
void pad_fields(ParticleStore& p) {
  const std::size_t n = p.size();
  for_each_field_of(p, kPermuted, [&](const auto& field, auto& array) {
    using T = typename std::remove_cvref_t<decltype(field)>::Element;
    if (array.size() < n) array.resize(n, zero_of<T>());
  });
}
}  // namespace

void ParticleStore::enable(std::uint32_t optional) {
  optional_fields |= optional;
  pad_fields(*this);
}

std::uint32_t ParticleStore::add(const Vec3& x, const Vec3& v, double r, double density, const Vec3& w) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const std::uint32_t new_id = next_id++;
  position.push_back(x);
  velocity.push_back(v);
  omega.push_back(w);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  id.push_back(new_id);
  wall_history.push_back(WallHistory{});
  pad_fields(*this);
  index_of_id.push_back(static_cast<std::uint32_t>(size() - 1));
  return new_id;
}

void ParticleStore::remove(std::span<const std::uint32_t> ids) {
  const std::size_t n = size();
  std::vector<bool> drop(n, false);
  for (std::uint32_t gone : ids) {
    if (gone >= next_id || index_of_id[gone] == kNoSlot || drop[index_of_id[gone]])
      throw std::invalid_argument("cannot remove particle id " + std::to_string(gone) +
                                  ": no such particle (or named twice)");
    drop[index_of_id[gone]] = true;
  }
  // Stable compaction of every per-slot field: the remaining balls keep their order.
  for_each_field_of(*this, kPermuted, [&](const auto&, auto& array) {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (!drop[k]) array[kept++] = array[k];
    array.resize(kept);
  });
  index_ids();
}

namespace {
/// Reorders `field` in place so that slot k holds old slot order[k], one permutation cycle at a time:
/// no copy of the field (the re-sort runs inside the step loop, which allocates nothing).
/// seen[k] == pass marks the slots already placed in this pass.
template <class Field>
void apply_order(Field& field, std::span<const std::uint32_t> order, LargeArray<std::uint32_t>& seen,
                 std::uint32_t pass) {
  for (std::size_t start = 0; start < order.size(); ++start) {
    if (seen[start] == pass) continue;
    const auto first = field[start];
    std::size_t k = start;
    for (;;) {
      seen[k] = pass;
      const std::size_t from = order[k];
      if (from == start) {
        field[k] = first;
        break;
      }
      field[k] = field[from];
      k = from;
    }
  }
}
}  // namespace

void ParticleStore::permute(std::span<const std::uint32_t> order) {
  // index_of_id (next_id >= size() entries) serves as the marks of the cycles, then is rebuilt from
  // the moved ids.
  LargeArray<std::uint32_t>& seen = index_of_id;
  std::fill(seen.begin(), seen.end(), 0u);
  std::uint32_t pass = 0;
  for_each_field_of(*this, kPermuted, [&](const auto&, auto& array) { apply_order(array, order, seen, ++pass); });
  index_ids();
}

void ParticleStore::index_ids() {
  index_of_id.assign(next_id, kNoSlot);
  for (std::size_t k = 0; k < id.size(); ++k) index_of_id[id[k]] = static_cast<std::uint32_t>(k);
}

void ParticleStore::reserve(std::size_t n) {
  for_each_field_of(*this, 0, [&](const auto&, auto& array) { array.reserve(n); });
}

std::size_t ParticleStore::memory_bytes() const noexcept {
  std::size_t bytes = 0;
  for_each_field_of(*this, kCounted, [&](const auto&, const auto& array) { bytes += array.capacity() * sizeof(array[0]); });
  return bytes;
}

}  // namespace pressdem
