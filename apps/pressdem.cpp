/// pressdem command line: `pressdem run SCENE.yaml`, `pressdem check SCENE.yaml`.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <omp.h>

#include "io/progress.hpp"
#include "io/scene.hpp"
#include "io/yaml_map.hpp"
#include "physics/simulation.hpp"

namespace {

constexpr int kExitUsage = 2;

void usage() {
  std::fprintf(stderr,
               "usage: pressdem run SCENE.yaml [--quiet]\n"
               "       pressdem check SCENE.yaml\n"
               "Threads: OMP_NUM_THREADS (default: all cores).\n");
}

void print_ledger(const pressdem::EnergyLedger& l) {
  std::printf("energy ledger (J):\n");
  std::printf("  kinetic translation   %14.6e\n", l.kinetic_translation);
  std::printf("  kinetic rotation      %14.6e\n", l.kinetic_rotation);
  std::printf("  spring (stored)       %14.6e\n", l.spring);
  std::printf("  gravity work          %14.6e\n", l.gravity_work);
  std::printf("  wall work             %14.6e\n", l.wall_work);
  std::printf("  slip dissipation      %14.6e\n", l.slip);
  std::printf("  damping dissipation   %14.6e\n", l.damping);
  std::printf("  residual              %14.6e  (%.3g of the energy scale %.4g J)\n", l.residual(),
              l.relative_residual(), l.scale);
}

void print_derived(const pressdem::Scene& s) {
  double mass = 0.0;
  for (double m : s.particles.mass) mass += m;
  std::printf("scene %s (%s)\n", s.name.c_str(), s.file.c_str());
  std::printf("  particles        %zu\n", s.particles.size());
  std::printf("  total mass       %.6g kg\n", mass);
  std::printf("  walls            %zu\n", s.walls.size());
  std::printf("  dt_crit          %.6g s\n", s.dt_critical);
  std::printf("  dt               %.6g s (%.3g dt_crit)\n", s.config.dt, s.config.dt / s.dt_critical);
  std::printf("  steps            %llu (%.6g s)\n", static_cast<unsigned long long>(s.steps),
              static_cast<double>(s.steps) * s.config.dt);
}

int run(const pressdem::Scene& scene, bool quiet) {
  using namespace pressdem;
  Simulation sim(scene.config, scene.particles, scene.walls);
  print_derived(scene);
  std::printf("  threads          %d\n", omp_get_max_threads());
  Progress progress(scene.steps, scene.config.dt, quiet);
  try {
    sim.initialise();
    for (std::uint64_t s = 0; s < scene.steps; ++s) {
      sim.step();
      progress.update(sim.step_count(), "");
    }
  } catch (const GuardTripped& e) {
    progress.finish();
    std::fprintf(stderr, "pressdem: stopped by a stability guard: %s\n", e.what());
    return 3;
  }
  progress.finish();
  const double seconds = progress.elapsed_seconds();
  std::printf("finished %llu steps in %.3f s: %.4g particle-steps/s on %d threads\n",
              static_cast<unsigned long long>(sim.step_count()), seconds,
              seconds > 0 ? static_cast<double>(sim.step_count()) * static_cast<double>(sim.particles().size()) / seconds : 0.0,
              omp_get_max_threads());
  print_ledger(sim.ledger());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    usage();
    return kExitUsage;
  }
  const std::string command = argv[1];
  const std::string path = argv[2];
  bool quiet = false;
  for (int k = 3; k < argc; ++k) {
    if (std::strcmp(argv[k], "--quiet") == 0) quiet = true;
    else {
      std::fprintf(stderr, "pressdem: unknown option '%s'\n", argv[k]);
      usage();
      return kExitUsage;
    }
  }
  try {
    const pressdem::Scene scene = pressdem::read_scene(path);
    if (command == "check") {
      print_derived(scene);
      return 0;
    }
    if (command == "run") return run(scene, quiet);
    std::fprintf(stderr, "pressdem: unknown command '%s'\n", command.c_str());
    usage();
    return kExitUsage;
  } catch (const pressdem::SceneError& e) {
    std::fprintf(stderr, "pressdem: invalid scene: %s\n", e.what());
    return kExitUsage;
  }
}
