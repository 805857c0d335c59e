#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <tuple>

#include "io/memory_estimate.hpp"
#include "io/scene_sections.hpp"
#include "physics/fill.hpp"

namespace pressdem {

namespace {

/// Most helices of a structured fill (one per ball spacing along a pitch).
constexpr double kMaxHelixPhases = 1e6;

AnnulusRegion read_region(YamlMap& m) {
  AnnulusRegion r;
  r.inner_radius = m.number("inner_radius", std::nullopt, Range::non_negative());
  r.outer_radius = m.number("outer_radius", std::nullopt, Range::positive());
  if (r.outer_radius <= r.inner_radius)
    m.fail("outer_radius", describe_node(m.node("outer_radius")), "a radius (m) above inner_radius");
  const std::vector<double> z = m.numbers("z_range");
  if (z.size() != 2 || !(z[1] > z[0])) m.fail("z_range", describe_node(m.node("z_range")), "[z_min, z_max] (m), z_max > z_min");
  r.z_min = z[0];
  r.z_max = z[1];
  return r;
}

std::string describe_fill(const char* kind, const FillReport& rep) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s: %zu balls, solid fraction %.3f of the free volume %.4g m^3", kind, rep.placed,
                rep.solid_fraction, rep.free_volume);
  return buf;
}

/// Two balls at one position have no contact normal (the run would stop on NaN forces): refused,
/// naming both balls (ids from 0 in block order), the position and the blocks they come from.
void check_distinct_positions(const YAML::Node& list, const std::vector<std::size_t>& block_start,
                              const std::string& file, const ParticleStore& store) {
  std::vector<std::uint32_t> order(store.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  auto key = [&](std::uint32_t i) {
    const Vec3& x = store.position[i];
    return std::tuple(x.x(), x.y(), x.z(), i);
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  auto block_of = [&](std::size_t i) {
    return static_cast<std::size_t>(std::upper_bound(block_start.begin(), block_start.end(), i) - block_start.begin()) - 1;
  };
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::uint32_t a = order[k - 1], b = order[k];
    if (store.position[a] != store.position[b]) continue;
    const Vec3& x = store.position[b];
    std::ostringstream found;
    found << "balls " << a << " and " << b << " both at [" << x.x() << ", " << x.y() << ", " << x.z() << "] m (ball "
          << a << " from particles[" << block_of(a) << "])";
    const std::size_t block = block_of(b);
    YamlMap::fail_at(file, list[block], "particles[" + std::to_string(block) + "]", found.str(),
                     "distinct ball positions (coincident balls have no contact normal)");
  }
}

/// Densest packing of equal spheres (Kepler): no region holds more ball volume than this fraction.
constexpr double kDensestPacking = 0.7405;

double ball_volume(double radius) { return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius; }

/// The smallest ball radius of a block (m): half the distribution's smallest diameter, else `radius`.
double smallest_radius(const std::optional<SizeDistribution>& sizes, double radius) {
  return sizes ? 0.5 * sizes->smallest() : radius;
}

/// Refuses a block before it allocates: `more` balls (an estimate from the keys) on top of those
/// placed must fit in memory; `key` names the key that drives the count.
void require_room_for(const YamlMap& m, const std::string& key, const std::string& found, double more,
                      const Scene& scene) {
  const double balls = static_cast<double>(scene.particles.size()) + more;
  std::string where = m.file();
  const YAML::Node at = m.node_of(key);
  if (at.IsDefined() && at.Mark().line >= 0) where += ":" + std::to_string(at.Mark().line + 1);
  require_memory(balls * scene_bytes_per_ball(scene.walls.size()), balls, machine_memory_bytes(), where + ": " + m.path(key),
                 found);
}

std::string count_text(const char* what, double n) {
  std::ostringstream s;
  s.precision(3);
  s << what << " (" << n << " balls)";
  return s.str();
}

}  // namespace

