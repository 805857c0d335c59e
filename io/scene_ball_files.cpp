/// Decoder of the particle blocks that read balls from a file: from_file (a CSV ball file) and
/// from_results (a snapshot of an earlier run's results.h5).
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <sstream>

#include "io/ball_file.hpp"
#include "io/memory_estimate.hpp"
#include "io/results_snapshot.hpp"
#include "io/scene_sections.hpp"
#include "physics/fill.hpp"

namespace pressdem {

namespace {

/// Default overlap a ball of a file may have with a wall or another ball, as a fraction of its
/// (the smaller) radius: room for the contact overlaps of a settled or pressed state.
constexpr double kDefaultOverlapTolerance = 0.05;

/// "FILE:LINE: KEY" of a key of m, as messages begin.
std::string location(const YamlMap& m, const std::string& key) {
  std::string where = m.file();
  const YAML::Node at = m.node_of(key);
  if (at.IsDefined() && at.Mark().line >= 0) {
    where += ':';
    where += std::to_string(at.Mark().line + 1);
  }
  return where + ": " + m.path(key);
}

/// snapshot: last (the default) or an index from 0.
std::optional<std::size_t> read_snapshot_choice(YamlMap& f) {
  const YAML::Node n = f.node("snapshot");
  if (!n.IsDefined() || n.IsNull() || (n.IsScalar() && n.Scalar() == "last")) return std::nullopt;
  unsigned long long index = 0;
  const std::string text = n.IsScalar() ? n.Scalar() : "";
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    f.fail("snapshot", describe_node(n), "last or a snapshot index (an integer >= 0, the n-th snapshot of the file from 0)");
  return static_cast<std::size_t>(index);
}

std::string vector_text(const Vec3& x) {
  std::ostringstream s;
  s << "[" << x.x() << ", " << x.y() << ", " << x.z() << "]";
  return s.str();
}

}  // namespace

std::uint32_t read_ball_file_block(YamlMap& item, const std::string& kind, Scene& scene) {
  YamlMap f = item.map(kind);
  const std::uint32_t material = material_of(f, scene);
  const Material& mat = scene.materials[material];
  const std::string named = f.text("path");
  if (named.empty()) f.fail("path", "''", "the path of a file to read");
  const std::filesystem::path given(named);
  const std::string path =
      given.is_absolute() ? named : (std::filesystem::path(f.file()).parent_path() / given).lexically_normal().string();
  const double tolerance = f.number("overlap_tolerance", kDefaultOverlapTolerance, {0.0, 0.5, false, true});
  const std::optional<std::size_t> snapshot = kind == "from_results" ? read_snapshot_choice(f) : std::nullopt;
  f.finish();

  const auto check_count = [&](std::size_t n) {
    const double balls = static_cast<double>(scene.particles.size() + n);
    require_memory(balls * scene_bytes_per_ball(scene.walls.size()), balls, machine_memory_bytes(), location(f, "path"),
                   path + " with up to " + std::to_string(n) + " balls");
  };
  BallRows rows;
  try {
    if (kind == "from_file") {
      rows = read_ball_csv(path, check_count);
    } else {
      require_regular_file(path, UINT64_MAX, "");
      rows = read_results_snapshot(path, snapshot, check_count);
    }
  } catch (const BallFileError& e) {
    throw SceneError(location(f, "path") + ": " + e.what());
  }

  ParticleStore& store = scene.particles;
  const std::size_t first = store.size();
  store.reserve(first + rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    store.add(rows.position[k], rows.velocity[k], rows.radius[k], mat.density, rows.omega[k]);
  if (const std::optional<PlacementConflict> c = first_conflict(store, first, scene.walls, tolerance)) {
    std::ostringstream found;
    found << rows.where(c->ball - first) << ": the ball at " << vector_text(store.position[c->ball]) << " m of radius "
          << store.radius[c->ball] << " m overlapping ";
    if (c->wall >= 0) found << "wall '" << scene.walls[static_cast<std::size_t>(c->wall)].name << "'";
    else if (c->other >= first) found << "the ball of " << rows.where(c->other - first);
    else found << "ball " << c->other << " of an earlier block";
    found << " by " << c->overlap << " m";
    std::ostringstream expected;
    expected << "balls clear of the walls and of each other, overlapping by at most overlap_tolerance = " << tolerance
             << " of the (smaller) radius";
    f.fail("path", found.str(), expected.str());
  }
  scene.fill_reports.push_back(kind + ": " + std::to_string(rows.size()) + " balls from " + rows.source);
  return material;
}

}  // namespace pressdem
