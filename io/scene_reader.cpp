#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/time_step.hpp"
#include "physics/skin_rule.hpp"
#include "io/memory_estimate.hpp"
#include "io/scene_sections.hpp"
#include "io/text_escape.hpp"
#include "physics/contact_model_registry.hpp"
#include "physics/damping_model_registry.hpp"
#include "physics/hertz_mindlin_law.hpp"
#include "physics/hysteretic_linear_law.hpp"
#include "physics/simulation.hpp"

namespace pressdem {

namespace {

constexpr std::size_t kMaxNameBytes = 128;

/// The hertz_mindlin law's material keys: the balls' E, nu and e, the walls' (defaults: the balls').
void read_hertz_material(YamlMap& m, SimulationConfig& c) {
  for (const char* key : {"normal_stiffness", "shear_stiffness", "wall_normal_stiffness", "wall_shear_stiffness"})
    if (m.has(key))
      m.fail(key, describe_node(m.node(key)),
             "no stiffness with contact_law hertz_mindlin (it derives its stiffness from young_modulus and "
             "poisson_ratio)");
  const Range poisson{-1.0, 0.5, true, true};
  const Range restitution{0.0, 1.0, true, false};
  HertzMaterial& ball = c.ball_material;
  ball.young_modulus = m.number("young_modulus", std::nullopt, Range::positive());
  ball.poisson_ratio = m.number("poisson_ratio", std::nullopt, poisson);
  ball.restitution = m.number("restitution", std::nullopt, restitution);
  HertzMaterial wall;
  wall.young_modulus = m.number("wall_young_modulus", ball.young_modulus, Range::positive());
  wall.poisson_ratio = m.number("wall_poisson_ratio", ball.poisson_ratio, poisson);
  wall.restitution = m.number("wall_restitution", ball.restitution, restitution);
  // kn and ks follow from the smallest ball once the particles are read (set_reference_stiffness).
  c.particle_contact = hertz_mindlin_parameters(ball, ball, c.particle_contact.friction, 1.0, true);
  c.wall_contact = hertz_mindlin_parameters(ball, wall, c.particle_contact.friction, 1.0, false);
}

/// The rolling resistance keys: the model (the law's loops with its torque), mu_r for ball-ball and
/// ball-wall contacts, and the EPSD dashpot's eta_r.
void read_rolling_resistance(YamlMap& m, SimulationConfig& c) {
  const std::string none(rolling_resistance_name(RollingResistance::none));
  const std::string constant(rolling_resistance_name(RollingResistance::constant_torque));
  const std::string epsd(rolling_resistance_name(RollingResistance::epsd));
  const std::string model = m.choice("rolling_resistance", {none, constant, epsd}, none);
  if (model != epsd)
    for (const char* key : {"rolling_damping", "wall_rolling_damping"})
      if (m.has(key))
        m.fail(key, describe_node(m.node(key)), "no rolling damping with rolling_resistance " + model + " (only epsd has one)");
  if (model == none) {
    for (const char* key : {"rolling_friction", "wall_rolling_friction"})
      if (m.has(key))
        m.fail(key, describe_node(m.node(key)), "no rolling friction with rolling_resistance none (the default)");
    return;
  }
  const RollingResistance rolling = model == epsd ? RollingResistance::epsd : RollingResistance::constant_torque;
  const ContactModel* with_torque = find_contact_model(c.contact_model.name, rolling);
  if (!with_torque)  // a law registered from outside (register_contact_model) has no rolling form
    m.fail("rolling_resistance", "'" + model + "'",
           "none with contact_law " + std::string(c.contact_model.name) + " (rolling resistance is built for the "
           "built-in laws)");
  c.contact_model = *with_torque;
  c.rolling_resistance = rolling;
  c.particle_contact.rolling_friction = m.number("rolling_friction", std::nullopt, Range::non_negative());
  c.wall_contact.rolling_friction =
      m.number("wall_rolling_friction", c.particle_contact.rolling_friction, Range::non_negative());
  if (rolling == RollingResistance::epsd) {
    c.particle_contact.rolling_damping = m.number("rolling_damping", 0.3, Range::non_negative());
    c.wall_contact.rolling_damping = m.number("wall_rolling_damping", c.particle_contact.rolling_damping, Range::non_negative());
  }
}

/// The hysteretic_linear law's unloading stiffnesses k2, each above its loading stiffness, and its
/// optional plastic overlap limits; other laws refuse the keys.
void read_unloading_stiffness(YamlMap& m, SimulationConfig& c) {
  if (c.contact_model.name != HystereticLinearLaw::kName) {
    for (const char* key : {"unloading_stiffness", "wall_unloading_stiffness", "plastic_overlap_limit",
                            "wall_plastic_overlap_limit"})
      if (m.has(key))
        m.fail(key, describe_node(m.node(key)),
               std::string(key).find("plastic") != std::string::npos
                   ? "no plastic overlap limit with contact_law " + std::string(c.contact_model.name) +
                         " (only hysteretic_linear has one)"
                   : "no unloading stiffness with contact_law " + std::string(c.contact_model.name) +
                         " (only hysteretic_linear has one)");
    return;
  }
  auto above = [&](const char* key, std::optional<double> fallback, double loading, const char* loading_key) {
    const double k2 = m.number(key, fallback, Range::positive());
    if (!(k2 > loading)) {
      std::ostringstream found, expected;
      if (m.has(key)) found << describe_node(m.node(key));
      else found << "nothing, so material.unloading_stiffness = " << k2;
      expected << "a stiffness above material." << loading_key << " = " << loading
               << " N/m (the unloading branch is the stiffer one)";
      m.fail(key, found.str(), expected.str());
    }
    return k2;
  };
  c.particle_contact.unloading_stiffness = above("unloading_stiffness", std::nullopt, c.particle_contact.kn, "normal_stiffness");
  c.wall_contact.unloading_stiffness = above("wall_unloading_stiffness", c.particle_contact.unloading_stiffness,
                                             c.wall_contact.kn, "wall_normal_stiffness");
  // Luding's k2(delta_max) when given (0: k2 constant).
  const Range fraction{0.0, 1.0, true, false};
  if (m.has("plastic_overlap_limit"))
    c.particle_contact.plastic_overlap_limit = m.number("plastic_overlap_limit", std::nullopt, fraction);
  if (m.has("wall_plastic_overlap_limit") || m.has("plastic_overlap_limit"))
    c.wall_contact.plastic_overlap_limit =
        m.number("wall_plastic_overlap_limit", c.particle_contact.plastic_overlap_limit, fraction);
}

}  // namespace

void read_material(YamlMap m, SimulationConfig& c, Material& mat) {
  mat.density = m.number("density", std::nullopt, Range::positive());
  c.contact_model = *find_contact_model(m.choice("contact_law", contact_model_names(), "linear"));
  c.particle_contact.friction = m.number("friction", 0.0, Range::non_negative());
  if (c.contact_model.name == HertzMindlinLaw::kName) {
    read_hertz_material(m, c);
  } else {
    c.particle_contact.kn = m.number("normal_stiffness", std::nullopt, Range::positive());
    c.particle_contact.ks = m.number("shear_stiffness", c.particle_contact.kn, Range::positive());
    c.wall_contact = c.particle_contact;
    c.wall_contact.kn = m.number("wall_normal_stiffness", c.particle_contact.kn, Range::positive());
    c.wall_contact.ks = m.number("wall_shear_stiffness", c.particle_contact.ks, Range::positive());
  }
  c.wall_contact.friction = m.number("wall_friction", c.particle_contact.friction, Range::non_negative());
  read_unloading_stiffness(m, c);
  read_rolling_resistance(m, c);
  m.finish();
}

namespace {

void read_damping(YamlMap m, SimulationConfig& c) {
  const bool hertz = c.contact_model.name == HertzMindlinLaw::kName;
  const std::string model = m.choice("model", damping_model_names(), hertz ? "viscous" : "local");
  c.damping = *find_damping_model(model);
  // The hertz_mindlin law's dashpots follow its restitution, and only the viscous model books their work.
  if (hertz && model != "viscous" && (c.particle_contact.viscous_ratio > 0.0 || c.wall_contact.viscous_ratio > 0.0))
    m.fail("model", "'" + model + "'",
           "viscous with contact_law hertz_mindlin and a restitution below 1 (the viscous model books the "
           "restitution dashpots' work), or material.restitution and wall_restitution 1");
  // The built-in models' parameters (a model with parameters of its own reads them here too).
  if (model == "local") {
    c.local_damping = m.number("coefficient", 0.14, {0.0, 1.0, false, true});
  } else if (model == "viscous") {
    if (hertz && m.has("coefficient"))
      m.fail("coefficient", describe_node(m.node("coefficient")),
             "no coefficient with contact_law hertz_mindlin: its dashpots follow material.restitution");
    if (!hertz) {
      const double ratio = m.number("coefficient", 0.14, {0.0, 1.0, false, true});
      c.particle_contact.viscous_ratio = c.wall_contact.viscous_ratio = ratio;
    }
    const bool pull = m.boolean("allow_pulling", false);
    c.particle_contact.allow_pulling = c.wall_contact.allow_pulling = pull;
  }
  m.finish();
}

/// A value for a message: in single quotes, control bytes escaped.
std::string quoted(const std::string& v) { return "'" + control_escaped(v) + "'"; }

bool has_control_character(const std::string& v) {
  return std::any_of(v.begin(), v.end(), [](char ch) {
    const unsigned char c = static_cast<unsigned char>(ch);
    return c < 0x20 || c == 0x7f;
  });
}

/// The name is one folder name (results/<name>, sweep case names), never a path.
void check_name(const YamlMap& top, const std::string& name, bool from_file_name) {
  const bool ok = !name.empty() && name.size() <= kMaxNameBytes && name.find_first_of("/\\") == std::string::npos &&
                  name.front() != '.' && !has_control_character(name);
  if (!ok)
    top.fail("name", quoted(name) + (from_file_name ? " (the scene file's name without .yaml)" : ""),
             "a name, not a path: 1 to " + std::to_string(kMaxNameBytes) +
                 " bytes, no '/', '\\' or control character, not starting with '.'");
}

/// A scene writes below the working folder only; `run --output FOLDER` (the user's choice) may be anything.
void check_output_directory(const YamlMap& out, const std::string& directory) {
  bool ok = !directory.empty() && directory.front() != '/' && !has_control_character(directory);
  for (const std::filesystem::path& part : std::filesystem::path(directory)) ok = ok && part != "..";
  if (!ok)
    out.fail("directory", quoted(directory),
             "a relative folder below the working folder: not empty, not starting with '/', no '..' component, "
             "no control character (run --output FOLDER may name any folder)");
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream s;
    s << file << ":" << e.mark.line + 1 << ": malformed YAML: " << e.msg;
    throw SceneError(s.str());
  }
  if (!root.IsDefined() || root.IsNull())
    throw SceneError(file + ": the scene is empty; expected a map with at least 'material', 'particles' and 'time'");
  if (!root.IsMap())
    throw SceneError(file + ":1: (top level): found " + describe_node(root) +
                     ", expected a YAML map of scene keys (material, particles, time, ...)");

