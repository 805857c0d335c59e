#include <cmath>
#include <numbers>
#include <sstream>

#include "io/scene_sections.hpp"
#include "physics/simulation.hpp"

namespace pressdem {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Wall read_plane(YamlMap& w) {
  Wall wall;
  Plane plane;
  plane.origin = w.vec3("point");
  const Vec3 normal = w.vec3("normal");
  if (normal.norm() == 0.0) w.fail("normal", "[0, 0, 0]", "a non-zero normal vector");
  plane.normal = normal.normalized();
  wall.shape = plane;
  return wall;
}

/// Casing or shaft: a cylinder of `radius` about z between z_min and z_max (m).
template <class Cylinder>
Wall read_cylinder(YamlMap& w) {
  Cylinder c;
  c.radius = w.number("radius", std::nullopt, Range::positive());
  c.z_min = w.number("z_min", std::nullopt);
  c.z_max = w.number("z_max", std::nullopt);
  if (!(c.z_max > c.z_min)) w.fail("z_max", describe_node(w.node("z_max")), "a height (m) above z_min");
  Wall wall;
  wall.shape = c;
  return wall;
}

Wall read_cover(YamlMap& w, std::size_t index, Scene& scene) {
  AnnularDisc d;
  d.z_c = w.number("z", std::nullopt);
  d.r_in = w.number("inner_radius", 0.0, Range::non_negative());
  d.r_out = w.number("outer_radius", std::nullopt, Range::positive());
  if (d.r_out <= d.r_in)
    w.fail("outer_radius", describe_node(w.node("outer_radius")), "a radius (m) above inner_radius");
  const std::string facing = w.choice("facing", {"+z", "-z"});
  d.facing = facing == "+z" ? 1 : -1;
  Wall wall;
  wall.shape = d;
  if (w.has("servo")) {
    YamlMap s = w.map("servo");
    ServoSettings servo;
    servo.wall = index;
    servo.target_pressure = s.number("pressure", std::nullopt, Range::positive());
    servo.area = std::numbers::pi * (d.r_out * d.r_out - d.r_in * d.r_in);
    servo.direction = -d.facing;
    servo.relaxation = s.number("relaxation", 0.2, {0.0, 1.0, true, false});
    servo.integral_time = s.number("integral_time", 0.05, Range::non_negative());
    servo.max_speed = s.number("max_speed", 0.1, Range::positive());
    servo.start_time = s.number("start_time", 0.0, Range::non_negative());
    s.finish();
    scene.servos.push_back(servo);
  }
  if (w.has("piston")) {
    if (w.has("servo")) w.fail("piston", "both servo and piston", "only one of servo or piston on a cover");
    YamlMap p = w.map("piston");
    PistonSettings piston;
    piston.wall = index;
    piston.speed = p.number("speed", std::nullopt, Range::positive());
    piston.max_pressure = p.number("max_pressure", std::nullopt, Range::positive());
    piston.area = std::numbers::pi * (d.r_out * d.r_out - d.r_in * d.r_in);
    piston.inward = d.facing;
    p.finish();
    scene.pistons.push_back(piston);
  }
  return wall;
}

Wall read_worm(YamlMap& w) {
  WormSpec spec;
  spec.z_start = w.number("z_start", 0.0);
  spec.tip_radius = w.number("tip_radius", std::nullopt, Range::positive());
  const int hand = w.choice("hand", {"right", "left"}, "left") == "right" ? 1 : -1;
  spec.start_angle = w.number("start_angle", 0.0) * kDegree;
  const double root = w.number("root_radius", std::nullopt, Range::positive());
  const YAML::Node sections = w.node("sections");
  if (!sections.IsSequence() || sections.size() == 0)
    w.fail("sections", describe_node(sections), "a non-empty list of worm sections {length, pitch, thickness_angle}");
  for (std::size_t k = 0; k < sections.size(); ++k) {
    YamlMap s(sections[k], w.path("sections[" + std::to_string(k) + "]"), w.file());
    WormSection section;
    section.length = s.number("length", std::nullopt, Range::positive());
    section.pitch = s.number("pitch", std::nullopt, Range::positive());
    section.thickness_angle = s.number("thickness_angle", std::nullopt, {0.0, 360.0, false, true}) * kDegree;
    section.root_radius = s.number("root_radius", root, Range::positive());
    section.hand = hand;
    if (section.root_radius >= spec.tip_radius)
      s.fail("root_radius", describe_node(sections[k]["root_radius"]), "a radius (m) below the worm's tip_radius");
    s.finish();
    spec.sections.push_back(section);
  }
  Wall wall;
  try {
    wall.shape = Worm(spec);
  } catch (const std::invalid_argument& e) {
    w.fail("sections", describe_node(sections), std::string("a consistent worm: ") + e.what());
  }
  return wall;
}

/// Axial extent [z_min, z_max] (m) of a casing, shaft or worm; false for other walls.
bool axial_extent(const Wall& w, double& z0, double& z1) {
  if (const auto* c = std::get_if<Casing>(&w.shape)) z0 = c->z_min, z1 = c->z_max;
  else if (const auto* s = std::get_if<Shaft>(&w.shape)) z0 = s->z_min, z1 = s->z_max;
  else if (const auto* m = std::get_if<Worm>(&w.shape)) z0 = m->sections().front().spec.z_start, z1 = m->end_z();
  else return false;
  return true;
}

std::string metres(double x) {
  std::ostringstream s;
  s << x << " m";
  return s.str();
}

/// Walls that cannot fit the casings: a worm's tip or a shaft reaching the casing wall, a cover
/// beyond the casing's radius or outside every casing's axial range. Walls are compared with the
/// casings whose axial range they overlap; a scene without casing has nothing to compare with.
void check_against_casings(const YAML::Node& list, const std::string& file, const Scene& scene) {
  auto fail = [&](std::size_t k, const char* key, const std::string& expected) {
    YamlMap::fail_at(file, list[k][key], "walls[" + std::to_string(k) + "]." + key, describe_node(list[k][key]),
                     expected);
  };
  std::vector<std::size_t> casings;
  for (std::size_t k = 0; k < scene.walls.size(); ++k)
    if (std::holds_alternative<Casing>(scene.walls[k].shape)) casings.push_back(k);
  if (casings.empty()) return;
  for (std::size_t k = 0; k < scene.walls.size(); ++k) {
    const Wall& w = scene.walls[k];
    double z0 = 0.0, z1 = 0.0;
    if (axial_extent(w, z0, z1) && !std::holds_alternative<Casing>(w.shape)) {
      for (std::size_t c : casings) {
        const Casing& casing = std::get<Casing>(scene.walls[c].shape);
        if (z1 <= casing.z_min || z0 >= casing.z_max) continue;
        const std::string of = " of the casing '" + scene.walls[c].name + "' (" + metres(casing.radius) + ")";
        if (const auto* worm = std::get_if<Worm>(&w.shape); worm && worm->max_radius() > casing.radius)
          fail(k, "tip_radius", "a tip radius (m) not above the radius" + of);
        if (const auto* shaft = std::get_if<Shaft>(&w.shape); shaft && shaft->radius >= casing.radius)
          fail(k, "radius", "a shaft radius (m) below the radius" + of);
      }
    }
    if (const auto* disc = std::get_if<AnnularDisc>(&w.shape)) {
      const Casing* around = nullptr;
      for (std::size_t c : casings) {
        const Casing& casing = std::get<Casing>(scene.walls[c].shape);
        if (disc->z_c >= casing.z_min && disc->z_c <= casing.z_max) {
          around = &casing;
          if (disc->r_out > casing.radius)
            fail(k, "outer_radius", "an outer radius (m) not above the radius of the casing '" + scene.walls[c].name +
                                        "' (" + metres(casing.radius) + ") around the cover");
        }
      }
      if (!around) {
        std::string ranges;
        for (std::size_t c : casings) {
          const Casing& casing = std::get<Casing>(scene.walls[c].shape);
          std::ostringstream r;
          r << (ranges.empty() ? "" : ", ") << "[" << casing.z_min << ", " << casing.z_max << "] m of '"
            << scene.walls[c].name << "'";
          ranges += r.str();
        }
        fail(k, "z", "a cover position (m) within the axial range of a casing (" + ranges + ")");
      }
    }
  }
}

}  // namespace

