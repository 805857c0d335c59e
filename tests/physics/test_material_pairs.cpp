/// Materials per ball and per wall (docs/scenes.md "Materials"): head-on impacts of balls of one
/// material and of two, and of a ball on a plane of another material, in one run, each against
/// Hertz's analytic impact (Johnson 1985, §11.4) with the pair's E*, R* and m*, and the linear
/// law's paired stiffness against the contact time of a spring, pi sqrt(m* / k).
#include <cmath>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "io/scene.hpp"
#include "physics/hertz_mindlin_law.hpp"
#include "physics/simulation.hpp"

using namespace pressdem;
using std::numbers::pi;

namespace {

constexpr double kRadius = 0.005;  // m
constexpr double kSpeed = 0.5;     // m/s, of each body towards the other

/// Three collisions far apart: ids 0, 1 of the default material; ids 2 (default), 3 (`stiff`);
/// id 4 (default) onto the plane z = 0 of material `stiff`. laws: the material lines.
std::string impacts_scene(const std::string& default_material, const std::string& stiff_material) {
  const std::string gap = std::to_string(kRadius * 1.0001);
  return "name: impacts\n"
         "material: {" + default_material + "}\n"
         "materials:\n"
         "  stiff: {" + stiff_material + "}\n"
         "gravity: [0, 0, 0]\n"
         "damping: {model: viscous}\n"
         "walls:\n"
         "  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1], material: stiff}\n"
         "particles:\n"
         "  - ball: {position: [-" + gap + ", 0, 0.1], radius: 0.005, velocity: [0.5, 0, 0]}\n"
         "  - ball: {position: [" + gap + ", 0, 0.1], radius: 0.005, velocity: [-0.5, 0, 0]}\n"
         "  - ball: {position: [-" + gap + ", 0.1, 0.1], radius: 0.005, velocity: [0.5, 0, 0]}\n"
         "  - ball: {position: [" + gap + ", 0.1, 0.1], radius: 0.005, velocity: [-0.5, 0, 0], material: stiff}\n"
         "  - ball: {position: [0, 0.2, " + gap + "], radius: 0.005, velocity: [0, 0, -0.5]}\n"
         "time: {steps: 1, dt_fraction: 0.05}\n";
}

/// Largest overlap (m) and contact time (s) of each of the three collisions, stepping until all
/// have ended.
struct Collision {
  double largest_overlap = 0.0;
  double contact_time = 0.0;
};

std::array<Collision, 3> run_impacts(const Scene& scene) {
  Simulation sim(scene.config, scene.particles, scene.walls);
  std::array<Collision, 3> c{};
  std::array<bool, 3> ended{};
  const double dt = sim.config().dt;
  for (int step = 0; step < 200000 && !(ended[0] && ended[1] && ended[2]); ++step) {
    sim.step();
    const ParticleStore& p = sim.particles();
    auto at = [&](std::uint32_t id) { return p.index_of_id[id]; };
    const double pair_overlaps[2] = {
        2 * kRadius - (p.position[at(1)] - p.position[at(0)]).norm(),
        2 * kRadius - (p.position[at(3)] - p.position[at(2)]).norm()};
    const double overlaps[3] = {pair_overlaps[0], pair_overlaps[1], kRadius - p.position[at(4)].z()};
    for (int k = 0; k < 3; ++k) {
      if (overlaps[k] > 0.0) {
        c[k].largest_overlap = std::max(c[k].largest_overlap, overlaps[k]);
        c[k].contact_time += dt;
      } else if (c[k].contact_time > 0.0) {
        ended[k] = true;
      }
    }
  }
  REQUIRE((ended[0] && ended[1] && ended[2]));
  return c;
}

double ball_mass(double density) { return density * 4.0 / 3.0 * pi * kRadius * kRadius * kRadius; }

}  // namespace

TEST_CASE("hertz_mindlin: each pair of materials collides with its own E*, R* and m*", "[physics][materials]") {
  const HertzMaterial soft{1.0e7, 0.3, 1.0}, stiff{1.0e9, 0.2, 1.0};
  const Scene scene = parse_scene(
      impacts_scene("density: 1000, contact_law: hertz_mindlin, young_modulus: 1.0e7, poisson_ratio: 0.3, restitution: 1",
                    "density: 3000, young_modulus: 1.0e9, poisson_ratio: 0.2, restitution: 1"),
      "impacts.yaml");
  REQUIRE(scene.config.materials.used());
  const std::array<Collision, 3> c = run_impacts(scene);
  const double m_soft = ball_mass(1000), m_stiff = ball_mass(3000);
  struct Expected {
    double contact_modulus, effective_radius, effective_mass, speed;
  };
  const Expected expected[3] = {
      {hertz_contact_modulus(soft, soft), kRadius / 2, m_soft / 2, 2 * kSpeed},
      {hertz_contact_modulus(soft, stiff), kRadius / 2, m_soft * m_stiff / (m_soft + m_stiff), 2 * kSpeed},
      {hertz_contact_modulus(soft, stiff), kRadius, m_soft, kSpeed}};
  for (int k = 0; k < 3; ++k) {
    INFO("collision " << k << " (0: default-default, 1: default-stiff, 2: default on the stiff plane)");
    const Expected& e = expected[k];
    // Johnson (1985): delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5)
    const double overlap = std::pow(15 * e.effective_mass * e.speed * e.speed / (16 * e.contact_modulus * std::sqrt(e.effective_radius)), 0.4);
    const double time = 2.87 * std::pow(e.effective_mass * e.effective_mass /
                                            (e.effective_radius * e.contact_modulus * e.contact_modulus * e.speed), 0.2);
    // Tolerances: the step is under 0.4 % of each contact time; 2.87 is Johnson's rounded constant (0.1 %).
    CHECK(c[k].largest_overlap == Approx(overlap).epsilon(0.005));
    CHECK(c[k].contact_time == Approx(time).epsilon(0.01));
  }
  // The three differ by more than the tolerances: the loops read each pair's own parameters.
  CHECK(c[1].largest_overlap < 0.9 * c[0].largest_overlap);
}

TEST_CASE("linear: paired stiffness 2 ka kb / (ka + kb) sets each contact's time", "[physics][materials]") {
  const Scene scene = parse_scene(impacts_scene("density: 1000, normal_stiffness: 1000, friction: 0.2",
                                                "density: 3000, normal_stiffness: 9000, friction: 0.5"),
                                  "impacts.yaml");
  REQUIRE(scene.config.materials.used());
  const std::array<Collision, 3> c = run_impacts(scene);
  const double m_soft = ball_mass(1000), m_stiff = ball_mass(3000), paired = 2 * 1000.0 * 9000 / 10000;
  const double expected[3] = {pi * std::sqrt(m_soft / 2 / 1000), pi * std::sqrt(m_soft * m_stiff / (m_soft + m_stiff) / paired),
                              pi * std::sqrt(m_soft / paired)};
  for (int k = 0; k < 3; ++k) {
    INFO("collision " << k);
    CHECK(c[k].contact_time == Approx(expected[k]).epsilon(0.01));  // the step: 0.2 % of the shortest
  }
}