  Scene scene;
  scene.file = file;
  scene.text = text;
  YamlMap top(root, "", file);
  scene.name = top.text("name", std::filesystem::path(file).stem().string());
  check_name(top, scene.name, !top.has("name"));
  Material mat;  // the scene's own, scene.materials[0] once read
  if (!top.has("material")) top.fail("material", "nothing (the key is required)", "a map with density and stiffness");
  const YAML::Node material = material_keys(
      top.node("material"), file,
      [](YamlMap keys) {
        SimulationConfig probe;
        Material unused;
        read_material(std::move(keys), probe, unused);
      },
      mat);
  read_material(YamlMap(material, "material", file), scene.config, mat);
  read_damping(top.map("damping"), scene.config);
  scene.materials.push_back(std::move(mat));
  read_named_materials(top, scene);
  scene.config.gravity = top.vec3("gravity", Vec3(0.0, -9.81, 0.0));
  read_walls(top, scene);

  YamlMap nb = top.map("neighbours");
  scene.config.skin = nb.number("skin", 0.0, Range::non_negative());
  scene.config.resort_every_steps = static_cast<int>(nb.integer("resort_every_steps", 1000, Range::non_negative()));
  nb.finish();

  YamlMap g = top.map("guards");
  scene.config.guards.max_overlap_fraction = g.number("max_overlap_fraction", 0.5, Range::positive());
  scene.config.guards.max_energy_residual = g.number("max_energy_residual", 0.05, Range::positive());
  scene.config.guards.action = g.choice("action", {"stop", "warn"}, "stop") == "stop" ? GuardAction::stop
                                                                                      : GuardAction::warn;
  g.finish();

