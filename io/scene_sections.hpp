#pragma once
/// Decoders of the parts of a scene file (one per block), shared by io/scene_reader.cpp.
#include <functional>
#include <optional>
#include <string>

#include "io/scene.hpp"
#include "io/yaml_map.hpp"
#include "physics/size_distribution.hpp"

namespace pressdem {

/// The material map to read: the scene's own map, edited in place (its `size` taken into mat.size
/// and removed), with material.from's file below it: that file is read (relative to the scene file's folder,
/// a regular file of at most 64 KiB), checked alone by check_material (errors name the file and
/// its line) and its keys added where the scene has none; its `size` is mat.size unless the scene
/// has one. SceneError for a bad path, a file that is no map or names another file, or a
/// contact_law other than the file's. key: the map's dotted path in messages (`materials.NAME` for a
/// named material).
YAML::Node material_keys(YAML::Node scene_material, const std::string& scene_file,
                         const std::function<void(YamlMap)>& check_material, Material& mat,
                         const std::string& key = "material");

/// The keys of a material map (`material`, or one of `materials`, after material_keys) into c
/// (its law, parameters and elastic constants) and mat (density, size).
void read_material(YamlMap m, SimulationConfig& c, Material& mat);
/// materials: the named materials besides the scene's `material` (scene.materials[0], "default"),
/// each read as `material` is (its `from` file too) under the scene's contact law and rolling
/// resistance, after the damping block (io/scene_materials.cpp).
void read_named_materials(YamlMap& top, Scene& scene);
/// The material a particle block or wall names with its `material` key (default: 0, the scene's
/// `material`): its index in scene.materials, or a SceneError naming the key, the value and the
/// materials there are.
std::uint32_t material_of(YamlMap& block, const Scene& scene);
/// The contact parameters of every pair of materials (physics/material_table.hpp) once the balls
/// are read (balls: the scene's and a feed's; reference_radius: the smallest one's, m), where the
/// scene has more than one material or a wall with a material; the law with material pairs, and
/// the envelope the limits read (over the materials of `balls`).
void build_material_table(Scene& scene, const ParticleStore& balls, double reference_radius);

/// walls: list of plane, casing, shaft, cover and worm walls with their motion and servo blocks.
void read_walls(YamlMap& top, Scene& scene);
/// After the particles: every worm section's thread gap (pitch minus the axial thread thickness)
/// must hold one ball of the largest radius, else a SceneError naming the section's pitch.
void check_worm_room(YamlMap& top, Scene& scene);
/// The ball sizes of a particle block: its `radius` (m; nullopt returned) or its `size` map, a
/// distribution (docs/scenes.md); exactly one is required. radius gets the one radius, or half the
/// distribution's largest diameter. `size: material` takes the material's distribution (material
/// non-null with a size, else a SceneError).
std::optional<SizeDistribution> read_ball_sizes(YamlMap& block, double& radius, const Material* material = nullptr);
/// particles: from_file (CSV) and from_results (a results.h5 snapshot) blocks: the balls of the
/// file, each checked against the walls and the balls before it; returns the block's material.
std::uint32_t read_ball_file_block(YamlMap& item, const std::string& kind, Scene& scene);
/// particles: lattice blocks, single balls, structured (circle/helix) and random fills.
void read_particles(YamlMap& top, Scene& scene);
/// measurements: windows, axial bins, covers, casing, heat, helicoid sectors, summary interval.
void read_measurements(YamlMap m, Scene& scene);

/// measurements.bulk_density and measurements.angle_of_repose (io/scene_calibration.cpp), read
/// within read_measurements.
void read_calibration_measurements(YamlMap& m, Scene& scene);

/// flow: the feed, outlets, domain and profiles of a continuous press (after the measurements,
/// whose windows and bins it shares).
void read_flow(YamlMap m, const Material& material, Scene& scene);

/// Index of the wall called `name`, or a SceneError naming key and the walls there are.
int wall_index(const Scene& scene, YamlMap& m, const std::string& key, const std::string& name);

}  // namespace pressdem
