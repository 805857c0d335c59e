#pragma once
/// The consolidated state of a press scene, where a run spends nearly all its time: the scene run
/// from its fill for `seconds` with the worm turning and the servo cover pressing, kept as a
/// checkpoint (io/checkpoint.hpp) in a cache folder beside the benchmark executables. A cached
/// state is used only if the checkpoint reader accepts it for this scene text and this engine's
/// format; otherwise it is computed again (minutes for the 2 mm press) and rewritten.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "bench/press_rig.hpp"
#include "io/checkpoint.hpp"

namespace pressdem::bench {

/// The cache folder: states/ beside the running benchmark executable (build/bench/states/).
inline std::string states_folder() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "states";
  return (std::filesystem::path(std::string(buf, static_cast<std::size_t>(n))).parent_path() / "states").string();
}

/// The cache file of `scene` consolidated for `seconds`, in `folder`.
inline std::string consolidated_state_path(const std::string& folder, const Scene& scene, double seconds) {
  char name[96];
  std::snprintf(name, sizeof name, "%.6gs.bin", seconds);
  return folder + "/" + scene.name + "-consolidated-" + name;
}

inline CheckpointShape consolidated_shape(const Scene& scene) {
  CheckpointShape shape;
  shape.scene_hash = text_hash(scene.text);
  shape.scene_file = scene.file;
  shape.particles = scene.particles.size();
  shape.walls = scene.walls.size();
  shape.servos = scene.servos.size();
  return shape;
}

/// The state of `scene` after `seconds` (> 0) from its fill, from the cache in `folder` or computed
/// (progress on stderr) and stored there.
inline RunState consolidated_state(const Scene& scene, double seconds, const std::string& folder) {
  const std::string path = consolidated_state_path(folder, scene, seconds);
  if (std::filesystem::exists(path)) {
    try {
      RunState cached = read_checkpoint(path, consolidated_shape(scene));
      std::fprintf(stderr, "consolidated state: %s (step %llu)\n", path.c_str(),
                   static_cast<unsigned long long>(cached.simulation.step));
      return cached;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "consolidated state: %s not usable (%s): computing it again\n", path.c_str(), e.what());
    }
  }
  PressRig rig(scene, false);
  rig.sim.initialise();
  const auto steps = static_cast<std::uint64_t>(std::llround(seconds / scene.config.dt));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t s = 1; s <= steps; ++s) {
    rig.sim.step();
    if (s % std::max<std::uint64_t>(1, steps / 20) == 0 || s == steps)
      std::fprintf(stderr, "consolidating %s: step %llu of %llu (%.0f s)\n", scene.name.c_str(),
                   static_cast<unsigned long long>(s), static_cast<unsigned long long>(steps),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  RunState state;
  state.scene_hash = text_hash(scene.text);
  state.simulation = rig.sim.save_state();
  for (const ServoController& s : rig.servos) state.servos.push_back(s.state());
  std::filesystem::create_directories(folder);
  write_checkpoint(path, state);
  std::fprintf(stderr, "consolidated state: wrote %s\n", path.c_str());
  return state;
}

}  // namespace pressdem::bench
