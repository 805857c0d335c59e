/// Whole-scene throughput of a press scene in the flowing state:
///   press_throughput SCENE.yaml [warmup_steps] [timed_steps] [repeats] [threads]
/// Builds the scene, turns the worm for `warmup_steps` (default 2000) so the fill flows, then for
/// each thread count of `threads` (comma-separated single digits, default 1,2) times `timed_steps`
/// (default 1000) from that same state `repeats` times (default 5). One JSON line per run, then median/min/max particle-steps per second and the cost
/// per particle-step split into phases (ns), measurements included when the scene asks for them.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/thread_counts.hpp"
#include "io/scene.hpp"
#include "physics/helicoid_sectors.hpp"
#include "physics/press_measurements.hpp"
#include "physics/servo_controller.hpp"

namespace {

using namespace pressdem;

/// Servo covers and measurements wired as the run driver does.
struct Rig {
  explicit Rig(const Scene& scene) : sim(scene.config, scene.particles, scene.walls), measurements(settings(scene)) {
    for (const ServoSettings& s : scene.servos) servos.emplace_back(s, sim.config().skin, scene.config.dt);
    if (!servos.empty()) sim.set_controller(&servos.front());
    if (scene.measure && measurements.needs_contacts()) sim.set_observer(&measurements);
  }
  MeasurementSettings settings(const Scene& scene) {
    MeasurementSettings ms = scene.measurements;
    if (scene.sectors.worm_wall >= 0) {
      const int w = scene.sectors.worm_wall, turns = scene.sectors.turns;
      ms.helicoid_wall = w;
      ms.sector_area = helicoid_sector_areas(scene.walls[w], turns);
      ms.sector_of = [this, w, turns](const Vec3& x) { return helicoid_sector(sim.walls()[w], x, turns); };
    }
    return ms;
  }
  Simulation sim;
  PressMeasurements measurements;
  std::vector<ServoController> servos;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: press_throughput SCENE.yaml [warmup_steps] [timed_steps] [repeats] [threads]\n");
    return 2;
  }
  const Scene scene = read_scene(argv[1]);
  const int warmup = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 1000;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 5;

  Rig warm(scene);
  warm.sim.initialise();
  warm.measurements.start(warm.sim);
  for (int s = 0; s < warmup; ++s) {
    warm.sim.step();
    if (scene.measure) warm.measurements.after_step(warm.sim);
  }
  const SimulationState flowing = warm.sim.save_state();
  const std::size_t n = flowing.particles.size();
  std::printf("scene %s: %zu balls, dt %.3g s, %d warm-up steps, %d timed steps\n", scene.name.c_str(), n,
              scene.config.dt, warmup, steps);

  for (int threads : bench::thread_counts(argc > 5 ? argv[5] : "1,2")) {
    omp_set_num_threads(threads);
    std::vector<double> rates;
    PhaseTimes split;
    for (int r = 0; r < repeats; ++r) {
      Rig rig(scene);
      rig.sim.restore_state(flowing);
      rig.measurements.start(rig.sim);
      const auto t0 = std::chrono::steady_clock::now();
      double measure = 0.0;
      for (int s = 0; s < steps; ++s) {
        rig.sim.step();
        const auto m0 = std::chrono::steady_clock::now();
        if (scene.measure) rig.measurements.after_step(rig.sim);
        measure += std::chrono::duration<double>(std::chrono::steady_clock::now() - m0).count();
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = static_cast<double>(n) * steps / seconds;
      rates.push_back(rate);
      PhaseTimes t = rig.sim.phase_times();
      t.measurements += measure;
      split.neighbours += t.neighbours / repeats;
      split.wall_contacts += t.wall_contacts / repeats;
      split.pair_contacts += t.pair_contacts / repeats;
      split.integration += t.integration / repeats;
      split.measurements += t.measurements / repeats;
      std::printf("{\"code\":\"pressdem\",\"case\":\"%s\",\"threads\":%d,\"atoms\":%zu,\"steps\":%d,\"seconds\":%.4f,"
                  "\"particle_steps_per_s\":%.4e,\"held_bytes_per_ball\":%.0f,\"pairs_per_ball\":%.2f,"
                  "\"rebuilds\":%zu}\n",
                  scene.name.c_str(), threads, n, steps, seconds, rate,
                  static_cast<double>(rig.sim.memory_bytes()) / static_cast<double>(n),
                  static_cast<double>(rig.sim.neighbours().pair_count()) / static_cast<double>(n),
                  rig.sim.neighbours().rebuild_count());
    }
    std::sort(rates.begin(), rates.end());
    const double per = 1e9 / (static_cast<double>(n) * steps);
    std::printf("%s, %d threads: median %.4e particle-steps/s (min %.4e, max %.4e, %d runs)\n", scene.name.c_str(),
                threads, rates[rates.size() / 2], rates.front(), rates.back(), repeats);
    std::printf("  cost per particle-step (ns): neighbours %.1f, particle contacts %.1f, wall contacts %.1f, "
                "integration %.1f, measurements %.1f\n",
                split.neighbours * per, split.pair_contacts * per, split.wall_contacts * per, split.integration * per,
                split.measurements * per);
  }
  return 0;
}
