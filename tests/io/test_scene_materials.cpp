/// The `materials` block and the `material` key of particle blocks and walls (docs/scenes.md
/// "Materials"): the pair rules of physics/material_table.hpp in the scene's table, the envelope the
/// step limits read, the balls' materials and densities, and the refusals naming key and value.
#include <fstream>
#include <iterator>
#include <span>
#include <string>

#include <catch2/catch.hpp>

#include "io/scene.hpp"
#include "scene_error_of.hpp"
#include "io/yaml_map.hpp"
#include "physics/ball_changes.hpp"
#include "physics/hertz_mindlin_law.hpp"
#include "physics/simulation.hpp"

using namespace pressdem;

namespace {

/// A ball of each material on a floor (no material) and a side plane (material `steel`).
std::string scene_text(const std::string& material, const std::string& materials,
                       const std::string& second_ball = "material: hull") {
  return "name: mixed\n"
         "material: {" + material + "}\n"
         "materials:\n" + materials +
         "gravity: [0, 0, -9.81]\n"
         "walls:\n"
         "  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}\n"
         "  - {name: side, type: plane, point: [-0.1, 0, 0], normal: [1, 0, 0], material: steel}\n"
         "particles:\n"
         "  - ball: {position: [0, 0, 0.004], radius: 0.002}\n"
         "  - ball: {position: [0.01, 0, 0.004], radius: 0.003, " + second_ball + "}\n"
         "time: {steps: 10}\n";
}

const std::string kHertzSeed =
    "density: 1100, contact_law: hertz_mindlin, young_modulus: 1.5e8, poisson_ratio: 0.25, restitution: 0.5, "
    "friction: 0.4, wall_friction: 0.36, wall_young_modulus: 2e11, wall_poisson_ratio: 0.3";
const std::string kHertzOthers =
    "  hull: {density: 700, young_modulus: 5.0e7, poisson_ratio: 0.35, restitution: 0.3, friction: 0.6}\n"
    "  steel: {density: 7800, young_modulus: 2.0e11, poisson_ratio: 0.3, restitution: 0.8, friction: 0.2}\n";

}  // namespace

