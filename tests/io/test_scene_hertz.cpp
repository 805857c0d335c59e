/// The hertz_mindlin law's scene keys (docs/scenes.md, material): the elastic constants and their
/// pair rules, the walls' own constants, the Rayleigh step as dt_crit with the law's default
/// dt_fraction, the restitution dashpots under the viscous model, and the refusals naming the key
/// and the value.
#include <cmath>
#include <numbers>
#include <string>

#include <catch2/catch.hpp>

#include "core/time_step.hpp"
#include "io/scene.hpp"
#include "scene_error_of.hpp"
#include "io/yaml_map.hpp"
#include "physics/hertz_mindlin_law.hpp"

using namespace pressdem;

namespace {

/// Two 3.5 mm balls on a floor with the Hertz-Mindlin law; `material` is extra material lines,
/// `damping` the damping section's lines (or "").
std::string hertz_scene(const std::string& material, const std::string& damping = "") {
  return "name: hertz\n"
         "material:\n"
         "  density: 1000\n"
         "  contact_law: hertz_mindlin\n"
         "  friction: 0.3\n" +
         material + (damping.empty() ? "" : "damping:\n" + damping) +
         "gravity: [0, 0, -9.81]\n"
         "particles:\n"
         "  - ball: {position: [0, 0, 0.004], radius: 0.0035}\n"
         "  - ball: {position: [0.008, 0, 0.004], radius: 0.002}\n"
         "walls:\n"
         "  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}\n"
         "time:\n"
         "  steps: 10\n";
}

const std::string kElastic =
    "  young_modulus: 1.0e8\n"
    "  poisson_ratio: 0.3\n"
    "  restitution: 0.5\n";

}  // namespace

TEST_CASE("hertz_mindlin scene: pair rules, walls, Rayleigh step and dashpots", "[unit][scene][hertz]") {
  const Scene s = parse_scene(hertz_scene(kElastic + "  wall_young_modulus: 2.0e11\n  wall_poisson_ratio: 0.25\n"), "h.yaml");
  const double e = 1e8, nu = 0.3;
  CHECK(s.config.contact_model.name == "hertz_mindlin");
  // 1/E* = 2 (1 - nu^2) / E, 1/G* = 4 (2 - nu)(1 + nu) / E for equal balls
  CHECK(s.config.particle_contact.contact_modulus == Approx(e / (2 * (1 - nu * nu))).epsilon(1e-14));
  CHECK(s.config.particle_contact.shear_contact_modulus == Approx(e / (4 * (2 - nu) * (1 + nu))).epsilon(1e-14));
  // against the steel-like wall: 1/E* = (1 - nu^2)/E + (1 - 0.25^2)/2e11
  CHECK(s.config.wall_contact.contact_modulus == Approx(1.0 / ((1 - nu * nu) / e + (1 - 0.0625) / 2e11)).epsilon(1e-14));
  CHECK(s.config.wall_contact.shear_contact_modulus ==
        Approx(1.0 / (2 * (2 - nu) * (1 + nu) / e + 2 * 1.75 * 1.25 / 2e11)).epsilon(1e-14));
  CHECK(s.config.particle_contact.friction == 0.3);
  // restitution 0.5: damping ratio -ln e / sqrt(ln^2 e + pi^2) = 0.2155, under the viscous model (the law's default)
  CHECK(s.config.damping == DampingModel::viscous);
  CHECK(s.config.particle_contact.viscous_ratio == Approx(0.21545).epsilon(1e-4));
  CHECK(s.config.wall_contact.viscous_ratio == s.config.particle_contact.viscous_ratio);
  // dt_crit: the Rayleigh step of the smaller ball (r = 2 mm), G = E / (2 (1 + nu)); dt = 0.3 of it
  const double rayleigh = std::numbers::pi * 0.002 * std::sqrt(1000 / (e / 2.6)) / (0.1631 * nu + 0.8766);
  CHECK(s.dt_critical == Approx(rayleigh).epsilon(1e-12));
  CHECK(s.dt_single_contact == Approx(rayleigh).epsilon(1e-12));
  CHECK(s.config.dt == Approx(kDefaultHertzDtFraction * rayleigh).epsilon(1e-12));
  // the guards' and the servo's stiffness: the tangent stiffness at 1 % of the smallest radius
  CHECK(s.config.particle_contact.kn ==
        Approx(2 * s.config.particle_contact.contact_modulus * std::sqrt(0.001 * 0.00002)).epsilon(1e-12));
  CHECK(s.config.wall_contact.kn == Approx(2 * s.config.wall_contact.contact_modulus * std::sqrt(0.002 * 0.00002)).epsilon(1e-12));
}

