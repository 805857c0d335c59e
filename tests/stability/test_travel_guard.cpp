/// Stability test 7: the travel guard (physics/travel_guard.hpp) and the energy guard's onset
/// allowance (physics/onset_error.hpp) on the smallest scenes: one reference ball and a plane wall
/// (the floor z = 0, or a plate facing -z above the ball), no gravity, no damping.
///
/// No ball may travel more than (1 - guards.max_overlap_fraction) R relative to the walls in a step:
/// its drift velocity v + dt/2 F/m times dt, plus the fastest wall surface's displacement. The guard
/// checks before every step, so a ball that is too fast is stopped before it moves.
#include <catch2/catch.hpp>

#include "physics/onset_error.hpp"
#include "stability_support.hpp"

using namespace pressdem;
using namespace pressdem::stability;

namespace {

constexpr double kDt = 2e-5;  ///< s

SimulationConfig plain_config(double max_overlap_fraction = 0.5) {
  SimulationConfig c = reference_config();
  c.gravity = Vec3::Zero();
  c.damping = DampingModel::none;
  c.guards.max_overlap_fraction = max_overlap_fraction;
  c.dt = kDt;
  return c;
}

/// A ball `height` above the floor moving at `speed` along -z (m, m/s).
Simulation falling(double height, double speed, double max_overlap_fraction = 0.5) {
  ParticleStore p;
  p.add(Vec3(0.001, 0.002, height), Vec3(0.0, 0.0, -speed), kRadius, kDensity);
  return Simulation(plain_config(max_overlap_fraction), p, {plane_wall("floor", Vec3::Zero(), Vec3::UnitZ())});
}

double suggested_dt(const std::string& guard) {
  const auto at = guard.find("suggested dt <= ");
  return at == std::string::npos ? -1.0 : std::stod(guard.substr(at + 16));
}

}  // namespace

TEST_CASE("travel guard: a ball travelling 0.55 R per step is stopped in its first step, named", "[stability]") {
  single_thread();
  const double speed = 0.55 * kRadius / kDt;  // 96.25 m/s
  Simulation sim = falling(0.05, speed);
  const Outcome o = run_bounded(sim, 10);
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  CHECK(o.steps == 0);
  // Stopped right after the first drift, before any contact force acts on the new position: the
  // ball moved by one step's travel, 0.001925 m (gravity adds dt^2 g / 2 = 2e-9 m).
  CHECK(sim.particles().position[0].z() == Approx(0.05 - speed * kDt).margin(1e-8));
  CHECK(contains(o.guard, "step 0 (t = 0 s): particle 0 at (0.001, 0.002, 0.048075) moving at 96.25 m/s travels "
                          "0.001925 m relative to the walls in one step (walls up to 0 m/s), 0.55 of its radius "
                          "0.0035 m, more than 1 - guards.max_overlap_fraction = 0.5"));
  CHECK(contains(o.guard, "dt = 2e-05 s"));
  // At the suggested step the ball travels a quarter of its radius (half the limit).
  CHECK(speed * suggested_dt(o.guard) == Approx(0.25 * kRadius).epsilon(1e-3));
}

TEST_CASE("travel guard: 0.45 R per step is let through; the overlap guard then stops the impact", "[stability]") {
  single_thread();
  const double speed = 0.45 * kRadius / kDt;
  Simulation sim = falling(0.02, speed);
  const Outcome o = run_bounded(sim, 200);
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  CHECK(contains(o.guard, "exceeds guards.max_overlap_fraction = 0.5"));
  CHECK(o.steps > 10);  // 20 mm at 1.6 mm per step before the touch
  // The overlap guard saw at most 0.5 R + one step's travel: the centre stayed above the floor.
  CHECK(sim.max_overlap_fraction() < 0.5 + 0.45 + 1e-9);
  CHECK(sim.particles().position[0].z() > 0.0);
}

TEST_CASE("travel guard: the limit follows guards.max_overlap_fraction and is off from 1 on", "[stability]") {
  single_thread();
  const double speed = 0.65 * kRadius / kDt;
  SECTION("0.3: limit 0.7 R, 0.65 R per step is let through") {
    Simulation sim = falling(0.05, speed, 0.3);
    const Outcome o = run_bounded(sim, 3);
    STABILITY_INFO(o.describe());
    CHECK_FALSE(o.tripped);
    CHECK(o.steps == 3);
  }
  SECTION("0.4: limit 0.6 R, stopped") {
    Simulation sim = falling(0.05, speed, 0.4);
    const Outcome o = run_bounded(sim, 3);
    STABILITY_INFO(o.describe());
    REQUIRE(o.tripped);
    CHECK(contains(o.guard, "0.65 of its radius 0.0035 m, more than 1 - guards.max_overlap_fraction = 0.6"));
  }
  SECTION("1: the overlap guard itself lets a centre cross, the travel guard is off") {
    Simulation sim = falling(0.05, 3.0 * kRadius / kDt, 1.0);
    const Outcome o = run_bounded(sim, 3);
    STABILITY_INFO(o.describe());
    CHECK_FALSE(o.tripped);
  }
}

TEST_CASE("travel guard: a fast plate counts too (the wall surface's travel is added)", "[stability]") {
  single_thread();
  ParticleStore p;
  p.add(Vec3(0.0, 0.0, 0.01), Vec3::Zero(), kRadius, kDensity);
  Wall plate = plane_wall("plate", Vec3(0.0, 0.0, 0.05), -Vec3::UnitZ());
  const double wall_speed = 0.6 * kRadius / kDt;  // 105 m/s
  plate.motion.velocity = Vec3(0.0, 0.0, -wall_speed);
  Simulation sim(plain_config(), p, {plate});
  const Outcome o = run_bounded(sim, 10);
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  CHECK(o.steps == 0);
  CHECK(contains(o.guard, "particle 0 at (0, 0, 0.01) moving at 0 m/s travels 0.0021 m relative to the walls in one "
                          "step (walls up to 105 m/s), 0.6 of its radius"));
}

TEST_CASE("onset error: a contact starting within a step changes the time-centred energy by kn d0 d1 / 2",
          "[stability]") {
  // The ball's overlap with the floor is d0 = -a/2 before the step and d1 = +a/2 after it (a = v dt):
  // the worst case of physics/onset_error.hpp's bound, kn a^2 / 8 (rounding aside, the ledger's
  // residual after the step is exactly -kn a^2 / 8: nothing else happens in the step).
  single_thread();
  const double speed = 0.1 * kRadius / kDt, a = speed * kDt;
  Simulation sim = falling(kRadius + 0.5 * a, speed);
  sim.initialise();
  REQUIRE(sim.ledger().residual() == 0.0);
  sim.step();
  const double bound = contact_onset_error_bound(kStiffness, a);
  CHECK(bound == Approx(kStiffness * a * a / 8).epsilon(1e-15));
  CHECK(sim.ledger().residual() == Approx(-bound).epsilon(1e-6));
  // Relative to the impact's kinetic energy 1/2 m v^2 that is kn dt^2 / (4 m) = 2.2e-3: O((omega dt)^2).
  CHECK(sim.ledger().relative_residual() == Approx(kStiffness * kDt * kDt / (4 * kMass)).epsilon(1e-5));
}
