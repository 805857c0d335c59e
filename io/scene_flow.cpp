/// The `flow:` block of a scene: the feed, the outlets and the domain of a continuous press
/// (physics/ball_flow.hpp; keys in docs/scenes.md).
#include <cmath>
#include <numbers>
#include <sstream>
#include <variant>

#include "io/scene_sections.hpp"
#include "physics/fill.hpp"

namespace pressdem {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
/// Most residence-time bins, and most axial bins of the profiles (each window writes every bin).
constexpr double kMaxBins = 10000;

/// The casing of the scene, if it has one.
const Casing* casing_of(const Scene& scene) {
  for (const Wall& w : scene.walls)
    if (const auto* c = std::get_if<Casing>(&w.shape)) return c;
  return nullptr;
}

std::vector<double> range_of(YamlMap& m, const std::string& key, const char* what) {
  const std::vector<double> v = m.numbers(key);
  if (v.size() != 2 || !(v[1] > v[0])) m.fail(key, describe_node(m.node_of(key)), std::string("[min, max] ") + what + ", max > min");
  return v;
}

FeedRegion read_region(YamlMap m, const Scene& scene, double radius) {
  FeedRegion r;
  const std::string shape = m.choice("shape", {"box", "annular_sector"});
  if (shape == "box") {
    r.shape = FeedRegion::Shape::box;
    r.box_min = m.vec3("min");
    r.box_max = m.vec3("max");
    if (!((r.box_max.array() > r.box_min.array()).all()))
      m.fail("max", describe_node(m.node_of("max")), "a corner (m) above feed.region.min in x, y and z");
  } else {
    r.shape = FeedRegion::Shape::annular_sector;
    r.inner_radius = m.number("inner_radius", 0.0, Range::non_negative());
    r.outer_radius = m.number("outer_radius", std::nullopt, Range::positive());
    if (!(r.outer_radius > r.inner_radius))
      m.fail("outer_radius", describe_node(m.node_of("outer_radius")), "a radius (m) above inner_radius");
    const std::vector<double> z = range_of(m, "z_range", "(m)");
    r.z_min = z[0];
    r.z_max = z[1];
    const std::vector<double> a = m.numbers("angle_range", std::vector<double>{0.0, 360.0});
    if (a.size() != 2 || !(a[1] > a[0]) || a[1] - a[0] > 360.0)
      m.fail("angle_range", describe_node(m.node_of("angle_range")), "[from, to] (degrees), to > from, at most 360 apart");
    r.angle_min = a[0] * kDegree;
    r.angle_max = a[1] * kDegree;
  }
  m.finish();
  // Inside the casing: the region's box within its radius and length.
  if (const Casing* c = casing_of(scene)) {
    Vec3 lo, hi;
    r.bounds(lo, hi);
    const double reach = r.shape == FeedRegion::Shape::box
                             ? std::max({std::hypot(lo.x(), lo.y()), std::hypot(lo.x(), hi.y()), std::hypot(hi.x(), lo.y()),
                                         std::hypot(hi.x(), hi.y())})
                             : r.outer_radius;
    if (reach > c->radius || lo.z() < c->z_min || hi.z() > c->z_max) {
      std::ostringstream e;
      e << "a region inside the casing (r <= " << c->radius << " m, z in [" << c->z_min << ", " << c->z_max
        << "] m); this one reaches r = " << reach << " m, z in [" << lo.z() << ", " << hi.z() << "] m";
      YamlMap::fail_at(m.file(), YAML::Node(), "flow.feed.region", "a region outside the casing", e.str());
    }
  }
  Vec3 probe;
  RandomStream random{1};
  if (!r.sample(random, radius, probe)) {
    std::ostringstream e;
    e << "a region that holds a ball of radius " << radius << " m (it is narrower than the ball's diameter)";
    YamlMap::fail_at(m.file(), YAML::Node(), "flow.feed.region", "a region too small for one ball", e.str());
  }
  return r;
}

FeedSettings read_feed(YamlMap m, const Material& material, const Scene& scene) {
  FeedSettings f;
  if (const std::optional<SizeDistribution> d = read_ball_sizes(m, f.radius)) f.sizes.emplace(*d);
  f.material = material_of(m, scene);
  f.density = m.number("density", f.material != 0 ? scene.materials[f.material].density : material.density,
                       Range::positive());
  f.velocity = m.vec3("velocity", Vec3::Zero());
  f.seed = static_cast<std::uint64_t>(m.integer("seed", 1, Range{0, kMaxInteger}));
  f.start_time = m.number("start", 0.0, Range::non_negative());
  f.stop_time = m.number("stop", 1e300, Range::non_negative());
  if (f.stop_time < f.start_time) m.fail("stop", describe_node(m.node_of("stop")), "a time (s) not before flow.feed.start");
  f.attempts_per_ball = static_cast<int>(m.integer("attempts_per_ball", 50, Range{1, 1e6}));
  if (m.has("mass_rate") == m.has("solid_fraction"))
    m.fail("mass_rate", m.has("mass_rate") ? "both mass_rate and solid_fraction" : "neither mass_rate nor solid_fraction",
           "one of flow.feed.mass_rate (kg/h, starve-fed) or flow.feed.solid_fraction (flood-fed)");
  if (m.has("mass_rate")) f.mass_rate = m.number("mass_rate", std::nullopt, Range::positive()) / 3600.0;
  else f.solid_fraction = m.number("solid_fraction", std::nullopt, Range{0.0, 0.74, true, true});
  f.region = read_region(m.map("region"), scene, f.radius);
  m.finish();
  f.free_volume = feed_free_volume(f.region, scene.walls);
  if (!(f.free_volume > 0.0))
    YamlMap::fail_at(m.file(), YAML::Node(), "flow.feed.region", "a region that lies inside the walls",
                     "a region with room clear of the walls (none of 40000 sample points is)");
  return f;
}

/// The shaft's radius at height z, 0 without a shaft there.
double shaft_radius_at(const Scene& scene, double z) {
  double r = 0.0;
  for (const Wall& w : scene.walls)
    if (const auto* s = std::get_if<Shaft>(&w.shape))
      if (z >= s->z_min && z <= s->z_max) r = std::max(r, s->radius);
  return r;
}

Outlet read_outlet(YamlMap m, const Scene& scene, const OutletDomain& domain, double ball_radius) {
  Outlet o;
  o.name = m.text("name");
  if (m.has("cover")) {
    o.cover_wall = wall_index(scene, m, "cover", m.text("cover"));
    const auto* disc = std::get_if<AnnularDisc>(&scene.walls[o.cover_wall].shape);
    if (!disc) m.fail("cover", "'" + m.text("cover") + "'", "the name of a cover wall (type: cover)");
    o.direction = -disc->facing;  // balls leave through the cover's back
    o.z = disc->z_c;
    o.inner_radius = 0.0;
    o.outer_radius = disc->r_in;
    const double gap = disc->r_in - shaft_radius_at(scene, disc->z_c);
    if (gap < 2.0 * ball_radius) {
      std::ostringstream e;
      e << "a cover whose inner edge leaves a gap of at least one ball diameter (" << 2.0 * ball_radius
        << " m) to the shaft; this gap is " << gap << " m, which no ball can pass";
      m.fail("cover", "'" + m.text("cover") + "'", e.str());
    }
    for (const char* key : {"z", "direction", "inner_radius", "outer_radius"})
      if (m.has(key)) m.fail(key, describe_node(m.node_of(key)), "no plane keys beside cover (the cover sets them)");
  } else {
    o.z = m.number("z");
    o.direction = m.choice("direction", {"+z", "-z"}) == "+z" ? +1 : -1;
    o.inner_radius = m.number("inner_radius", 0.0, Range::non_negative());
    o.outer_radius = m.number("outer_radius", domain.radius, Range::positive());
    if (!(o.outer_radius > o.inner_radius))
      m.fail("outer_radius", describe_node(m.node_of("outer_radius")), "a radius (m) above inner_radius");
    if (o.z <= domain.z_min || o.z >= domain.z_max) {
      std::ostringstream e;
      e << "a plane inside the domain (z in (" << domain.z_min << ", " << domain.z_max
        << ") m): balls are lost before they reach this one";
      m.fail("z", describe_node(m.node_of("z")), e.str());
    }
  }
  m.finish();
  return o;
}

}  // namespace