TEST_CASE("hertz_mindlin scene: an elastic material may use local damping", "[unit][scene][hertz]") {
  const Scene s = parse_scene(hertz_scene("  young_modulus: 1.0e8\n  poisson_ratio: 0.3\n  restitution: 1\n",
                                          "  model: local\n"),
                              "h.yaml");
  CHECK(s.config.damping == DampingModel::local);
  CHECK(s.config.particle_contact.viscous_ratio == 0.0);
}

TEST_CASE("hertz_mindlin scene: bad values are refused naming the key and the value", "[unit][scene][hertz]") {
  CHECK(test::scene_error_of(hertz_scene("  young_modulus: 0\n  poisson_ratio: 0.3\n  restitution: 0.5\n")) ==
        "bad.yaml:6: material.young_modulus: found '0', expected a number > 0");
  CHECK(test::scene_error_of(hertz_scene("  young_modulus: 1e8\n  poisson_ratio: 0.5\n  restitution: 0.5\n")) ==
        "bad.yaml:7: material.poisson_ratio: found '0.5', expected a number in (-1, 0.5)");
  CHECK(test::scene_error_of(hertz_scene("  young_modulus: 1e8\n  poisson_ratio: -1\n  restitution: 0.5\n")) ==
        "bad.yaml:7: material.poisson_ratio: found '-1', expected a number in (-1, 0.5)");
  CHECK(test::scene_error_of(hertz_scene("  young_modulus: 1e8\n  poisson_ratio: 0.3\n  restitution: 0\n")) ==
        "bad.yaml:8: material.restitution: found '0', expected a number in (0, 1]");
  CHECK(test::scene_error_of(hertz_scene("  young_modulus: 1e8\n  poisson_ratio: 0.3\n  restitution: 1.2\n")) ==
        "bad.yaml:8: material.restitution: found '1.2', expected a number in (0, 1]");
  CHECK(test::scene_error_of(hertz_scene(kElastic + "  wall_poisson_ratio: 0.7\n")) ==
        "bad.yaml:9: material.wall_poisson_ratio: found '0.7', expected a number in (-1, 0.5)");
}

TEST_CASE("hertz_mindlin scene: the keys it needs, and the ones it does not take", "[unit][scene][hertz]") {
  CHECK(test::scene_error_of(hertz_scene("  poisson_ratio: 0.3\n  restitution: 0.5\n")) ==
        "bad.yaml:3: material.young_modulus: found nothing (the key is required), expected a number > 0");
  CHECK(test::scene_error_of(hertz_scene(kElastic + "  normal_stiffness: 2000\n")) ==
        "bad.yaml:9: material.normal_stiffness: found '2000', expected no stiffness with contact_law hertz_mindlin "
        "(it derives its stiffness from young_modulus and poisson_ratio)");
  CHECK(test::scene_error_of(hertz_scene(kElastic, "  model: local\n")) ==
        "bad.yaml:10: damping.model: found 'local', expected viscous with contact_law hertz_mindlin and a restitution "
        "below 1 (the viscous model books the restitution dashpots' work), or material.restitution and "
        "wall_restitution 1");
  CHECK(test::scene_error_of(hertz_scene(kElastic, "  model: viscous\n  coefficient: 0.2\n")) ==
        "bad.yaml:11: damping.coefficient: found '0.2', expected no coefficient with contact_law hertz_mindlin: its "
        "dashpots follow material.restitution");
  // the linear law does not take the elastic constants
  const std::string linear = "name: l\nmaterial:\n  density: 1000\n  normal_stiffness: 2000\n  young_modulus: 1e8\n"
                             "particles:\n  - ball: {position: [0, 0, 0.004], radius: 0.0035}\ntime:\n  dt: 1e-5\n  steps: 1\n";
  CHECK(test::scene_error_of(linear).find("bad.yaml:5: material.young_modulus: unknown key") == 0);
}
