/// The per-ball loops take N balls at a time (the vector width: eight with AVX-512) and the rest one
/// by one (physics/flat_lanes.hpp). Both must advance a ball alike, to the bit: eleven balls in the
/// same state (eight in the vector part, three in the tail with AVX-512) must stay in the same state.
#include <catch2/catch.hpp>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

/// Eleven reference balls 20 mm apart along x (no pair contacts), each pressed 10 um into the floor
/// and sliding and spinning on it alike, under a gravity with three non-zero components.
Simulation eleven_alike(DampingModel damping) {
  SimulationConfig config = base_config();
  config.gravity = Vec3(0.3, -0.2, -9.81);
  config.dt = 1e-5;  // a step's kicks are then comparable to the velocities: their rounding shows
  config.damping = damping;
  config.local_damping = damping == DampingModel::local ? 0.14 : 0.0;
  if (damping == DampingModel::viscous) config.wall_contact.viscous_ratio = 0.2;
  ParticleStore p;
  for (int k = 0; k < 11; ++k)
    p.add(Vec3(0.02 * k, 0.0, kRadius - 1e-5), Vec3(2e-3, -1e-3, -1e-3), kRadius, kDensity, Vec3(0.5, -0.3, 0.2));
  return Simulation(config, std::move(p), {floor_plane()});
}

}  // namespace

TEST_CASE("eleven balls in one state stay in one state, whichever per-ball loop takes them", "[integration]") {
  single_thread();
  const DampingModel damping = GENERATE(DampingModel::none, DampingModel::local, DampingModel::viscous);
  CAPTURE(damping.name);
  Simulation sim = eleven_alike(damping);
  sim.run(25);  // 0.25 ms, inside the 0.33 ms the rebound takes
  const ParticleStore& p = sim.particles();
  REQUIRE(p.size() == 11);
  // The run did something: the balls slide, spin and press the floor.
  REQUIRE(p.velocity[0].norm() > 1e-4);
  REQUIRE(p.force[0].z() > 0.0);
  REQUIRE(p.torque[0].norm() > 0.0);
  for (std::size_t k = 1; k < p.size(); ++k) {
    CAPTURE(k);
    for (int c = 0; c < 3; ++c) {
      CAPTURE(c);
      REQUIRE(p.velocity[k][c] == p.velocity[0][c]);
      REQUIRE(p.omega[k][c] == p.omega[0][c]);
      REQUIRE(p.force[k][c] == p.force[0][c]);
      REQUIRE(p.torque[k][c] == p.torque[0][c]);
    }
    // x differs from ball to ball, and with it the rounding of x += v dt; y and z start alike.
    REQUIRE(p.position[k].y() == p.position[0].y());
    REQUIRE(p.position[k].z() == p.position[0].z());
  }
}
