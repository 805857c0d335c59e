#pragma once
/// A complete, validated run description read from a YAML scene file.
#include <cstdint>
#include <string>
#include <vector>

#include "core/particle_store.hpp"
#include "geometry/wall.hpp"
#include "physics/simulation_config.hpp"

namespace pressdem {

struct OutputSettings {
  std::string directory;            ///< results folder; default results/<scene name>
  std::uint64_t progress_every = 0; ///< steps between progress lines; 0 = automatic
};

struct Scene {
  std::string file;                 ///< path it was read from
  std::string text;                 ///< the full scene text
  std::string name;                 ///< scene name (file stem by default)
  SimulationConfig config;
  double dt_critical = 0.0;         ///< critical time step of the scene (s)
  ParticleStore particles;
  std::vector<Wall> walls;
  std::uint64_t steps = 0;          ///< steps to run
  OutputSettings output;
};

/// Reads and validates a scene file. Throws SceneError naming file, line, key, value and expectation.
Scene read_scene(const std::string& path);
/// Same from text; `file` is used in messages.
Scene parse_scene(const std::string& text, const std::string& file);

}  // namespace pressdem
