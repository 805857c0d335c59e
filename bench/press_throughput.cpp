/// Whole-scene throughput of a press scene:
///   press_throughput SCENE.yaml [warmup_steps] [timed_steps] [repeats] [threads] [consolidated_s] [skin]
/// Times `timed_steps` (default 1000) `repeats` times (default 5) for each thread count of `threads`
/// (comma-separated single digits, default 1,2) from the same state each time. The states: with
/// consolidated_s > 0, first the consolidated one (the scene run for consolidated_s seconds under its
/// servo, bench/consolidated_state.hpp, cached in states/ beside this executable), then the early one
/// (the worm turned for `warmup_steps`, default 2000, after the fill). One JSON line per run (its
/// "state" names which), then per state and thread count the median/min/max particle-steps per second
/// and the cost per particle-step split into phases (ns), measurements included when the scene asks.
/// skin (m, default the scene's): times the same states with another Verlet skin (the states are
/// those of the scene's own skin), for the cost against skin (docs/performance.md).
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/consolidated_state.hpp"
#include "bench/press_rig.hpp"
#include "bench/thread_counts.hpp"

namespace {

using namespace pressdem;
using pressdem::bench::PressRig;

/// The folder of this executable (the cache of consolidated states lives beside it).
std::string executable_folder() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  return std::filesystem::path(std::string(buf, static_cast<std::size_t>(n))).parent_path().string();
}

/// Times the scene from `start` for each thread count and prints the runs and their summary.
void time_state(const Scene& scene, const char* label, const RunState& start, int steps, int repeats,
                const std::vector<int>& thread_counts) {
  const std::size_t n = start.simulation.particles.size();
  for (int threads : thread_counts) {
    omp_set_num_threads(threads);
    std::vector<double> rates;
    PhaseTimes split;
    for (int r = 0; r < repeats; ++r) {
      PressRig rig(scene, true);
      rig.sim.restore_state(start.simulation);
      for (std::size_t k = 0; k < rig.servos.size() && k < start.servos.size(); ++k) rig.servos[k].restore(start.servos[k]);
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
      std::printf("{\"code\":\"pressdem\",\"case\":\"%s\",\"state\":\"%s\",\"step\":%llu,\"skin\":%g,\"threads\":%d,\"atoms\":%zu,"
                  "\"steps\":%d,\"seconds\":%.4f,\"particle_steps_per_s\":%.4e,\"held_bytes_per_ball\":%.0f,"
                  "\"pairs_per_ball\":%.2f,\"rebuilds\":%zu}\n",
                  scene.name.c_str(), label, static_cast<unsigned long long>(start.simulation.step), rig.sim.config().skin,
                  threads, n, steps,
                  seconds, rate, static_cast<double>(rig.sim.memory_bytes()) / static_cast<double>(n),
                  static_cast<double>(rig.sim.neighbours().pair_count()) / static_cast<double>(n),
                  rig.sim.neighbours().rebuild_count());
      std::fflush(stdout);
    }
    std::sort(rates.begin(), rates.end());
    const double per = 1e9 / (static_cast<double>(n) * steps);
    std::printf("%s, %s state, %d threads: median %.4e particle-steps/s (min %.4e, max %.4e, %d runs)\n",
                scene.name.c_str(), label, threads, rates[rates.size() / 2], rates.front(), rates.back(), repeats);
    std::printf("  cost per particle-step (ns): neighbours %.1f, particle contacts %.1f, wall contacts %.1f, "
                "integration %.1f, measurements %.1f\n",
                split.neighbours * per, split.pair_contacts * per, split.wall_contacts * per, split.integration * per,
                split.measurements * per);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: press_throughput SCENE.yaml [warmup_steps] [timed_steps] [repeats] [threads] [consolidated_s] [skin]\n");
    return 2;
  }
  Scene scene = read_scene(argv[1]);
  const int warmup = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int steps = argc > 3 ? std::atoi(argv[3]) : 1000;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 5;
  const std::vector<int> threads = bench::thread_counts(argc > 5 ? argv[5] : "1,2");
  const double consolidated_s = argc > 6 ? std::atof(argv[6]) : 0.0;
  const double skin = argc > 7 ? std::atof(argv[7]) : 0.0;
  if (steps < 1 || repeats < 1 || warmup < 0 || !(consolidated_s >= 0.0) || !(skin >= 0.0)) {
    std::fprintf(stderr, "press_throughput: timed_steps and repeats must be >= 1, warmup_steps and consolidated_s >= 0\n");
    return 2;
  }
  std::printf("scene %s: %zu balls, dt %.3g s, %d timed steps; states: %s%d warm-up steps after the fill\n",
              scene.name.c_str(), scene.particles.size(), scene.config.dt, steps,
              consolidated_s > 0.0 ? (std::to_string(consolidated_s) + " s under the servo, ").c_str() : "", warmup);
  std::fflush(stdout);

  if (consolidated_s > 0.0) {
    const RunState consolidated = bench::consolidated_state(scene, consolidated_s, executable_folder() + "/states");
    if (skin > 0.0) scene.config.skin = skin;
    time_state(scene, "consolidated", consolidated, steps, repeats, threads);
  }
  if (skin > 0.0) scene.config.skin = skin;
  PressRig warm(scene, true);
  warm.sim.initialise();
  warm.measurements.start(warm.sim);
  for (int s = 0; s < warmup; ++s) {
    warm.sim.step();
    if (scene.measure) warm.measurements.after_step(warm.sim);
  }
  RunState early;
  early.simulation = warm.sim.save_state();
  for (const ServoController& s : warm.servos) early.servos.push_back(s.state());
  time_state(scene, "early", early, steps, repeats, threads);
  return 0;
}
