/// Whole-scene throughput of the dense bed: `bed_throughput [nx ny nz] [repeats] [steps]`.
/// For 1 and 2 threads: 200 warm-up steps, then `steps` timed steps (default 2000), repeated;
/// one JSON line per run, then median, min and max particle-steps per second.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench/bed_scene.hpp"

int main(int argc, char** argv) {
  using namespace pressdem;
  const int nx = argc > 3 ? std::atoi(argv[1]) : 20, ny = argc > 3 ? std::atoi(argv[2]) : 20,
            nz = argc > 3 ? std::atoi(argv[3]) : 50;
  const int repeats = argc > 4 ? std::atoi(argv[4]) : 5;
  const int steps = argc > 5 ? std::atoi(argv[5]) : 2000;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    std::vector<double> rates;
    for (int r = 0; r < repeats; ++r) {
      bench::Bed bed = bench::make_bed(nx, ny, nz);
      Simulation sim(bed.config, std::move(bed.particles), std::move(bed.walls));
      sim.initialise();
      sim.run(200);
      const auto t0 = std::chrono::steady_clock::now();
      sim.run(static_cast<std::uint64_t>(steps));
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rate = static_cast<double>(sim.particles().size()) * steps / seconds;
      rates.push_back(rate);
      std::printf("{\"code\":\"pressdem\",\"case\":\"bed\",\"threads\":%d,\"atoms\":%zu,\"steps\":%d,"
                  "\"seconds\":%.4f,\"particle_steps_per_s\":%.4e}\n",
                  threads, sim.particles().size(), steps, seconds, rate);
    }
    std::sort(rates.begin(), rates.end());
    std::printf("bed %dx%dx%d, %d threads: median %.4e particle-steps/s (min %.4e, max %.4e, %d runs)\n", nx, ny, nz,
                threads, rates[rates.size() / 2], rates.front(), rates.back(), repeats);
  }
  return 0;
}