TEST_CASE("hertz_mindlin materials: pair rules for balls and walls, the envelope, the balls' materials",
          "[unit][scene][materials]") {
  const Scene s = parse_scene(scene_text(kHertzSeed, kHertzOthers), "m.yaml");
  const MaterialTable& t = s.config.materials;
  REQUIRE(t.ball_materials == 3);  // default, hull, steel
  REQUIRE(t.walls == 2);
  CHECK(s.config.contact_model.name == "hertz_mindlin");
  CHECK(s.config.contact_model.material_pairs);
  const HertzMaterial seed{1.5e8, 0.25, 0.5}, hull{5.0e7, 0.35, 0.3}, steel{2.0e11, 0.3, 0.8};
  // ball-ball seed-hull: E* and G* of both, the smaller restitution (0.3) and friction (0.4)
  const ContactParameters& sh = t.pair[0 * 3 + 1];
  CHECK(sh.contact_modulus == Approx(hertz_contact_modulus(seed, hull)).epsilon(1e-14));
  CHECK(sh.shear_contact_modulus == Approx(mindlin_contact_modulus(seed, hull)).epsilon(1e-14));
  CHECK(sh.viscous_ratio == Approx(restitution_damping_ratio(0.3)).epsilon(1e-14));
  CHECK(sh.friction == 0.4);
  CHECK(t.pair[1 * 3 + 0].contact_modulus == sh.contact_modulus);  // symmetric
  // seed-seed is the seed's own, as in a scene of seeds alone
  CHECK(t.pair[0].contact_modulus == Approx(hertz_contact_modulus(seed, seed)).epsilon(1e-14));
  CHECK(t.pair[0].friction == 0.4);
  // the floor has no material: each ball material's wall_* values (hull's default to its own)
  const HertzMaterial wall_of_seed{2e11, 0.3, 0.5};
  CHECK(t.wall[0 * 2 + 0].contact_modulus == Approx(hertz_contact_modulus(seed, wall_of_seed)).epsilon(1e-14));
  CHECK(t.wall[0 * 2 + 0].friction == 0.36);
  CHECK(t.wall[1 * 2 + 0].contact_modulus == Approx(hertz_contact_modulus(hull, hull)).epsilon(1e-14));
  CHECK(t.wall[1 * 2 + 0].friction == 0.6);
  // the side is steel: the pair rule with steel's own values (its restitution 0.8, friction 0.2)
  CHECK(t.wall[0 * 2 + 1].contact_modulus == Approx(hertz_contact_modulus(seed, steel)).epsilon(1e-14));
  CHECK(t.wall[0 * 2 + 1].friction == 0.2);
  CHECK(t.wall[0 * 2 + 1].viscous_ratio == Approx(restitution_damping_ratio(0.5)).epsilon(1e-14));
  // ball-wall reference stiffness: R* = r of the smallest ball (2 mm), at 1 % of it
  CHECK(t.wall[0 * 2 + 1].kn == Approx(2 * hertz_contact_modulus(seed, steel) * std::sqrt(0.002 * 0.00002)).epsilon(1e-12));
  // the envelope: the stiffest pair's stiffness and the largest damping ratio among the balls'
  // materials (seed and hull; no ball is steel)
  double stiffest = 0.0, most_damped = 0.0;
  for (int k : {0, 1, 3, 4}) {
    stiffest = std::max(stiffest, t.pair[k].kn);
    most_damped = std::max(most_damped, t.pair[k].viscous_ratio);
  }
  CHECK(t.pair[8].kn > stiffest);
  CHECK(s.config.particle_contact.kn == stiffest);
  CHECK(s.config.particle_contact.viscous_ratio == most_damped);
  // the balls: materials 0 and 1, masses from their densities
  REQUIRE(s.particles.holds(OptionalField::material));
  CHECK(s.particles.material[0] == 0);
  CHECK(s.particles.material[1] == 1);
  CHECK(s.particles.mass[1] == Approx(700 * 4.0 / 3.0 * M_PI * 0.003 * 0.003 * 0.003).epsilon(1e-14));
  // the Rayleigh step: the smallest of the balls' own (seed, 2 mm; hull, 3 mm)
  const double g_seed = 1.5e8 / 2.5, g_hull = 5.0e7 / 2.7;
  const double seed_dt = M_PI * 0.002 * std::sqrt(1100 / g_seed) / (0.1631 * 0.25 + 0.8766);
  const double hull_dt = M_PI * 0.003 * std::sqrt(700 / g_hull) / (0.1631 * 0.35 + 0.8766);
  CHECK(s.dt_critical == Approx(std::min(seed_dt, hull_dt)).epsilon(1e-12));
}

TEST_CASE("linear materials: stiffnesses in series doubled, the smaller friction", "[unit][scene][materials]") {
  const Scene s = parse_scene(
      scene_text("density: 1000, normal_stiffness: 2000, friction: 0.3, wall_normal_stiffness: 5000, wall_friction: 0.25",
                 "  hull: {density: 700, normal_stiffness: 1000, shear_stiffness: 600, friction: 0.5}\n"
                 "  steel: {density: 7800, normal_stiffness: 1e6, friction: 0.1}\n"),
      "m.yaml");
  const MaterialTable& t = s.config.materials;
  REQUIRE(t.ball_materials == 3);
  CHECK(t.pair[0].kn == 2000);  // one material with itself: its own stiffness, exactly
  CHECK(t.pair[0 * 3 + 1].kn == Approx(2 * 2000.0 * 1000 / 3000).epsilon(1e-15));
  CHECK(t.pair[0 * 3 + 1].ks == Approx(2 * 2000.0 * 600 / 2600).epsilon(1e-15));
  CHECK(t.pair[0 * 3 + 1].friction == 0.3);
  CHECK(t.wall[0 * 2 + 0].kn == 5000);  // the floor: the seed's wall_normal_stiffness
  CHECK(t.wall[0 * 2 + 0].friction == 0.25);
  CHECK(t.wall[1 * 2 + 1].kn == Approx(2 * 1000.0 * 1e6 / (1e6 + 1000)).epsilon(1e-15));  // hull on steel
  CHECK(t.wall[1 * 2 + 1].friction == 0.1);
  // the envelope over the materials balls have (no ball is steel): seed-seed, and the seed's floor
  CHECK(t.pair[2 * 3 + 2].kn == 1e6);
  CHECK(s.config.particle_contact.kn == 2000);
  CHECK(s.config.wall_contact.kn == 5000);
}

