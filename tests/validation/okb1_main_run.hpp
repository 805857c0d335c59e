#pragma once
/// The main scene of the reference study (configs/okb1_main.yaml: OKB-1 head, 90 deg thread, servo
/// outlet cover at 4 kPa; paper sections 2.5 and 3.2), shortened for tests and run the way
/// io/run_driver.cpp runs it (servo controller, helicoid sectors on the live worm pose, windows closed
/// after every step) but without the results file, so that a test sees every figure directly.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "io/scene.hpp"
#include "physics/press_measurements.hpp"
#include "physics/servo_controller.hpp"

#ifndef PRESSDEM_SOURCE_DIR
#define PRESSDEM_SOURCE_DIR "."
#endif

namespace pressdem::test {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// configs/okb1_main.yaml with some of its lines replaced: key (e.g. "duration:") -> new value; the
/// first line holding the key is rewritten as "key value", keeping its indentation.
inline Scene okb1_main(const std::map<std::string, std::string>& changes) {
  std::string text = read_text(std::string(PRESSDEM_SOURCE_DIR) + "/configs/okb1_main.yaml");
  for (const auto& [key, value] : changes) {
    const std::size_t at = text.find(key);
    REQUIRE(at != std::string::npos);
    const std::size_t end = text.find('\n', at);
    text.replace(at, end - at, key + " " + value);
  }
  return parse_scene(text, "configs/okb1_main.yaml (shortened for a test)");
}

/// Simulation + servo + measurements of a scene, wired as the run driver wires them. Not movable
/// (the sector map refers to the simulation).
class MainRun {
 public:
  explicit MainRun(const Scene& scene)
      : scene_(scene),
        sim_(scene.config, scene.particles, scene.walls),
        servo_(scene.servos.at(0), sim_.config().skin, scene.config.dt),
        measurements_(scene.measurements) {
    sim_.set_controller(&servo_);
    if (scene.measure && measurements_.needs_contacts()) sim_.set_observer(&measurements_);
    sim_.initialise();
    measurements_.start(sim_);
  }
  MainRun(const MainRun&) = delete;
  MainRun& operator=(const MainRun&) = delete;

  /// Runs n steps (all of the scene's when n = 0), closing windows as they fill.
  void run(std::uint64_t n = 0) {
    if (n == 0) n = scene_.steps;
    for (std::uint64_t k = 0; k < n; ++k) {
      sim_.step();
      measurements_.after_step(sim_);
    }
  }
  /// Cumulative work (J) of the walls turning with the shaft (measurements.shaft: worm and shaft).
  double shaft_work() const {
    double w = 0.0;
    for (int k : scene_.measurements.shaft_walls) w += sim_.wall_loads()[k].work;
    return w;
  }
  const Scene& scene() const { return scene_; }
  const Simulation& sim() const { return sim_; }
  const ServoController& servo() const { return servo_; }
  const PressMeasurements& measurements() const { return measurements_; }

 private:
  const Scene& scene_;
  Simulation sim_;
  ServoController servo_;
  PressMeasurements measurements_;
};

}  // namespace pressdem::test
