#pragma once
/// A press scene's simulation with its servo cover and measurements wired as the run driver wires
/// them, for the press benchmarks.
#include <vector>

#include "io/scene.hpp"
#include "physics/press_measurements.hpp"
#include "physics/servo_controller.hpp"

namespace pressdem::bench {

struct PressRig {
  /// measure: observe the contacts for the scene's measurements (as a run does when it measures).
  PressRig(const Scene& scene, bool measure)
      : sim(scene.config, scene.particles, scene.walls), measurements(scene.measurements) {
    for (const ServoSettings& s : scene.servos) servos.emplace_back(s, sim.config().skin, scene.config.dt);
    if (!servos.empty()) sim.set_controller(&servos.front());
    if (measure && scene.measure && measurements.needs_contacts()) sim.set_observer(&measurements);
  }
  Simulation sim;
  PressMeasurements measurements;
  std::vector<ServoController> servos;
};

}  // namespace pressdem::bench
