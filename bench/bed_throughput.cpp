/// Whole-scene throughput of the dense bed:
/// `bed_throughput [--law linear|hertz_mindlin|hysteretic_linear] [--rolling none|constant_torque|epsd]
/// [--materials N] [nx ny nz] [repeats] [steps] [threads] [skin]`.
/// --law: the contact law (bench/bed_scene.hpp; default linear), for the cost of a law against linear;
/// --rolling: its rolling resistance (mu_r 0.1; default none), for the cost of rolling resistance;
/// --materials: N alike materials (default 1), for the cost of the material-pairs loops.
/// skin: the Verlet skin (m; default the bed's 1 mm), for the cost against skin (docs/performance.md).
/// For each thread count of `threads` (comma-separated single digits, default 1,2): 200 warm-up steps, then `steps` timed steps (default 2000), repeated;
/// one JSON line per run, then median, min and max particle-steps per second.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bed_scene.hpp"
#include "bench/thread_counts.hpp"

namespace {
/// Resident set size of this process (bytes), from /proc/self/statm.
double resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  long pages = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
}
}  // namespace

int main(int argc, char** argv) {
  using namespace pressdem;
  // --law NAME, anywhere: taken out before the positional arguments are read.
  std::string law = "linear";
  RollingResistance rolling = RollingResistance::none;
  int materials = 1;  // --materials N: balls of N alike materials through the material-pairs loops
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--rolling") == 0 && i + 1 < argc) {
      const std::string name = argv[++i];
      bool known = false;
      for (RollingResistance r : {RollingResistance::none, RollingResistance::constant_torque, RollingResistance::epsd})
        if (name == rolling_resistance_name(r)) rolling = r, known = true;
      if (!known) {
        std::fprintf(stderr, "bed_throughput: --rolling: found '%s', expected none, constant_torque or epsd\n",
                     name.c_str());
        return 2;
      }
    } else if (std::strcmp(argv[i], "--materials") == 0 && i + 1 < argc) {
      materials = std::atoi(argv[++i]);
      if (materials < 1 || materials > 64) {
        std::fprintf(stderr, "bed_throughput: --materials: found '%s', expected a count in [1, 64]\n", argv[i]);
        return 2;
      }
    } else if (std::strcmp(argv[i], "--law") == 0 && i + 1 < argc) {
      law = argv[++i];
      if (law != "linear" && law != HertzMindlinLaw::kName && law != HystereticLinearLaw::kName) {
        std::fprintf(stderr, "bed_throughput: --law: found '%s', expected linear, hertz_mindlin or hysteretic_linear\n",
                     law.c_str());
        return 2;
      }
    } else {
      args.push_back(argv[i]);
    }
  }
  argc = static_cast<int>(args.size());
  argv = args.data();
  const int nx = argc > 3 ? std::atoi(argv[1]) : 20, ny = argc > 3 ? std::atoi(argv[2]) : 20,
            nz = argc > 3 ? std::atoi(argv[3]) : 50;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 5;
  const int steps = argc > 5 ? std::atoi(argv[5]) : 2000;
  const double skin = argc > 7 ? std::atof(argv[7]) : 0.0;
  for (int threads : bench::thread_counts(argc > 6 ? argv[6] : "1,2")) {
    omp_set_num_threads(threads);
    std::vector<double> rates;
    PhaseTimes split;  // summed over the timed steps of all runs
    double particle_steps = 0.0;
    for (int r = 0; r < repeats; ++r) {
      const double rss_before = resident_bytes();
      bench::Bed bed = bench::make_bed(nx, ny, nz, law, rolling, materials);
      if (skin > 0.0) bed.config.skin = skin;
      Simulation sim(bed.config, std::move(bed.particles), std::move(bed.walls));
      sim.initialise();
      sim.run(200);
      const PhaseTimes before = sim.phase_times();
      const auto t0 = std::chrono::steady_clock::now();
      sim.run(static_cast<std::uint64_t>(steps));
      const PhaseTimes& after = sim.phase_times();
      split.neighbours += after.neighbours - before.neighbours;
      split.pair_contacts += after.pair_contacts - before.pair_contacts;
      split.wall_contacts += after.wall_contacts - before.wall_contacts;
      split.integration += after.integration - before.integration;
      particle_steps += static_cast<double>(sim.particles().size()) * steps;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = static_cast<double>(sim.particles().size()) * steps / seconds;
      rates.push_back(rate);
      const double balls = static_cast<double>(sim.particles().size());
      // Held: what the engine's arrays hold (capacities); resident: growth of the process's RSS over
      // set-up and run (meaningful on the first run only, later runs reuse freed pages).
      std::printf("{\"code\":\"pressdem\",\"case\":\"bed\",\"law\":\"%s\",\"rolling\":\"%s\",\"materials\":%d,\"skin\":%g,\"threads\":%d,\"atoms\":%zu,\"steps\":%d,"
                  "\"seconds\":%.4f,\"particle_steps_per_s\":%.4e,\"ns_per_particle_step\":%.2f,"
                  "\"held_bytes_per_ball\":%.0f,\"resident_bytes_per_ball\":%.0f,\"pairs_per_ball\":%.2f,"
                  "\"rebuilds\":%zu}\n",
                  law.c_str(), std::string(rolling_resistance_name(rolling)).c_str(), materials, sim.config().skin, threads, sim.particles().size(), steps, seconds, rate, 1e9 / rate,
                  static_cast<double>(sim.memory_bytes()) / balls, (resident_bytes() - rss_before) / balls,
                  static_cast<double>(sim.neighbours().pair_count()) / balls, sim.neighbours().rebuild_count());
    }
    std::sort(rates.begin(), rates.end());
    std::printf("bed %dx%dx%d, %s law, rolling resistance %s%s, %d threads: median %.4e particle-steps/s (min %.4e, max %.4e, %d runs), "
                "%.1f ns per particle-step\n",
                nx, ny, nz, law.c_str(), std::string(rolling_resistance_name(rolling)).c_str(),
                materials > 1 ? (", " + std::to_string(materials) + " materials").c_str() : "", threads, rates[rates.size() / 2], rates.front(), rates.back(), repeats,
                1e9 / rates[rates.size() / 2]);
    const double per = 1e9 / particle_steps;
    std::printf("  cost per particle-step (ns): neighbours %.1f, particle contacts %.1f, wall contacts %.1f, "
                "integration %.1f\n",
                split.neighbours * per, split.pair_contacts * per, split.wall_contacts * per, split.integration * per);
  }
  return 0;
}
