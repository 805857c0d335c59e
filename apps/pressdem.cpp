/// pressdem command line: run, check, sweep and plot a scene. Thin: parsing arguments only.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>

#include <omp.h>

#include "io/memory_estimate.hpp"
#include "io/run_driver.hpp"
#include "io/scene.hpp"
#include "io/sweep.hpp"
#include "io/yaml_map.hpp"

#ifndef PRESSDEM_SOURCE_DIR
#define PRESSDEM_SOURCE_DIR "."
#endif

namespace {

constexpr int kExitInvalid = 2;

void usage() {
  std::fprintf(stderr,
               "usage: pressdem run SCENE.yaml [--quiet] [--restart CHECKPOINT] [--case K] [--output FOLDER]\n"
               "       pressdem check SCENE.yaml [--case K]\n"
               "       pressdem sweep SCENE.yaml\n"
               "       pressdem plot RESULTS_FOLDER\n"
               "Threads: OMP_NUM_THREADS (default: all cores). Exit status: 0 done, 2 invalid scene or usage,\n"
               "3 stopped by a stability guard, 1 other failure, 128+N stopped by signal N (checkpoint written).\n");
}

void print_derived(const pressdem::Scene& s) {
  double mass = 0.0, min_mass = 1e300;
  for (double m : s.particles.mass) {
    mass += m;
    min_mass = std::min(min_mass, m);
  }
  const double contact_time = std::numbers::pi * std::sqrt(0.5 * min_mass / s.config.particle_contact.kn);
  const pressdem::MemoryEstimate memory = pressdem::estimate_memory(s);  // the estimate the reader checks
  std::printf("scene %s (%s)\n", s.name.c_str(), s.file.c_str());
  std::printf("  particles          %zu\n", s.particles.size());
  std::printf("  total mass         %.6g kg\n", mass);
  std::printf("  walls              %zu\n", s.walls.size());
  std::printf("  dt_crit            %.6g s\n", s.dt_critical);
  std::printf("  dt                 %.6g s (%.3g dt_crit)\n", s.config.dt, s.config.dt / s.dt_critical);
  std::printf("  steps per contact  %.1f (ball-ball contact time %.4g s)\n", contact_time / s.config.dt, contact_time);
  std::printf("  steps to run       %llu (%.6g s simulated)\n", static_cast<unsigned long long>(s.steps),
              static_cast<double>(s.steps) * s.config.dt);
  std::printf("  estimated memory   %.3g MiB (%.0f bytes per ball)\n", memory.total() / (1 << 20), memory.bytes_per_ball);
  std::printf("  machine memory     %.3g GiB available\n", pressdem::machine_memory_bytes() / (1 << 30));
  for (const std::string& line : s.fill_reports) std::printf("  fill               %s\n", line.c_str());
}

std::string self_executable(const char* argv0) {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return argv0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    usage();
    return kExitInvalid;
  }
  const std::string command = argv[1];
  const std::string path = argv[2];
  pressdem::RunOptions options;
  int case_index = -1;
  for (int k = 3; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--quiet") options.quiet = true;
    else if (a == "--restart" && k + 1 < argc) options.restart = argv[++k];
    else if (a == "--output" && k + 1 < argc) options.output = argv[++k];
    else if (a == "--case" && k + 1 < argc) case_index = std::atoi(argv[++k]);
    else {
      std::fprintf(stderr, "pressdem: unknown or incomplete option '%s'\n", a.c_str());
      usage();
      return kExitInvalid;
    }
  }
  try {
    if (command == "plot") {
      const bool sweep = std::filesystem::exists(path + "/summary.csv");
      const std::string cmd = "/usr/bin/python3 '" + std::string(PRESSDEM_SOURCE_DIR) + "/scripts/plot_results.py' " +
                              (sweep ? "--sweep " : "") + "'" + path + "'";
      return std::system(cmd.c_str()) == 0 ? 0 : 1;
    }
    if (command == "sweep") return pressdem::run_sweep(path, {self_executable(argv[0]), true});
    if (command != "run" && command != "check") {
      std::fprintf(stderr, "pressdem: unknown command '%s'\n", command.c_str());
      usage();
      return kExitInvalid;
    }
    pressdem::Scene scene = pressdem::read_scene(path);
    if (case_index >= 0) {
      const pressdem::SweepPlan plan = pressdem::expand_sweep(scene.text, path);
      if (case_index >= static_cast<int>(plan.cases.size()))
        throw pressdem::SceneError(path + ": --case " + std::to_string(case_index) + ": expected a case index from 0 to " +
                                   std::to_string(plan.cases.size() - 1));
      scene = pressdem::parse_sweep_case(plan, plan.cases[case_index], path);
    } else if (scene.has_sweep && command == "run") {
      std::fprintf(stderr, "pressdem: %s declares a sweep: run all cases with 'pressdem sweep %s', or one with --case K\n",
                   path.c_str(), path.c_str());
      return kExitInvalid;
    }
    if (command == "check") {
      print_derived(scene);
      return 0;
    }
    print_derived(scene);
    std::printf("  threads            %d\n", omp_get_max_threads());
    std::fflush(stdout);
    return pressdem::run_scene(scene, options);
  } catch (const pressdem::SceneError& e) {
    std::fprintf(stderr, "pressdem: invalid scene: %s\n", e.what());
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pressdem: %s\n", e.what());
    return 1;
  }
}
