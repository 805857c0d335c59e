/// The filled reference scene (configs/okb1_fill.yaml: casing, shaft, 90 deg worm, inlet cover and
/// a static outlet cover, 1172 balls of the structured fill) run with the worm and shaft turning at
/// pi rad/s (Table 1 of the paper). Checks containment (no ball centre inside the thread solid, the
/// shaft or a cover, or outside the casing) and the energy ledger with moving walls:
///   wall work = delta(kinetic + spring) + slip + damping - gravity work
/// (ARCHITECTURE.md §4), i.e. EnergyLedger::residual() small against the wall work.
///
/// Two runs: a short one for the regular suite and a full revolution (2 s, 62500 steps) labelled
/// validation (hidden Catch2 tag [.validation], its own ctest entry).
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <variant>

#include <catch2/catch.hpp>
#include <omp.h>

#include "io/scene.hpp"
#include "physics/simulation.hpp"

using namespace pressdem;
using std::numbers::pi;

namespace {

int wall_index(const std::vector<Wall>& walls, const std::string& name) {
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls[k].name == name) return static_cast<int>(k);
  FAIL("no wall named " << name);
  return -1;
}

struct SceneRun {
  std::size_t balls = 0;
  std::uint64_t steps = 0;
  double worst_overlap = 0.0;          ///< max over steps of max_overlap_fraction() (-)
  double worst_overlap_time = 0.0;     ///< s
  double min_centre_distance = 1e300;  ///< min over checks, balls and walls of the centre's signed distance (m)
  std::string min_centre_wall;
  std::size_t centres_inside = 0;      ///< (ball, check) with a centre on the wrong side of some wall
  std::size_t thread_contains = 0;     ///< (ball, check) with Worm::contains(centre)
  std::size_t full_checks = 0;
  EnergyLedger ledger;
  double worst_relative_residual = 0.0;  ///< max over steps of |residual| / |wall work| once wall work is 1e-6 J
  double worm_work = 0.0, shaft_work = 0.0;
  double max_speed = 0.0;              ///< max over steps and balls of |v| (m/s)
  double dt = 0.0;                     ///< s
  int check_every = 1;
  double seconds = 0.0;                ///< wall-clock time of the run
};

/// Runs the scene for `duration` s; every step records max_overlap_fraction() and the largest ball
/// speed, every `check_every` steps every ball centre is tested against every wall (1 ms a check, 2.5
/// times the step). Between two checks a centre moves at most max speed * check_every * dt and a
/// surface at most (worm tip speed) * check_every * dt; report_and_check() asserts that the sum is
/// below the smallest centre-to-surface distance seen at any check, so no centre can have reached a
/// surface between two checks.
SceneRun run_scene(double duration, int check_every) {
  Scene scene = read_scene("configs/okb1_fill.yaml");
  const int worm = wall_index(scene.walls, "worm");
  const int shaft = wall_index(scene.walls, "shaft");
  scene.walls[worm].motion.angular_velocity = pi;   // Table 1: shaft and worm pi rad/s
  scene.walls[shaft].motion.angular_velocity = pi;  // the outlet cover stays still (test simulations, section 2.4)
  const Worm& worm_shape = std::get<Worm>(scene.walls[worm].shape);

  SceneRun r;
  r.balls = scene.particles.size();
  Simulation sim(scene.config, std::move(scene.particles), scene.walls);
  sim.initialise();
  const auto steps = static_cast<std::uint64_t>(std::llround(duration / sim.config().dt));
  const auto start = std::chrono::steady_clock::now();
  auto full_check = [&] {
    ++r.full_checks;
    const ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      bool inside = false;
      for (const Wall& w : sim.walls()) {
        const double d = w.signed_distance(p.position[i]);
        if (d < r.min_centre_distance) {
          r.min_centre_distance = d;
          r.min_centre_wall = w.name;
        }
        if (d <= 0.0) inside = true;
      }
      if (inside) ++r.centres_inside;
      if (worm_shape.contains(sim.walls()[worm].motion.to_body(p.position[i]))) ++r.thread_contains;
    }
  };
  full_check();
  for (std::uint64_t s = 1; s <= steps; ++s) {
    sim.step();
    if (sim.max_overlap_fraction() > r.worst_overlap) {
      r.worst_overlap = sim.max_overlap_fraction();
      r.worst_overlap_time = sim.time();
    }
    const EnergyLedger& l = sim.ledger();
    if (std::abs(l.wall_work) > 1e-6)
      r.worst_relative_residual = std::max(r.worst_relative_residual, std::abs(l.residual() / l.wall_work));
    for (const Vec3& v : sim.particles().velocity) r.max_speed = std::max(r.max_speed, v.squaredNorm());
    if (s % check_every == 0 || s == steps) full_check();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.steps = steps;
  r.max_speed = std::sqrt(r.max_speed);
  r.dt = sim.config().dt;
  r.check_every = check_every;
  r.ledger = sim.ledger();
  r.worm_work = sim.wall_loads()[worm].work;
  r.shaft_work = sim.wall_loads()[shaft].work;
  return r;
}

