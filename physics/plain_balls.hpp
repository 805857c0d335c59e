#pragma once
/// The particle store as plain arrays, for the per-ball SIMD loops of the integrator.
#include "core/particle_store.hpp"

namespace pressdem {

// The SIMD loops read a LargeArray<Vec3> as plain x, y, z components, ball after ball.
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

/// Component c of ball i of a vector quantity is at [3 i + c]. Only for a non-empty store.
struct PlainBalls {
  double* position;
  double* velocity;
  double* omega;
  double* force;
  double* torque;
  const double* mass;
  const double* inv_mass;
  const double* inv_inertia;
};

inline PlainBalls plain_balls(ParticleStore& p) {
  return {p.position.front().data(), p.velocity.front().data(), p.omega.front().data(),
          p.force.front().data(),    p.torque.front().data(),   p.mass.data(),
          p.inv_mass.data(),         p.inv_inertia.data()};
}

}  // namespace pressdem
