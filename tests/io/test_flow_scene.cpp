/// The flow block of a continuous press (io/scene_flow.cpp): a good scene reads with its feed,
/// outlets and domain; bad ones are refused naming the key, the value and what was expected.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/scene.hpp"
#include "scene_error_of.hpp"
#include "io/yaml_map.hpp"

using namespace pressdem;

namespace {

/// A short head fed 20 kg/h of 7 mm balls, discharged through a 9 mm choke gap; it starts empty.
const std::string kFlowScene =
    "name: tiny_flow\n"
    "material: {density: 500, normal_stiffness: 2000, shear_stiffness: 2000, friction: 0.1}\n"
    "damping: {model: local, coefficient: 0.14}\n"
    "gravity: [0, -9.81, 0]\n"
    "walls:\n"
    "  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.2}\n"
    "  - {name: shaft, type: shaft, radius: 0.015, z_min: 0.0, z_max: 0.2}\n"
    "  - {name: back, type: cover, z: 0.0, inner_radius: 0.015, outer_radius: 0.030, facing: +z}\n"
    "  - {name: choke, type: cover, z: 0.15, inner_radius: 0.024, outer_radius: 0.030, facing: -z}\n"
    "particles: []\n"
    "flow:\n"
    "  every_steps: 100\n"
    "  feed:\n"
    "    radius: 0.0035\n"
    "    mass_rate: 20\n"
    "    region: {shape: annular_sector, inner_radius: 0.016, outer_radius: 0.029, z_range: [0.01, 0.05], "
    "angle_range: [45, 135]}\n"
    "  outlets:\n"
    "    - {name: out, cover: choke}\n"
    "time: {dt: 2.0e-5, steps: 100}\n";

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kFlowScene;
  const std::size_t at = s.find(from);
  REQUIRE(at != std::string::npos);
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("a continuous press reads its feed, outlet and domain", "[unit][scene][flow]") {
  const Scene s = parse_scene(kFlowScene, "good.yaml");
  REQUIRE(s.flow);
  REQUIRE(s.flow->feed);
  CHECK(s.particles.size() == 0);
  CHECK(s.flow->feed->mass_rate == Approx(20.0 / 3600.0));
  CHECK(s.flow->feed->region.angle_min == Approx(M_PI / 4));
  REQUIRE(s.flow->outlets.size() == 1);
  CHECK(s.flow->outlets[0].cover_wall == 3);
  CHECK(s.flow->outlets[0].direction == +1);       // through the back of a cover facing -z
  CHECK(s.flow->outlets[0].outer_radius == 0.024);  // the cover's inner edge
  CHECK(s.flow->domain.radius == Approx(0.030 + 0.0035));
  // dt_crit from the fed balls, which touch each other: that of configs/okb1_main.yaml (the same
  // 7 mm balls and springs), its one-contact limit 1.60176e-4 s over sqrt(12)
  CHECK(s.dt_critical == Approx(1.60176e-4 / std::sqrt(12.0)).epsilon(1e-4));
  CHECK(s.config.skin == Approx(0.4 * 0.0035));  // the skin rule, from the fed balls
}

TEST_CASE("bad flow blocks are refused naming the key, the value and what was expected", "[unit][scene][flow]") {
  struct Bad {
    const char* what;
    std::string text;
    std::string message;
  };
  const std::vector<Bad> cases = {
      {"negative rate", replaced("mass_rate: 20", "mass_rate: -5"),
       "flow.feed.mass_rate: found '-5', expected a number > 0"},
      {"both feed modes", replaced("mass_rate: 20", "mass_rate: 20\n    solid_fraction: 0.4"),
       "flow.feed.mass_rate: found both mass_rate and solid_fraction, expected one of flow.feed.mass_rate (kg/h, "
       "starve-fed) or flow.feed.solid_fraction (flood-fed)"},
      {"a solid fraction above the densest packing", replaced("mass_rate: 20", "solid_fraction: 0.9"),
       "flow.feed.solid_fraction: found '0.9', expected a number in (0, 0.74)"},
      {"an insertion region outside the casing", replaced("outer_radius: 0.029", "outer_radius: 0.035"),
       "flow.feed.region: found a region outside the casing, expected a region inside the casing (r <= 0.03 m, z in "
       "[0, 0.2] m); this one reaches r = 0.035 m"},
      {"a region no ball fits in", replaced("inner_radius: 0.016, outer_radius: 0.029", "inner_radius: 0.016, outer_radius: 0.020"),
       "flow.feed.region: found a region too small for one ball, expected a region that holds a ball of radius 0.0035 m"},
      {"a choke no ball can pass", replaced("inner_radius: 0.024, outer_radius: 0.030, facing: -z", "inner_radius: 0.018, outer_radius: 0.030, facing: -z"),
       "flow.outlets[0].cover: found 'choke', expected a cover whose inner edge leaves a gap of at least one ball "
       "diameter (0.007 m) to the shaft; this gap is 0.003 m, which no ball can pass"},
      {"an outlet beyond the domain", replaced("{name: out, cover: choke}", "{name: out, z: 0.5, direction: +z}"),
       "flow.outlets[0].z: found '0.5', expected a plane inside the domain (z in (-0.007, 0.207) m): balls are lost "
       "before they reach this one"},
      {"an outlet cover that is not a cover", replaced("{name: out, cover: choke}", "{name: out, cover: casing}"),
       "flow.outlets[0].cover: found 'casing', expected the name of a cover wall (type: cover)"},
      {"profile bins too narrow", replaced("  every_steps: 100\n", "  every_steps: 100\n  bins: {width: 1.0e-9}\n"),
       "flow.bins.width: found '1.0e-9', expected a width that makes at most 10000 bins"},
      {"an unknown feed key", replaced("mass_rate: 20", "mass_rate: 20\n    massrate: 3"),
       "flow.feed.massrate: unknown key (did you mean 'mass_rate'?)"},
      {"an empty press without a feed",
       replaced("  feed:\n    radius: 0.0035\n    mass_rate: 20\n", "  no_feed:\n    radius: 0.0035\n    mass_rate: 20\n"),
       "particles: found no particles, expected at least one ball, lattice block or fill (or a flow.feed that brings them)"},
  };
  for (const Bad& b : cases) {
    INFO(b.what);
    const std::string message = test::scene_error_of(b.text);
    INFO("message: " << message);
    CHECK(message.find(b.message) != std::string::npos);
  }
}

TEST_CASE("summary_from: steady needs a flow block", "[unit][scene][flow]") {
  const std::string text =
      "material: {density: 500, normal_stiffness: 2000, shear_stiffness: 2000, friction: 0.1}\n"
      "walls:\n  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.2}\n"
      "particles:\n  - ball: {position: [0, 0.02, 0.1], radius: 0.0035}\n"
      "time: {dt: 2.0e-5, steps: 100}\n"
      "measurements: {casing: casing, summary_from: steady}\n";
  CHECK(test::scene_error_of(text).find("measurements.summary_from: found 'steady', expected a time (s): a steady state needs a flow "
                            "block (a continuous press)") != std::string::npos);
}

TEST_CASE("a feed takes a size distribution: dt_crit and the skin from its smallest ball", "[unit][scene][flow]") {
  std::string text = replaced("    radius: 0.0035\n",
                              "    size: {distribution: uniform, min_diameter: 0.0035, max_diameter: 0.007, seed: 4}\n");
  text.replace(text.find("dt: 2.0e-5"), 10, "dt_fraction: 0.7");
  const Scene s = parse_scene(text, "sizes.yaml");
  REQUIRE(s.flow->feed->sizes);
  CHECK(s.flow->feed->radius == 0.0035);          // the largest, for the region's margins
  CHECK(s.config.skin == Approx(0.4 * 0.00175));   // the skin rule, from the smallest fed ball
  const Scene one = parse_scene(kFlowScene, "one.yaml");
  CHECK(s.dt_critical < one.dt_critical);          // half the diameter: an eighth of the mass
}
