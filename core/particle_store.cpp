#include "core/particle_store.hpp"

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
template <class T>
void apply_order(std::vector<T>& field, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}
}  // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  {
    std::vector<Vec3> s;
    apply_order(position, order, s);
    apply_order(velocity, order, s);
    apply_order(omega, order, s);
    apply_order(force, order, s);
    apply_order(torque, order, s);
  }
  {
    std::vector<double> s;
    apply_order(radius, order, s);
    apply_order(mass, order, s);
    apply_order(inv_mass, order, s);
    apply_order(inv_inertia, order, s);
  }
  {
    std::vector<std::uint32_t> s;
    apply_order(id, order, s);
  }
  {
    std::vector<WallHistory> s;
    apply_order(wall_history, order, s);
  }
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
template <class T>
std::size_t held(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

std::size_t ParticleStore::memory_bytes() const noexcept {
  return held(position) + held(velocity) + held(omega) + held(force) + held(torque) + held(radius) + held(mass) +
         held(inv_mass) + held(inv_inertia) + held(id) + held(wall_history) + held(index_of_id);
}

}  // namespace pressdem
