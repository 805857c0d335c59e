#pragma once
/// A complete, validated run description read from a YAML scene file.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/particle_store.hpp"
#include "geometry/wall.hpp"
#include "physics/ball_flow.hpp"
#include "physics/bulk_density.hpp"
#include "physics/heap_angle.hpp"
#include "physics/piston_controller.hpp"
#include "physics/press_measurements.hpp"
#include "physics/servo_controller.hpp"
#include "physics/wall_start.hpp"
#include "physics/simulation_config.hpp"
#include "physics/size_distribution.hpp"

namespace pressdem {

/// One ball material: the scene's `material` (index 0, "default") or one of `materials`.
struct Material {
  std::string name;                      ///< "default" for the scene's `material`
  double density = 0.0;                  ///< kg/m^3
  std::optional<SizeDistribution> size;  ///< its size or its file's: for `size: material`
  ContactParameters pair;                ///< its ball-ball parameters, as the only material of a scene
  ContactParameters wall;                ///< its ball-wall parameters (wall_* keys), against a wall without a material
  HertzMaterial elastic;                 ///< E, nu, e (hertz_mindlin only)
};

struct OutputSettings {
  std::string directory;               ///< results folder; default results/<scene name>
  std::uint64_t record_every = 100;    ///< steps between time-series rows
  std::uint64_t snapshot_every = 0;    ///< steps between particle snapshots; 0 = none
  std::uint64_t checkpoint_every = 0;  ///< steps between checkpoints; 0 = only at the end and on signals
  bool plots = true;                   ///< draw the PNG figures at the end of the run
};

/// Helicoid sector measurement: which wall is the worm and how many of its last turns count.
struct HelicoidSectors {
  int worm_wall = -1;
  int turns = 2;
};

/// Interval (s) over which the summary averages the cover pressures (the paper: 4 to 8 s).
struct SummaryInterval {
  double from = 0.0;
  double to = 1e300;
  bool from_steady = false;  ///< summary_from: steady (a continuous press): from its steady state on
};

/// measurements.bulk_density: the cylinder measured; top_cover >= 0: its z_max is that cover's face,
/// where the cover is at the moment of measuring (confined compression).
struct BulkDensitySettings {
  DensityRegion region;
  int top_cover = -1;
};

struct Scene {
  std::string file;                 ///< path it was read from
  std::string text;                 ///< the full scene text
  std::string name;                 ///< scene name (file stem by default)
  SimulationConfig config;
  double dt_critical = 0.0;         ///< critical time step of the scene, the packed-bed bound (s)
  double dt_single_contact = 0.0;   ///< the limit of one contact alone (s), for `pressdem check`
  ParticleStore particles;
  std::vector<Wall> walls;
  std::uint64_t steps = 0;          ///< steps to run
  OutputSettings output;
  std::vector<ServoSettings> servos;
  std::vector<PistonSettings> pistons;  ///< covers with a piston block
  std::vector<WallStartSettings> wall_starts;  ///< walls with a start_time
  bool measure = false;             ///< the scene has a measurements block
  MeasurementSettings measurements; ///< what the run's PressMeasurements takes, sectors included
  HelicoidSectors sectors;
  SummaryInterval summary;
  std::optional<BulkDensitySettings> bulk_density;  ///< measurements.bulk_density
  std::optional<HeapSettings> heap;                 ///< measurements.angle_of_repose
  std::vector<std::string> fill_reports;  ///< one line per fill block: count and solid fraction
  bool has_sweep = false;           ///< the file declares a sweep (see io/sweep.hpp)
  std::optional<FlowSettings> flow; ///< a continuous press: feed and outlets (io/scene_flow.cpp)
  std::vector<Material> materials;  ///< [0]: `material`, then `materials` in file order
  std::vector<int> wall_material;   ///< per wall: its `material` (index), -1: the balls' wall_* values
};

/// Largest scene file read (bytes): 1 MiB, far above any scene of configs/ (under 5 KiB each).
inline constexpr std::size_t kMaxSceneFileBytes = 1u << 20;

/// The text of a scene file; SceneError for a missing file, a folder, anything but a regular file
/// (FIFO, device such as /dev/zero), or a file above kMaxSceneFileBytes, before reading it.
std::string read_scene_text(const std::string& path);
/// Reads and validates a scene file. Throws SceneError naming file, line, key, value and expectation.
Scene read_scene(const std::string& path);
/// Same from text; `file` is used in messages.
Scene parse_scene(const std::string& text, const std::string& file);

}  // namespace pressdem
