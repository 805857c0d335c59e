/// Stability test 3: the worm at 10 pi rad/s (ten times Table 1, tip speed 0.94 m/s) in a small press:
/// the OKB-1 cross-section (casing 30 mm, shaft 15 mm), a 100 mm worm of two 50 mm turns, a 20 mm gap
/// and a static closing cover, ~300 reference balls from the structured fill, read from a scene file
/// with the automatic dt. One revolution (0.2 s, 6179 steps of 32 us) conveys the fill against the cover.
/// The run either stays bounded (ledger closes to 1 %, finite, every centre inside the casing and
/// between the covers, none inside the thread material) or is stopped by a guard with its message.
#include <catch2/catch.hpp>

#include "io/scene.hpp"
#include "stability_support.hpp"

using namespace pressdem;
using namespace pressdem::stability;

namespace {

std::string press_text(const std::string& thickness_angle_deg) {
  return R"(name: fast_worm
material: {density: 500, normal_stiffness: 2000, shear_stiffness: 2000, friction: 0.1}
damping: {model: local, coefficient: 0.14}
gravity: [0, -9.81, 0]
walls:
  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.140}
  - {name: shaft,  type: shaft,  radius: 0.015, z_min: 0.0, z_max: 0.140, angular_velocity: 10*pi}
  - name: worm
    type: worm
    z_start: 0.0
    tip_radius: 0.030
    root_radius: 0.015
    hand: left
    angular_velocity: 10*pi
    sections:
      - {length: 0.100, pitch: 0.050, thickness_angle: )" +
         thickness_angle_deg + R"(}
  - {name: inlet_cover,  type: cover, z: 0.000, inner_radius: 0.015, outer_radius: 0.030, facing: +z}
  - {name: outlet_cover, type: cover, z: 0.120, inner_radius: 0.015, outer_radius: 0.030, facing: -z}
particles:
  - structured_fill: {radius: 0.0035, inner_radius: 0.015, outer_radius: 0.030, z_range: [0.0, 0.120],
                      helix_z_range: [0.0, 0.100], pitch: 0.050}
time: {duration: 0.2}
output: {plots: false}
)";
}

constexpr int kWorm = 2;

}  // namespace

TEST_CASE("worm at 10 pi rad/s in a small press: bounded, or stopped by a guard with its message", "[stability]") {
  single_thread();
  const std::string beta = GENERATE(as<std::string>{}, "90", "45");
  const Scene s = parse_scene(press_text(beta), "fast_worm.yaml");
  REQUIRE(s.particles.size() > 250);
  REQUIRE(s.walls[kWorm].name == "worm");
  CHECK(s.walls[kWorm].motion.angular_velocity == Approx(10.0 * std::numbers::pi));
  CHECK(s.config.dt == Approx(0.7 * s.dt_critical));
  CHECK(s.steps == 6179);  // 0.2 s / 3.2035e-5 s

  Simulation sim(s.config, s.particles, s.walls);
  // The fill starts clear of the thread.
  CHECK(centres_in_thread(sim, sim.walls()[kWorm]).empty());

  double worst_late = 0.0;  // residual over the second half, when the energy scale is established
  std::string in_thread;
  Outcome o;
  sim.initialise();
  try {
    for (std::uint64_t k = 0; k < s.steps; ++k) {
      sim.step();
      const double r = sim.ledger().relative_residual();
      o.worst_residual = std::max(o.worst_residual, r);
      if (2 * k > s.steps) worst_late = std::max(worst_late, r);
      o.worst_overlap = std::max(o.worst_overlap, sim.max_overlap_fraction());
      if (k % 250 == 0) {
        if (in_thread.empty()) in_thread = centres_in_thread(sim, sim.walls()[kWorm]);
        if (o.escaped.empty()) o.escaped = inside_press(0.030, 0.0, 0.120)(sim);
      }
    }
  } catch (const GuardTripped& e) {
    o.tripped = true;
    o.guard = e.what();
  }
  o.steps = sim.step_count();
  o.final_residual = sim.ledger().relative_residual();
  o.finite = state_finite(sim.particles());
  if (o.escaped.empty()) o.escaped = inside_press(0.030, 0.0, 0.120)(sim);
  if (in_thread.empty()) in_thread = centres_in_thread(sim, sim.walls()[kWorm]);
  double vmax = 0.0;
  for (const Vec3& v : sim.particles().velocity) vmax = std::max(vmax, v.norm());
  STABILITY_INFO("beta " << beta << " deg, " << s.particles.size() << " balls: " << o.describe()
               << "; worst residual over the second half " << worst_late << "; max speed " << vmax
               << " m/s; shaft work " << sim.ledger().wall_work << " J; in thread: " << in_thread);

  CHECK(o.finite);
  CHECK(o.escaped.empty());
  CHECK(in_thread.empty());
  if (o.tripped) {
    // Allowed outcome: a guard with its full diagnostic.
    CHECK(contains(o.guard, "step "));
    CHECK(contains(o.guard, "dt_crit = "));
    CHECK(contains(o.guard, "suggested dt <= "));
  } else {
    CHECK(o.steps == s.steps);
    CHECK(o.final_residual < 0.01);
    CHECK(worst_late < 0.01);
    CHECK(vmax < 3.0);  // a few times the tip speed at most
    CHECK(o.worst_overlap < 0.5);
  }
}