void report_and_check(const SceneRun& r, double duration, double residual_tolerance) {
  const EnergyLedger& l = r.ledger;
  const double delta_mechanical = l.mechanical() - l.initial_mechanical;
  std::printf("press_scene_run: %.2f s (%llu steps, %zu balls) in %.1f s wall clock\n", duration,
              static_cast<unsigned long long>(r.steps), r.balls, r.seconds);
  std::printf("press_scene_run:   worst overlap %.4f of the radius (at t = %.4f s); closest centre %.3e m from "
              "wall '%s'; %zu full containment checks\n",
              r.worst_overlap, r.worst_overlap_time, r.min_centre_distance, r.min_centre_wall.c_str(), r.full_checks);
  std::printf("press_scene_run:   fastest ball %.4f m/s: at most %.3e m between two containment checks\n",
              r.max_speed, r.max_speed * r.check_every * r.dt);
  std::printf("press_scene_run:   wall work %.6e J (worm %.6e, shaft %.6e); delta(kinetic + spring) %.6e + slip "
              "%.6e + damping %.6e - gravity work %.6e; ledger residual %.3e J = %.3e of the wall work (worst "
              "|residual / wall work| over the run once the wall work passed 1e-6 J: %.3e)\n",
              l.wall_work, r.worm_work, r.shaft_work, delta_mechanical, l.slip, l.damping, l.gravity_work,
              l.residual(), l.residual() / l.wall_work, r.worst_relative_residual);
  INFO("worst overlap " << r.worst_overlap << ", closest centre " << r.min_centre_distance << " m from "
                        << r.min_centre_wall << ", residual " << l.residual() << " J of wall work " << l.wall_work
                        << " J");
  // Containment: every centre strictly on the free side of every wall, none in the thread material.
  CHECK(r.centres_inside == 0);
  CHECK(r.thread_contains == 0);
  CHECK(r.min_centre_distance > 0.0);
  const double tip_speed = pi * 0.030;  // fastest wall point: the worm's tip at pi rad/s
  CHECK((r.max_speed + tip_speed) * r.check_every * r.dt < r.min_centre_distance);
  // A ball whose centre reaches a surface has overlap 1; the guard stops at 0.5 (guards.hpp).
  CHECK(r.worst_overlap < 0.5);
  // Energy closure (ARCHITECTURE.md §4): the turning worm and shaft are the only walls doing work.
  CHECK(l.wall_work > 0.0);
  CHECK(l.wall_work == Approx(r.worm_work + r.shaft_work).epsilon(1e-9));
  CHECK(std::abs(l.residual()) < residual_tolerance * l.wall_work);
}

}  // namespace

TEST_CASE("filled reference scene, worm turning, 0.25 s: containment and energy ledger", "[physics][press][scene]") {
  // The first 0.1 s are the fill collapsing under gravity (gravity work 6e-3 J, ledger residual ~1e-5 J
  // from contact onsets) while the worm has done only 5e-4 J: the residual is measured against the
  // wall work once that has grown past it.
  const double duration = 0.25;
  const SceneRun r = run_scene(duration, 10);
  report_and_check(r, duration, 0.01);
}

TEST_CASE("filled reference scene, one worm revolution (2 s): containment and energy ledger",
          "[.validation][press][scene]") {
  const double duration = 2.0;  // one revolution at pi rad/s
  const SceneRun r = run_scene(duration, 10);
  report_and_check(r, duration, 0.01);
}

TEST_CASE("wall candidates from the clearance bounds equal an exact query of every wall at every list build",
          "[physics][press][candidates]") {
  // update_wall_candidates skips the exact distance of a wall while the clearance bound stored at an
  // earlier build, minus the ball's and the wall's motion since, stays above the skin. Brute force:
  // at every build of 1400 steps of the tiny press (worm and covers turning, re-sort at step 500), every
  // ball against every wall: the mask must be exactly {w : signed distance < radius + skin / 2} (half the
  // skin: only the ball moves, by at most skin/2 less the wall's own displacement).
  omp_set_num_threads(1);
  Scene scene = read_scene("configs/tiny_press.yaml");
  Simulation sim(scene.config, std::move(scene.particles), scene.walls);
  sim.initialise();
  std::size_t builds = 0, candidates = 0, mismatches = 0;
  std::size_t last_build = 0;
  const double reach = 0.5 * sim.config().skin;
  for (int s = 0; s < 1400; ++s) {
    sim.step();
    if (sim.neighbours().rebuild_count() == last_build) continue;
    last_build = sim.neighbours().rebuild_count();
    ++builds;
    const ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::uint32_t exact = 0;
      for (std::size_t w = 0; w < sim.walls().size(); ++w)
        if (sim.walls()[w].signed_distance(p.position[i]) < p.radius[i] + reach) exact |= 1u << w;
      candidates += std::popcount(exact);
      mismatches += exact != sim.wall_candidates()[i];
    }
  }
  INFO(builds << " list builds, " << candidates << " (ball, wall) candidates, " << mismatches << " masks differ");
  REQUIRE(builds > 10);
  REQUIRE(candidates > 1000);
  CHECK(mismatches == 0);
}
