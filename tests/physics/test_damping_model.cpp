/// The damping slot (physics/damping_model_registry.hpp): a model registered here, outside the
/// engine, is chosen by its name in a scene (`damping.model`) and runs in the real finish kernel,
/// on the block's lanes and on its rest alike; an unknown name is refused with the registered names.
#include <string>

#include <catch2/catch.hpp>

#include "io/scene.hpp"
#include "io/yaml_map.hpp"
#include "physics/damping_model_registry.hpp"
#include "physics/finish_loop.hpp"
#include "physics/simulation.hpp"

using namespace pressdem;

namespace {

/// A test-only model: a damping force of minus half the total force, so a ball falls at g / 2.
struct HalvingDamping {
  static constexpr std::string_view kName = "test_halving";
  static constexpr bool kDoesWork = true;
  static constexpr bool kReadsDashpots = false;
  static bool active(const EngineState&) noexcept { return true; }
  explicit HalvingDamping(const EngineState&) noexcept {}
  template <class D>
  hn::Vec<D> force(D d, hn::Vec<D>& f, hn::Vec<D>, const double*) const noexcept {
    const hn::Vec<D> damping = hn::Mul(hn::Set(d, -0.5), f);
    f = hn::Add(f, damping);
    return damping;
  }
};

void register_test_model() {
  static const bool registered = [] {
    register_damping_model(damping_model_of<HalvingDamping>());
    return true;
  }();
  (void)registered;
}

/// Eleven balls of radius 4 mm 1 cm apart along x, in free fall (g = 8 m/s^2 along -z), no walls:
/// with eight lanes, eight in the vector part of the finish and three in its rest.
std::string falling_scene(const std::string& model) {
  std::string scene = "name: falling\n"
                      "material:\n"
                      "  density: 500\n"
                      "  normal_stiffness: 2000\n"
                      "damping:\n"
                      "  model: " + model + "\n"
                      "gravity: [0, 0, -8]\n"
                      "particles:\n";
  for (int k = 0; k < 11; ++k)
    scene += "  - ball:\n      position: [" + std::to_string(0.01 * k) + ", 0, 1]\n      radius: 0.004\n";
  return scene + "time:\n  dt: 0.000030517578125\n  steps: 256\n";
}

}  // namespace

TEST_CASE("a damping model registered outside the engine runs in the finish kernel", "[damping_model]") {
  register_test_model();
  const Scene scene = parse_scene(falling_scene("test_halving"), "falling.yaml");
  CHECK(scene.config.damping.name == "test_halving");
  Simulation sim(scene.config, scene.particles, scene.walls);
  sim.run(256);
  // Half of gravity's pull is damped away: v = -g / 2 t after 256 steps of 2^-15 s (velocity
  // Verlet is exact for a constant force), the same in every ball.
  const double t = 256 * 0.000030517578125;
  const ParticleStore& p = sim.particles();
  for (std::size_t k = 0; k < p.size(); ++k) {
    CAPTURE(k);
    CHECK(p.velocity[k].z() == Approx(-4.0 * t).epsilon(1e-12));
    CHECK(p.velocity[k].z() == p.velocity[0].z());
  }
  // The damping force -m g / 2 does work -m g / 2 * (g / 4) t^2 on each ball (a loss, > 0 in the
  // ledger), the fall's gravity work m g (g / 4) t^2: half of it, to the ledger's time-centring of
  // the damping work over the steps (O(1 / steps) relative, 2e-4 or less here, so 1e-3).
  CHECK(sim.ledger().damping > 0.0);
  CHECK(sim.ledger().damping == Approx(0.5 * sim.ledger().gravity_work).epsilon(1e-3));
}

TEST_CASE("the built-in damping models are found by name", "[damping_model]") {
  const Scene scene = parse_scene(falling_scene("local"), "falling.yaml");
  CHECK(scene.config.damping == DampingModel::local);
  CHECK(find_damping_model("viscous")->finish_block == DampingModel::viscous.finish_block);
}

TEST_CASE("an unknown damping model is refused with the registered names", "[damping_model]") {
  register_test_model();
  try {
    parse_scene(falling_scene("hertz"), "falling.yaml");
    FAIL("no error");
  } catch (const SceneError& e) {
    CHECK(std::string(e.what()) ==
          "falling.yaml:6: damping.model: found 'hertz', expected one of local, viscous, none, test_halving");
  }
}

TEST_CASE("a damping model's name is registered once", "[damping_model]") {
  CHECK_THROWS_AS(register_damping_model(DampingModel::local), std::invalid_argument);
}