TEST_CASE("a wall material alone makes a table; one material and none, the plain law", "[unit][scene][materials]") {
  const Scene s = parse_scene(scene_text("density: 1000, normal_stiffness: 2000",
                                         "  steel: {density: 7800, normal_stiffness: 1e6}\n", "material: default"),
                              "m.yaml");
  CHECK(s.config.materials.used());  // the side plane is steel; both balls are of the default material
  CHECK(s.config.materials.ball_materials == 2);
  CHECK(s.config.contact_model.material_pairs);
  CHECK(!s.particles.holds(OptionalField::material));  // the run enables it (all 0)
  const std::string single = "name: one\nmaterial: {density: 1000, normal_stiffness: 2000}\n"
                             "particles:\n  - ball: {position: [0, 0, 0], radius: 0.001, material: default}\n"
                             "  - ball: {position: [0.01, 0, 0], radius: 0.001}\ntime: {steps: 1}\n";
  const Scene one = parse_scene(single, "one.yaml");
  CHECK(!one.config.materials.used());
  CHECK(!one.config.contact_model.material_pairs);
  CHECK(!one.particles.holds(OptionalField::material));
}

TEST_CASE("material names and keys are checked, naming the key, the value and what was expected",
          "[unit][scene][materials]") {
  CHECK(test::scene_error_of(scene_text(kHertzSeed, kHertzOthers, "material: husk")) ==
        "bad.yaml:12: particles[1].ball.material: found 'husk', expected the name of a material: one of default, "
        "hull, steel (default: the scene's `material`; more under `materials`)");
  CHECK(test::scene_error_of(scene_text(kHertzSeed, "  default: {density: 700}\n")) ==
        "bad.yaml:4: materials: found the name 'default', expected a material name of 1 to 64 letters, digits, '_' or "
        "'-', not 'default' (the scene's `material`)");
  CHECK(test::scene_error_of(scene_text(kHertzSeed, "  hull: {density: 700, contact_law: linear, normal_stiffness: 10}\n")) ==
        "bad.yaml:4: materials.hull.contact_law: found 'linear', expected the scene's law 'hertz_mindlin' or none "
        "(one law per scene)");
  CHECK(test::scene_error_of(scene_text(kHertzSeed, "  hull: {from: none.yaml}\n")) ==
        "bad.yaml:4: materials.hull.from: none.yaml: no such file");
  CHECK(test::scene_error_of(scene_text(kHertzSeed, "  hull: {density: 700, young_modulus: -5}\n")).find(
            "materials.hull.young_modulus: found '-5', expected a number > 0") != std::string::npos);
  CHECK(test::scene_error_of(scene_text(kHertzSeed, "  hull: {density: 700, young_modulus: 5e7, poisson_ratio: 0.3, "
                                        "restitution: 0.5, frictio: 0.3}\n"))
            .find("materials.hull.frictio: unknown key (did you mean 'friction'?)") != std::string::npos);
}

TEST_CASE("a feed names its balls' material: their density, the envelope, the inserted balls' field",
          "[unit][scene][materials]") {
  std::ifstream in("configs/tiny_continuous.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  REQUIRE(!text.empty());  // ctest runs in the repository root
  auto insert_after = [&](const std::string& anchor, const std::string& lines) {
    const std::size_t at = text.find(anchor);
    REQUIRE(at != std::string::npos);
    text.insert(at + anchor.size(), lines);
  };
  insert_after("  friction: 0.1\n", "materials:\n  hull: {density: 300, normal_stiffness: 8000}\n");
  insert_after("    solid_fraction: 0.5\n", "    material: hull\n");
  const Scene s = parse_scene(text, "configs/tiny_continuous.yaml");
  REQUIRE(s.flow);
  REQUIRE(s.flow->feed);
  CHECK(s.flow->feed->material == 1);
  CHECK(s.flow->feed->density == 300);
  CHECK(s.config.particle_contact.kn == 8000);  // hull-hull: fed balls count among the balls' materials

  Simulation sim(s.config, s.particles, s.walls);
  NewBall hull;
  hull.position = Vec3(0.0, 0.022, 0.03);
  hull.radius = 0.0035;
  hull.density = 300;
  hull.material = 1;
  const std::vector<std::uint32_t> ids = sim.insert_balls(std::span<const NewBall>(&hull, 1));
  const ParticleStore& p = sim.particles();
  CHECK(p.material[p.index_of_id[ids[0]]] == 1);
  CHECK(p.material[p.index_of_id[0]] == 0);
  hull.material = 2;
  CHECK_THROWS_WITH(sim.insert_balls(std::span<const NewBall>(&hull, 1)),
                    "cannot insert a ball of material 2: the scene has 2");
}
