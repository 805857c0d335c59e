/// The seed library: material.from names a material file (configs/materials/) whose keys the
/// scene's material map takes, its own keys over the file's (docs/scenes.md "Seed library").
#include <filesystem>
#include <functional>
#include <fstream>

#include "io/ball_file.hpp"
#include "io/scene_sections.hpp"

namespace pressdem {

namespace {

/// Largest material file read (bytes): far above a cited library file (a few KiB).
constexpr std::uint64_t kMaxMaterialFileBytes = 64 * 1024;

std::string location(const std::string& file, const YAML::Node& at, const std::string& key) {
  std::string where = file;
  if (at.IsDefined() && at.Mark().line >= 0) where += ":" + std::to_string(at.Mark().line + 1);
  return where + ": " + key;
}

/// The text of the material file at `path`; a SceneError at material.from for a missing file, a
/// folder, anything but a regular file, or one above kMaxMaterialFileBytes.
std::string read_material_text(const std::string& path, const std::string& where) {
  try {
    require_regular_file(path, kMaxMaterialFileBytes, "64 KiB");
  } catch (const BallFileError& e) {
    throw SceneError(where + ": " + e.what());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(where + ": " + path + ": cannot be read");
  std::string text(kMaxMaterialFileBytes + 1, '\0');  // one byte more: a file that grew since stat is seen
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxMaterialFileBytes)
    throw SceneError(where + ": " + path + ": is more than 64 KiB, expected a material file of at most 64 KiB");
  return text;
}

/// A copy of a material file's map without its `size` key, for checking the material keys alone.
YAML::Node without_size(const YAML::Node& map) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : map)
    if (kv.first.Scalar() != "size") out[kv.first] = kv.second;
  return out;
}

}  // namespace

YAML::Node material_keys(YAML::Node scene_material, const std::string& scene_file,
                         const std::function<void(YamlMap)>& check_material, Material& mat,
                         const std::string& key) {
  YamlMap own(scene_material, key, scene_file);  // a map or an error naming the scene's line
  if (!scene_material.IsMap()) return scene_material;
  // The scene's own map is edited in place (its size taken out, the file's keys added), so that its
  // keys and the map itself keep their lines for the messages of the material's reader.
  YAML::Node merged = scene_material;
  const bool own_size = own.has("size");
  if (own_size) {
    YamlMap holder(scene_material, key, scene_file);
    double radius = 0.0;
    mat.size = read_ball_sizes(holder, radius);
    merged.remove("size");
  }
  if (!own.has("from")) return merged;

  const YAML::Node from = static_cast<const YAML::Node&>(scene_material)["from"];
  const std::string where = location(scene_file, from, key + ".from");
  if (!from.IsScalar() || from.Scalar().empty())
    own.fail("from", describe_node(from), "the path of a material file (relative to the scene file's folder)");
  const std::filesystem::path given(from.Scalar());
  const std::string path = given.is_absolute()
                               ? given.string()
                               : (std::filesystem::path(scene_file).parent_path() / given).lexically_normal().string();
  const std::string text = read_material_text(path, where);
  YAML::Node library;
  try {
    library = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SceneError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg +
                     " (the material file of " + where + ")");
  }
  if (!library.IsMap())
    throw SceneError(path + ":1: (top level): found " + describe_node(library) +
                     ", expected a map of material keys (density, contact_law, ...) and size (the material file of " +
                     where + ")");
  YamlMap file_keys(library, "", path);
  if (file_keys.has("from"))
    file_keys.fail("from", describe_node(file_keys.node_of("from")), "material keys and size only (a material file names no other)");
  // The file's own keys are a complete material: checked alone, errors name the file and its line.
  check_material(YamlMap(without_size(library), "", path));
  if (file_keys.has("size") && !own_size) {
    double radius = 0.0;
    mat.size = read_ball_sizes(file_keys, radius);
  }
  const YAML::Node& file_map = library;  // const: a lookup must not add keys
  const YAML::Node& scene_map = scene_material;
  const YAML::Node law = scene_map["contact_law"], library_law = file_map["contact_law"];
  const std::string file_law = library_law.IsDefined() ? library_law.Scalar() : "linear";
  if (law.IsDefined() && law.IsScalar() && law.Scalar() != file_law)
    own.fail("contact_law", describe_node(law),
             "the contact law of the material file " + path + " ('" + file_law +
                 "'): a material file fixes the law; override its values, or write a file for the other law");
  merged.remove("from");
  const YAML::Node& present = merged;  // const: a lookup must not add keys
  for (const auto& kv : library)
    if (kv.first.Scalar() != "size" && !present[kv.first.Scalar()].IsDefined()) merged[kv.first] = kv.second;
  return merged;
}

}  // namespace pressdem