void read_particles(YamlMap& top, Scene& scene) {
  ParticleStore& store = scene.particles;
  const YAML::Node list = top.node("particles");
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence())
    YamlMap::fail_at(top.file(), list, "particles", describe_node(list),
                     "a list of particle blocks (each with lattice, ball, structured_fill, random_fill, from_file or "
                     "from_results)");
  std::vector<std::size_t> block_start;  // first ball of each block
  for (std::size_t k = 0; k < list.size(); ++k) {
    block_start.push_back(store.size());
    const std::string prefix = "particles[" + std::to_string(k) + "]";
    YamlMap item(list[k], prefix, top.file());
    std::uint32_t material = 0;  // the block's material (index in scene.materials)
    if (item.has("lattice")) {
      YamlMap l = item.map("lattice");
      material = material_of(l, scene);
      const Material& mat = scene.materials[material];
      const Vec3 origin = l.vec3("origin");
      const std::vector<double> counts = l.numbers("counts", std::nullopt, Range::positive());
      if (counts.size() != 3 || std::floor(counts[0]) != counts[0] || std::floor(counts[1]) != counts[1] ||
          std::floor(counts[2]) != counts[2])
        l.fail("counts", describe_node(list[k]["lattice"]["counts"]), "a list of 3 positive integers [nx, ny, nz]");
      const double spacing = l.number("spacing", std::nullopt, Range::positive());
      double radius = 0.0;
      const std::optional<SizeDistribution> sizes = read_ball_sizes(l, radius, &mat);
      const Vec3 velocity = l.vec3("velocity", Vec3::Zero());
      l.finish();
      const double balls = counts[0] * counts[1] * counts[2];  // in double: no integer overflow
      require_room_for(l, "counts", count_text(describe_node(list[k]["lattice"]["counts"]).c_str(), balls), balls, scene);
      std::optional<DiameterSampler> sampler;
      if (sizes) sampler.emplace(*sizes);
      for (int iz = 0; iz < counts[2]; ++iz)
        for (int iy = 0; iy < counts[1]; ++iy)
          for (int ix = 0; ix < counts[0]; ++ix)
            store.add(origin + spacing * Vec3(ix, iy, iz), velocity, sampler ? 0.5 * sampler->draw() : radius, mat.density);
    } else if (item.has("ball")) {
      YamlMap b = item.map("ball");
      material = material_of(b, scene);
      const Material& mat = scene.materials[material];
      const Vec3 x = b.vec3("position");
      const double radius = b.number("radius", std::nullopt, Range::positive());
      const Vec3 v = b.vec3("velocity", Vec3::Zero());
      const Vec3 w = b.vec3("omega", Vec3::Zero());
      b.finish();
      store.add(x, v, radius, mat.density, w);
    } else if (item.has("structured_fill")) {
      YamlMap f = item.map("structured_fill");
      material = material_of(f, scene);
      const Material& mat = scene.materials[material];
      StructuredFill fill;
      fill.region = read_region(f);
      fill.sizes = read_ball_sizes(f, fill.radius, &mat);
      fill.gap = f.number("gap", 0.0, Range::non_negative());
      const std::vector<double> helix = f.numbers("helix_z_range", std::vector<double>{}, {});
      if (!helix.empty()) {
        if (helix.size() != 2 || !(helix[1] > helix[0]))
          f.fail("helix_z_range", describe_node(f.node("helix_z_range")), "[z_min, z_max] (m) of the worm section");
        fill.helix_z_min = helix[0];
        fill.helix_z_max = helix[1];
        fill.pitch = f.number("pitch", std::nullopt, Range::positive());
        const double spacing = 2 * fill.radius + (fill.gap > 0 ? fill.gap : 0.02 * fill.radius);
        if (!(fill.pitch / spacing <= kMaxHelixPhases)) {  // phases = floor(pitch / spacing), physics/fill.cpp
          std::ostringstream e;
          e << "a pitch (m) of at most " << kMaxHelixPhases << " ball spacings (" << kMaxHelixPhases * spacing
            << " m for radius " << fill.radius << " m): one helix per spacing fills a pitch";
          f.fail("pitch", describe_node(f.node("pitch")), e.str());
        }
      } else {
        f.node("pitch");
      }
      fill.velocity = f.vec3("velocity", Vec3::Zero());
      f.finish();
      const std::string size_key = fill.sizes ? "size" : "radius";
      const double most = kDensestPacking * fill.region.volume() / ball_volume(smallest_radius(fill.sizes, fill.radius));
      require_room_for(f, size_key, count_text((describe_node(f.node_of(size_key)) + " in the region").c_str(), most),
                       most, scene);
      const FillReport rep = fill_structured(fill, scene.walls, mat.density, store);
      if (rep.placed == 0) f.fail("z_range", "a region where no ball fits", "room for at least one ball clear of the walls");
      scene.fill_reports.push_back(describe_fill("structured (circle/helix) fill", rep));
    } else if (item.has("random_fill")) {
      YamlMap f = item.map("random_fill");
      material = material_of(f, scene);
      const Material& mat = scene.materials[material];
      RandomFill fill;
      fill.region = read_region(f);
      fill.sizes = read_ball_sizes(f, fill.radius, &mat);
      if (f.has("count") == f.has("solid_fraction"))
        f.fail("count", describe_node(f.node("count")), "exactly one of count or solid_fraction");
      fill.count = static_cast<std::uint64_t>(f.integer("count", 0, Range::non_negative()));
      fill.solid_fraction = f.number("solid_fraction", 0.0, {0.0, 0.74, false, false});
      fill.seed = static_cast<std::uint64_t>(f.integer("seed", 1, Range::non_negative()));
      fill.max_attempts = static_cast<std::uint64_t>(f.integer("max_attempts", 1000000, Range{1, 1e12}));
      fill.velocity = f.vec3("velocity", Vec3::Zero());
      f.finish();
      const double small = smallest_radius(fill.sizes, fill.radius);
      const double most = kDensestPacking * fill.region.volume() / ball_volume(small);
      if (fill.count > 0) {
        require_room_for(f, "count", describe_node(f.node_of("count")), static_cast<double>(fill.count), scene);
        if (static_cast<double>(fill.count) > most) {
          std::ostringstream e;
          e.precision(3);
          e << "at most " << most << " balls of " << (fill.sizes ? "the smallest radius " : "radius ") << small
            << " m, what the region can hold at the "
            << "densest packing (" << kDensestPacking << " of its volume " << fill.region.volume() << " m^3)";
          f.fail("count", describe_node(f.node_of("count")), e.str());
        }
      } else {
        const double asked = fill.solid_fraction * fill.region.volume() / ball_volume(small);
        require_room_for(f, "solid_fraction", count_text(describe_node(f.node_of("solid_fraction")).c_str(), asked),
                         asked, scene);
      }
      const FillReport rep = fill_random(fill, scene.walls, mat.density, store);
      scene.fill_reports.push_back(describe_fill("random fill", rep));
      if (fill.count > 0 && rep.placed < fill.count)
        scene.fill_reports.back() += " (fewer than the " + std::to_string(fill.count) + " asked for: no room found)";
    } else if (item.has("from_file") || item.has("from_results")) {
      material = read_ball_file_block(item, item.has("from_file") ? "from_file" : "from_results", scene);
    } else {
      item.fail("lattice", describe_node(list[k]),
                "a block with one of lattice, ball, structured_fill, random_fill, from_file, from_results");
    }
    item.finish();
    if (material != 0) {  // the block's balls hold their material (the others keep 0, the default)
      store.enable(OptionalField::material);
      std::fill(store.material.begin() + static_cast<std::ptrdiff_t>(block_start.back()), store.material.end(), material);
    }
  }
  check_distinct_positions(list, block_start, top.file(), store);
}

}  // namespace pressdem
