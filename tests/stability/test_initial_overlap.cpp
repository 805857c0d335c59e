/// Stability test 5: an overlap beyond the guard's limit already in the initial state. Two reference
/// balls placed overlapping by 60 % of the radius with guards.max_overlap_fraction = 0.5 (the
/// default): the run is stopped at its first step with a message naming both ids. The guard runs at
/// the end of every step (initialise() checks nothing), so "first step" means step() number 1.
#include <catch2/catch.hpp>

#include "core/time_step.hpp"
#include "io/scene.hpp"
#include "stability_support.hpp"

using namespace pressdem;
using namespace pressdem::stability;

namespace {

constexpr double kOverlap = 0.6 * kRadius;  ///< m

/// Two balls on the x axis overlapping by kOverlap, and a third one 20 mm below them, off their line
/// (so that the ids are not trivially "the only two"); gravity along -y, no walls.
ParticleStore overlapping_pair() {
  ParticleStore p;
  p.add(Vec3(0.0, -0.020, 0.0), Vec3::Zero(), kRadius, kDensity);                        // id 0, apart
  p.add(Vec3(0.0, 0.0, 0.0), Vec3::Zero(), kRadius, kDensity);                           // id 1
  p.add(Vec3(2.0 * kRadius - kOverlap, 0.0, 0.0), Vec3::Zero(), kRadius, kDensity);      // id 2
  return p;
}

SimulationConfig config(GuardAction action = GuardAction::stop) {
  SimulationConfig c = reference_config();
  c.guards.max_overlap_fraction = 0.5;
  c.guards.action = action;
  c.dt = kDefaultDtFraction * Simulation(c, overlapping_pair(), {}).critical_dt();
  return c;
}

}  // namespace

TEST_CASE("two balls overlapping by 0.6 R are stopped at the first step, naming both ids", "[stability]") {
  single_thread();
  Simulation sim(config(), overlapping_pair(), {});
  const Outcome o = run_bounded(sim, 1000);
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  CHECK(o.steps == 1);
  CHECK(contains(o.guard, "step 1 "));
  CHECK(contains(o.guard, "of the smaller radius between particle "));
  const bool ids = (contains(o.guard, "particle 1 at") && contains(o.guard, "and particle 2 at")) ||
                   (contains(o.guard, "particle 2 at") && contains(o.guard, "and particle 1 at"));
  CHECK(ids);
  CHECK_FALSE(contains(o.guard, "particle 0"));
  CHECK(contains(o.guard, "exceeds guards.max_overlap_fraction = 0.5"));
  // The reported overlap is the one after the first step: the balls barely moved (0.6 R less ~0.01 R).
  const auto at = o.guard.find("overlap ");
  REQUIRE(at != std::string::npos);
  const double reported = std::stod(o.guard.substr(at + 8));
  CHECK(reported > 0.5);
  CHECK(reported <= 0.6);
  CHECK(contains(o.guard, "dt_crit = "));
  CHECK(contains(o.guard, "suggested dt <= "));
  CHECK(o.finite);
}

TEST_CASE("in a row of touching balls the guard names the pair with the largest overlap", "[stability]") {
  // 200 balls on the x axis, each touching the next by 1 % of the radius, except ids 105 and 106,
  // which overlap by 0.6 R. The pair loop's 16 regions then hold 12 or 13 rows each, so the deepest
  // contact is a middle lane of its batch: naming it needs the right lane, not only the batch's
  // largest value.
  single_thread();
  ParticleStore p;
  double x = 0.0;
  for (int k = 0; k < 200; ++k) {
    p.add(Vec3(x, 0.0, 0.0), Vec3::Zero(), kRadius, kDensity);
    x += k == 105 ? 2.0 * kRadius - kOverlap : 1.99 * kRadius;
  }
  SimulationConfig c = config();
  Simulation sim(c, p, {});
  const Outcome o = run_bounded(sim, 1000);
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  CHECK(o.steps == 1);
  const bool ids = (contains(o.guard, "particle 105 at") && contains(o.guard, "and particle 106 at")) ||
                   (contains(o.guard, "particle 106 at") && contains(o.guard, "and particle 105 at"));
  CHECK(ids);
  CHECK(contains(o.guard, "exceeds guards.max_overlap_fraction = 0.5"));
}

TEST_CASE("a ball overlapping a wall by 0.6 R is stopped at the first step, naming the ball and the wall",
          "[stability]") {
  single_thread();
  ParticleStore p;
  p.add(Vec3(0.0, kRadius - kOverlap, 0.0), Vec3::Zero(), kRadius, kDensity);
  const std::vector<Wall> walls{plane_wall("floor", Vec3::Zero(), Vec3::UnitY())};
  SimulationConfig c = reference_config();
  c.dt = kDefaultDtFraction * Simulation(c, p, walls).critical_dt();
  Simulation sim(c, p, walls);
  const Outcome o = run_bounded(sim, 1000);
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  CHECK(o.steps == 1);
  CHECK(contains(o.guard, "between particle 0 at"));
  CHECK(contains(o.guard, "and wall 'floor'"));
  CHECK(contains(o.guard, "exceeds guards.max_overlap_fraction = 0.5"));
  CHECK(o.finite);
}

TEST_CASE("the same pair from a scene file is stopped at the first step", "[stability]") {
  single_thread();
  const std::string text =
      "name: overlap\n"
      "material: {density: 500, normal_stiffness: 2000, friction: 0.1}\n"
      "damping: {model: local, coefficient: 0.14}\n"
      "guards: {max_overlap_fraction: 0.5}\n"
      "particles:\n"
      "  - ball: {position: [0, -0.020, 0], radius: 0.0035}\n"
      "  - ball: {position: [0, 0, 0], radius: 0.0035}\n"
      "  - ball: {position: [0.0049, 0, 0], radius: 0.0035}\n"  // 2 R - 0.6 R = 4.9 mm
      "time: {steps: 1000}\n"
      "output: {plots: false}\n";
  const Scene s = parse_scene(text, "overlap.yaml");  // the reader accepts overlapping balls
  Simulation sim(s.config, s.particles, s.walls);
  const Outcome o = run_bounded(sim, s.steps);
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  CHECK(o.steps == 1);
  CHECK((contains(o.guard, "particle 1 at") && contains(o.guard, "particle 2 at")));
  CHECK(contains(o.guard, "exceeds guards.max_overlap_fraction = 0.5"));
}

TEST_CASE("with guards.action warn the overlapping pair is released and the run stays bounded", "[stability]") {
  // The warning goes to stderr once; the stored spring energy (4.4 mJ) turns into the pair's
  // kinetic energy and the ledger closes.
  single_thread();
  Simulation sim(config(GuardAction::warn), overlapping_pair(), {});
  const Outcome o = run_bounded(sim, 2000);
  STABILITY_INFO(o.describe());
  CHECK_FALSE(o.tripped);
  CHECK(o.steps == 2000);
  CHECK(o.finite);
  CHECK(o.final_residual < 0.01);
  CHECK(sim.max_overlap_fraction() == 0.0);  // separated
  const ParticleStore& p = sim.particles();
  CHECK(p.velocity[p.index_of_id[2]].x() > 0.0);
  CHECK(p.velocity[p.index_of_id[1]].x() < 0.0);
}