void read_flow(YamlMap m, const Material& material, Scene& scene) {
  FlowSettings s;
  s.every_steps = static_cast<std::uint64_t>(m.integer("every_steps", 200, Range{1, 1e9}));
  s.window_steps = static_cast<std::uint64_t>(m.integer("window_steps", 20000, Range{1, 1e15}));
  double largest = 0.0;
  for (double r : scene.particles.radius) largest = std::max(largest, r);
  if (m.has("feed")) {
    s.feed = read_feed(m.map("feed"), material, scene);
    largest = std::max(largest, s.feed->radius);
  }
  // The domain: the casing's cylinder by default, so that a ball whose centre is beyond it left.
  YamlMap d = m.map("domain");
  const Casing* casing = casing_of(scene);
  if (!casing && !d.has("radius"))
    d.fail("radius", "nothing (the scene has no casing to take it from)", "the domain's radius (m)");
  s.domain.radius = d.number("radius", casing ? casing->radius + largest : 0.0, Range::positive());
  const std::vector<double> z = d.has("z_range") ? range_of(d, "z_range", "(m)")
                                                 : std::vector<double>{casing->z_min - 2 * largest, casing->z_max + 2 * largest};
  s.domain.z_min = z[0];
  s.domain.z_max = z[1];
  d.finish();
  const YAML::Node outlets = m.node("outlets");
  if (outlets.IsDefined()) {
    if (!outlets.IsSequence()) m.fail("outlets", describe_node(outlets), "a list of outlets (name with z and direction, or cover)");
    for (std::size_t k = 0; k < outlets.size(); ++k)
      s.outlets.push_back(read_outlet(YamlMap(outlets[k], m.path("outlets") + "[" + std::to_string(k) + "]", m.file()),
                                      scene, s.domain, largest));
  }
  if (!s.feed && s.outlets.empty())
    m.fail("feed", "neither feed nor outlets", "flow.feed, flow.outlets or both (a flow block with neither does nothing)");
  YamlMap rt = m.map("residence_bins");
  s.residence_bin_width = rt.number("width", 1.0, Range::positive());
  s.residence_bins = static_cast<int>(rt.integer("count", 60, Range{1, kMaxBins}));
  rt.finish();
  YamlMap b = m.map("bins");
  s.bins.width = b.number("width", scene.measure ? scene.measurements.bins.width : 0.025, Range::positive());
  const std::vector<double> bz = b.has("z_range") ? range_of(b, "z_range", "(m)")
                                 : scene.measure ? std::vector<double>{scene.measurements.bins.z_min, scene.measurements.bins.z_max}
                                 : casing ? std::vector<double>{casing->z_min, casing->z_max}
                                          : std::vector<double>{s.domain.z_min, s.domain.z_max};
  s.bins.z_min = bz[0];
  s.bins.z_max = bz[1];
  b.finish();
  if (scene.measure) s.window_steps = scene.measurements.window_steps;  // one set of windows
  const double bins = std::ceil((s.bins.z_max - s.bins.z_min) / s.bins.width - 1e-9);  // in double, as AxialBins::count()
  if (!(bins <= kMaxBins)) b.fail("width", describe_node(b.node_of("width")), "a width that makes at most 10000 bins");
  const double outer = casing ? casing->radius : s.domain.radius;
  const std::vector<double> edges = s.bins.edges();
  for (std::size_t k = 0; k + 1 < edges.size(); ++k)
    s.bin_free_volume.push_back(free_volume(AnnulusRegion{0.0, outer, edges[k], edges[k + 1]}, scene.walls, 20000));
  m.finish();
  scene.flow = std::move(s);
}

}  // namespace pressdem