void check_worm_room(YamlMap& top, Scene& scene) {
  double largest = 0.0;
  for (std::size_t i = 0; i < scene.particles.size(); ++i) largest = std::max(largest, scene.particles.radius[i]);
  const YAML::Node list = top.node("walls");
  for (std::size_t k = 0; k < scene.walls.size(); ++k) {
    const auto* worm = std::get_if<Worm>(&scene.walls[k].shape);
    if (!worm) continue;
    for (std::size_t j = 0; j < worm->sections().size(); ++j) {
      const ThreadSpec& t = worm->sections()[j].spec;
      const double gap = t.pitch * (1.0 - t.thickness_angle / (2.0 * std::numbers::pi));
      if (gap >= 2.0 * largest) continue;
      const YAML::Node at = list[k]["sections"][j]["pitch"];
      std::ostringstream e;
      e << "a pitch (m) whose thread gap (pitch minus the axial thread thickness: " << gap
        << " m here) holds one ball of the largest radius (" << largest << " m: a gap of at least " << 2.0 * largest
        << " m)";
      YamlMap::fail_at(top.file(), at, "walls[" + std::to_string(k) + "].sections[" + std::to_string(j) + "].pitch",
                       describe_node(at), e.str());
    }
  }
}

void read_walls(YamlMap& top, Scene& scene) {
  const YAML::Node list = top.node("walls");
  if (!list.IsDefined() || list.IsNull()) return;
  if (!list.IsSequence()) YamlMap::fail_at(top.file(), list, "walls", describe_node(list), "a list of walls");
  for (std::size_t k = 0; k < list.size(); ++k) {
    YamlMap w(list[k], "walls[" + std::to_string(k) + "]", top.file());
    const std::string name = w.text("name", "wall" + std::to_string(k));
    for (const Wall& other : scene.walls)
      if (other.name == name) w.fail("name", "'" + name + "'", "a name no other wall has");
    const std::string type = w.choice("type", {"plane", "casing", "shaft", "cover", "worm"});
    Wall wall = type == "plane"    ? read_plane(w)
                : type == "casing" ? read_cylinder<Casing>(w)
                : type == "shaft"  ? read_cylinder<Shaft>(w)
                : type == "cover"  ? read_cover(w, k, scene)
                                   : read_worm(w);
    wall.name = name;
    wall.motion.velocity = w.vec3("velocity", Vec3::Zero());
    if (!scene.pistons.empty() && scene.pistons.back().wall == k) {
      if (w.has("velocity"))
        w.fail("velocity", describe_node(w.node("velocity")), "no velocity on a piston cover (piston.speed drives it)");
      wall.motion.velocity = Vec3(0.0, 0.0, PistonController::initial_velocity(scene.pistons.back()));
    }
    wall.motion.angular_velocity = w.number("angular_velocity", 0.0);
    if (type == "plane" && wall.motion.angular_velocity != 0.0)
      w.fail("angular_velocity", describe_node(w.node("angular_velocity")), "0 for a plane (planes do not spin)");
    if (w.has("start_time")) {
      WallStartSettings start;
      start.wall = k;
      start.start_time = w.number("start_time", std::nullopt, Range::positive());
      start.velocity = wall.motion.velocity;
      if (wall.motion.angular_velocity != 0.0)
        w.fail("start_time", describe_node(w.node("start_time")),
               "no start_time on a turning wall (start_time delays a translation: velocity or piston)");
      if (start.velocity.isZero())
        w.fail("start_time", describe_node(w.node("start_time")),
               "a wall with a velocity or a piston (start_time is when it starts to move; a servo cover "
               "takes servo.start_time)");
      wall.motion.velocity = Vec3::Zero();
      scene.wall_starts.push_back(start);
    }
    scene.wall_material.push_back(w.has("material") ? static_cast<int>(material_of(w, scene)) : -1);
    w.finish();
    scene.walls.push_back(std::move(wall));
  }
  if (scene.walls.size() > kMaxWalls)
    YamlMap::fail_at(top.file(), list, "walls", std::to_string(scene.walls.size()) + " walls",
                     "at most " + std::to_string(kMaxWalls) + " walls");
  check_against_casings(list, top.file(), scene);
}

}  // namespace pressdem