  read_particles(top, scene);
  const YAML::Node& lookup = root;  // const: a lookup must not add keys to the scene
  const YAML::Node flow_node = lookup["flow"];
  // (a missing key gives an invalid node, of which only IsDefined() may be asked)
  const YAML::Node feed = flow_node.IsDefined() && flow_node.IsMap() ? flow_node["feed"] : YAML::Node();
  const bool fed = feed.IsDefined() && feed.IsMap();
  if (scene.particles.size() == 0 && !fed)
    throw SceneError(file + ": particles: found no particles, expected at least one ball, lattice block or fill "
                            "(or a flow.feed that brings them)");
  check_worm_room(top, scene);
  // The balls the step must hold: those of the scene and, for a feed, one of the feed's radius.
  ParticleStore bounding = scene.particles;
  if (fed) {
    // The feed's smallest and largest ball (read here as flow.feed will read them, errors alike):
    // two balls, so that ball-ball contacts count.
    YamlMap sizes(feed, "flow.feed", file);
    double largest = 0.0;
    const std::optional<SizeDistribution> d = read_ball_sizes(sizes, largest);
    const std::uint32_t fed_material = material_of(sizes, scene);  // as flow.feed.material reads it
    const YAML::Node density = feed["density"];
    const double rho = density.IsDefined() && density.IsScalar() ? density.as<double>(0.0)
                                                                  : scene.materials[fed_material].density;
    if (rho > 0.0 && std::isfinite(rho)) {
      bounding.add(Vec3::Zero(), Vec3::Zero(), d ? 0.5 * d->smallest() : largest, rho);
      bounding.add(Vec3::Zero(), Vec3::Zero(), largest, rho);
      if (fed_material != 0) {  // the fed balls' material, for the step limits
        bounding.enable(OptionalField::material);
        bounding.material[bounding.size() - 1] = bounding.material[bounding.size() - 2] = fed_material;
      }
    }
  }
  const double smallest =
      bounding.size() > 0 ? *std::min_element(bounding.radius.begin(), bounding.radius.end()) : 1.0;  // m
  if (scene.config.contact_model.name == HertzMindlinLaw::kName && bounding.size() > 0) {
    set_reference_stiffness(scene.config.particle_contact, smallest, true);
    set_reference_stiffness(scene.config.wall_contact, smallest, false);
  }
  build_material_table(scene, bounding, smallest);
  scene.dt_critical = scene_critical_dt(scene.config, bounding, scene.walls.size());
  scene.dt_single_contact = scene_single_contact_dt(scene.config, bounding, scene.walls.size());
  YamlMap t = top.map("time");
  if (!top.has("time")) top.fail("time", "nothing (the key is required)", "a map with duration or steps");
  const bool forced = t.boolean("force_dt", false);
  if (t.has("dt") && t.has("dt_fraction"))
    t.fail("dt", "both dt and dt_fraction", "only one of time.dt (s) or time.dt_fraction (of dt_crit)");
  if (t.has("dt")) {
    scene.config.dt = t.number("dt", std::nullopt, Range::positive());
    t.node("dt_fraction");
    if (scene.config.dt > scene.dt_critical && !forced) {
      std::ostringstream s;
      s << "a time step <= dt_crit = " << scene.dt_critical
        << " s (lower time.dt, use time.dt_fraction, or set time.force_dt: true)";
      t.fail("dt", describe_node(root["time"]["dt"]), s.str());
    }
  } else {
    const double default_fraction =
        scene.config.contact_model.name == HertzMindlinLaw::kName ? kDefaultHertzDtFraction : kDefaultDtFraction;
    const double fraction = t.number("dt_fraction", default_fraction, Range{0.0, forced ? 10.0 : 1.0, true, false});
    scene.config.dt = fraction * scene.dt_critical;
    if (!std::isfinite(scene.config.dt))
      t.fail("dt_fraction", describe_node(root["time"]["dt_fraction"]),
             "time.dt in seconds: this scene has no contacts to derive dt_crit from");
    if (!(scene.config.dt > 0.0)) {
      std::ostringstream s;
      s << "a time step > 0 s (dt_crit = " << scene.dt_critical << " s: material.normal_stiffness or density out of scale)";
      t.fail("dt_fraction", describe_node(root["time"]["dt_fraction"]), s.str());
    }
  }
  if (t.has("steps") && t.has("duration"))
    t.fail("steps", "both steps and duration", "only one of time.steps or time.duration (s)");
  if (t.has("steps")) {
    scene.steps = static_cast<std::uint64_t>(t.integer("steps", std::nullopt, Range::non_negative()));
    t.node("duration");
  } else {
    const double duration = t.number("duration", std::nullopt, Range::non_negative());
    const double steps = std::round(duration / scene.config.dt);  // in double: no integer overflow
    if (!(steps <= kMaxInteger)) {
      std::ostringstream s;
      s << "a run of at most " << kMaxInteger << " steps, as time.steps (" << kMaxInteger * scene.config.dt
        << " s at dt = " << scene.config.dt << " s); this one is " << steps << " steps";
      t.fail("duration", describe_node(root["time"]["duration"]), s.str());
    }
    scene.steps = static_cast<std::uint64_t>(steps);
  }
  t.finish();

