#pragma once
/// Checkpoints: the complete run state in one binary file, written to a temporary file and
/// renamed into place so that a crash mid-write keeps the previous checkpoint.
#include <string>
#include <vector>

#include "physics/press_measurements.hpp"
#include "physics/servo_controller.hpp"
#include "physics/simulation.hpp"

namespace pressdem {

struct RunState {
  SimulationState simulation;
  std::vector<ServoState> servos;
  bool has_measurements = false;
  WindowAccumulator window;
  std::vector<WindowResult> windows;
  std::uint64_t scene_hash = 0;   ///< hash of the scene text the run started from
};

/// FNV-1a hash of a text (used to check that a checkpoint belongs to a scene).
std::uint64_t text_hash(const std::string& text);

/// Writes `state` to path atomically (path.tmp, fsync, rename). Throws std::runtime_error.
void write_checkpoint(const std::string& path, const RunState& state);
/// Reads a checkpoint; throws std::runtime_error naming the file and what is wrong.
RunState read_checkpoint(const std::string& path);

}  // namespace pressdem
