#include <cmath>
#include <numbers>
#include <sstream>

#include "io/scene_sections.hpp"
#include "physics/helicoid_sectors.hpp"

namespace pressdem {

namespace {
/// Largest window (steps), as window_steps allows; and most axial bins (each window writes every bin).
constexpr double kMaxWindowSteps = 1e15;
constexpr double kMaxAxialBins = 10000;
}  // namespace

int wall_index(const Scene& scene, YamlMap& m, const std::string& key, const std::string& name) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < scene.walls.size(); ++k) {
    if (scene.walls[k].name == name) return static_cast<int>(k);
    names.push_back(scene.walls[k].name);
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string near = closest_name(name, names);
  m.fail(key, "'" + name + "'", "the name of a wall (" + list + ")" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
}

void read_measurements(YamlMap m, Scene& scene) {
  MeasurementSettings& s = scene.measurements;
  const double dt = scene.config.dt;
  if (m.has("window_steps") && m.has("window_revolutions"))
    m.fail("window_steps", "both window_steps and window_revolutions", "only one of them");
  double revolution_omega = 0.0;
  std::vector<int> shaft;
  const YAML::Node shaft_node = m.node("shaft");
  if (shaft_node.IsDefined()) {
    if (!shaft_node.IsSequence()) m.fail("shaft", describe_node(shaft_node), "a list of wall names");
    for (const auto& n : shaft_node) shaft.push_back(wall_index(scene, m, "shaft", n.Scalar()));
  } else {
    for (std::size_t k = 0; k < scene.walls.size(); ++k)
      if (std::holds_alternative<Worm>(scene.walls[k].shape) || std::holds_alternative<Shaft>(scene.walls[k].shape))
        shaft.push_back(static_cast<int>(k));
  }
  s.shaft_walls = shaft;
  for (int w : shaft) revolution_omega = std::max(revolution_omega, std::abs(scene.walls[w].motion.angular_velocity));
  if (m.has("window_revolutions")) {
    const double revs = m.number("window_revolutions", std::nullopt, Range::positive());
    if (revolution_omega == 0.0)
      m.fail("window_revolutions", describe_node(m.node("window_revolutions")),
             "measurements.shaft naming a turning wall (a revolution needs an angular velocity)");
    const double steps = std::round(revs * 2.0 * std::numbers::pi / revolution_omega / dt);  // in double
    if (!(steps >= 1.0 && steps <= kMaxWindowSteps)) {
      std::ostringstream e;
      e << "a window of 1 to " << kMaxWindowSteps << " steps, as measurements.window_steps (one revolution at "
        << revolution_omega << " rad/s is " << 2.0 * std::numbers::pi / revolution_omega / dt
        << " steps of " << dt << " s); this one is " << steps << " steps";
      m.fail("window_revolutions", describe_node(m.node("window_revolutions")), e.str());
    }
    s.window_steps = static_cast<std::uint64_t>(steps);
  } else {
    s.window_steps = static_cast<std::uint64_t>(m.integer("window_steps", 20000, Range{1, kMaxWindowSteps}));
  }
  s.bins.width = m.number("bin_width", 0.025, Range::positive());
  const std::vector<double> range = m.numbers("z_range", std::vector<double>{}, {});
  if (!range.empty() && (range.size() != 2 || !(range[1] > range[0])))
    m.fail("z_range", describe_node(m.node("z_range")), "[z_min, z_max] with z_max > z_min (m)");
  if (m.has("casing")) {
    s.casing_pressure = true;
    s.casing_wall = wall_index(scene, m, "casing", m.text("casing"));
    const Wall& w = scene.walls[s.casing_wall];
    const auto* casing = std::get_if<Casing>(&w.shape);
    if (!casing) m.fail("casing", "'" + w.name + "'", "the name of a wall of type casing");
    s.casing_radius = casing->radius;
    s.bins.z_min = casing->z_min;
    s.bins.z_max = casing->z_max;
  }
  if (!range.empty()) {
    s.bins.z_min = range[0];
    s.bins.z_max = range[1];
  } else if (s.casing_wall < 0) {
    m.fail("z_range", "nothing", "[z_min, z_max] (m) when no casing is measured");
  }
  const double bins = std::ceil((s.bins.z_max - s.bins.z_min) / s.bins.width - 1e-9);  // as AxialBins::count()
  if (!(bins <= kMaxAxialBins)) {
    std::ostringstream e;
    e << "a bin width (m) that makes at most " << kMaxAxialBins << " bins over [" << s.bins.z_min << ", "
      << s.bins.z_max << "] m (at least " << (s.bins.z_max - s.bins.z_min) / kMaxAxialBins << " m); this one makes "
      << bins << " bins";
    m.fail("bin_width", describe_node(m.node("bin_width")), e.str());
  }
  s.heat = m.boolean("heat", false);
  const YAML::Node covers = m.node("covers");
  if (covers.IsDefined()) {
    if (!covers.IsSequence()) m.fail("covers", describe_node(covers), "a list of cover wall names");
    for (const auto& n : covers) {
      const int w = wall_index(scene, m, "covers", n.Scalar());
      const auto* disc = std::get_if<AnnularDisc>(&scene.walls[w].shape);
      if (!disc) m.fail("covers", "'" + n.Scalar() + "'", "the name of a wall of type cover");
      s.cover_walls.push_back(w);
      s.cover_areas.push_back(std::numbers::pi * (disc->r_out * disc->r_out - disc->r_in * disc->r_in));
    }
  }
  if (m.has("helicoid")) {
    YamlMap h = m.map("helicoid");
    const int w = wall_index(scene, h, "worm", h.text("worm"));
    if (!std::holds_alternative<Worm>(scene.walls[w].shape)) h.fail("worm", "'" + scene.walls[w].name + "'", "the name of a wall of type worm");
    scene.sectors.worm_wall = w;
    scene.sectors.turns = static_cast<int>(h.integer("turns", 2, Range{1, 1000}));
    h.finish();
    s.helicoid_wall = w;
    s.sector_area = helicoid_sector_areas(scene.walls[w], scene.sectors.turns);
  }
  const YAML::Node from = m.node_of("summary_from");
  if (from.IsDefined() && from.IsScalar() && from.Scalar() == "steady") {
    m.node("summary_from");
    scene.summary.from_steady = true;
  } else {
    scene.summary.from = m.number("summary_from", 0.0, Range::non_negative());
  }
  scene.summary.to = m.number("summary_to", 1e300, Range::non_negative());
  read_calibration_measurements(m, scene);
  if (scene.summary.to < scene.summary.from)
    m.fail("summary_to", describe_node(m.node("summary_to")), "a time (s) not before measurements.summary_from");
  m.finish();
  scene.measure = true;
}

}  // namespace pressdem