  if (top.has("measurements")) read_measurements(top.map("measurements"), scene);
  if (top.has("flow")) read_flow(top.map("flow"), scene.materials[0], scene);
  if (scene.flow && scene.flow->feed && scene.config.skin == 0.0) {
    // The skin the engine would choose from the smallest ball, fed ones included.
    const FeedSettings& feed = *scene.flow->feed;
    double r_min = feed.sizes ? 0.5 * feed.sizes->distribution().smallest() : feed.radius;
    for (double r : scene.particles.radius) r_min = std::min(r_min, r);
    scene.config.skin = chosen_skin(0.0, r_min);
  }
  if (scene.summary.from_steady && !scene.flow)
    throw SceneError(file + ": measurements.summary_from: found 'steady', expected a time (s): a steady state needs a "
                            "flow block (a continuous press)");
  // The servo's gain from the stiffest branch of a wall contact (a hysteretic law's k2): conservative.
  for (ServoSettings& servo : scene.servos) servo.stiffness = loaded_stiffness(scene.config.wall_contact);

  YamlMap out = top.map("output");
  scene.output.directory = out.text("directory", "results/" + scene.name);
  check_output_directory(out, scene.output.directory);
  scene.output.record_every = static_cast<std::uint64_t>(out.integer("record_every", 100, Range::non_negative()));
  scene.output.snapshot_every = static_cast<std::uint64_t>(out.integer("snapshot_every", 0, Range::non_negative()));
  scene.output.checkpoint_every = static_cast<std::uint64_t>(out.integer("checkpoint_every", 0, Range::non_negative()));
  scene.output.plots = out.boolean("plots", true);
  out.finish();
  scene.has_sweep = top.has("sweep");
  top.node("sweep");
  top.finish();
  const MemoryEstimate need = estimate_memory(scene);
  std::ostringstream found;
  found << scene.particles.size() << " balls of " << need.bytes_per_ball << " bytes each with " << scene.walls.size()
        << " walls";
  require_memory(need.total(), need.balls, machine_memory_bytes(), file + ": particles", found.str());
  return scene;
}

std::string read_scene_text(const std::string& path) {
  // stat, not open: opening a FIFO would wait for a writer, and /dev/zero never ends.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw SceneError(path + ": no such scene file");
    throw SceneError(path + ": cannot be read (" + std::strerror(errno) + ")");
  }
  if (S_ISDIR(st.st_mode)) throw SceneError(path + ": is a folder, expected a YAML scene file");
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISFIFO(st.st_mode)  ? "a FIFO"
                       : S_ISCHR(st.st_mode) ? "a character device"
                       : S_ISBLK(st.st_mode) ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw SceneError(path + ": is " + std::string(kind) + ", expected a regular YAML scene file");
  }
  const auto too_big = [&](const std::string& size) {
    return SceneError(path + ": is " + size + " bytes, expected a scene file of at most " +
                      std::to_string(kMaxSceneFileBytes) + " bytes (1 MiB)");
  };
  if (static_cast<unsigned long long>(st.st_size) > kMaxSceneFileBytes) throw too_big(std::to_string(st.st_size));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(path + ": cannot be read");
  std::string text(kMaxSceneFileBytes + 1, '\0');  // one byte more: a file that grew since stat is seen
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxSceneFileBytes) throw too_big("more than " + std::to_string(kMaxSceneFileBytes));
  return text;
}

Scene read_scene(const std::string& path) { return parse_scene(read_scene_text(path), path); }

}  // namespace pressdem
