#include "core/particle_store.hpp"

#include <algorithm>
#include <numbers>

namespace pressdem {

std::uint32_t ParticleStore::add(const Vec3& x, const Vec3& v, double r, double density, const Vec3& w) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const auto new_id = static_cast<std::uint32_t>(size());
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
  index_of_id.push_back(new_id);
  return new_id;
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
  // index_of_id serves as the marks of the cycles, then is rebuilt from the moved ids.
  LargeArray<std::uint32_t>& seen = index_of_id;
  std::fill(seen.begin(), seen.end(), 0u);
  std::uint32_t pass = 0;
  apply_order(position, order, seen, ++pass);
  apply_order(velocity, order, seen, ++pass);
  apply_order(omega, order, seen, ++pass);
  apply_order(force, order, seen, ++pass);
  apply_order(torque, order, seen, ++pass);
  apply_order(radius, order, seen, ++pass);
  apply_order(mass, order, seen, ++pass);
  apply_order(inv_mass, order, seen, ++pass);
  apply_order(inv_inertia, order, seen, ++pass);
  apply_order(id, order, seen, ++pass);
  apply_order(wall_history, order, seen, ++pass);
  for (std::size_t k = 0; k < id.size(); ++k) index_of_id[id[k]] = static_cast<std::uint32_t>(k);
}

void ParticleStore::reserve(std::size_t n) {
  position.reserve(n);
  velocity.reserve(n);
  omega.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  inv_mass.reserve(n);
  inv_inertia.reserve(n);
  id.reserve(n);
  wall_history.reserve(n);
  index_of_id.reserve(n);
}

namespace {
template <class Array>
std::size_t held(const Array& v) {
  return v.capacity() * sizeof(v[0]);
}
}  // namespace

std::size_t ParticleStore::memory_bytes() const noexcept {
  return held(position) + held(velocity) + held(omega) + held(force) + held(torque) + held(radius) + held(mass) +
         held(inv_mass) + held(inv_inertia) + held(id) + held(wall_history) + held(index_of_id);
}

}  // namespace pressdem
