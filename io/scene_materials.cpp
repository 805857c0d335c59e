/// Materials per ball and per wall (docs/scenes.md "Materials"): the `materials` block, the
/// `material` key of particle blocks and walls, and the table of every pair's contact parameters
/// built by the pair rules of physics/material_table.hpp.
#include <algorithm>
#include <sstream>

#include "io/scene_sections.hpp"
#include "io/text_escape.hpp"
#include "physics/contact_model_registry.hpp"
#include "physics/hertz_mindlin_law.hpp"

namespace pressdem {

namespace {

constexpr std::size_t kMaxMaterialNameBytes = 64;
constexpr std::size_t kMaxMaterials = 64;

std::string names_of(const Scene& scene) {
  std::string list;
  for (const Material& m : scene.materials) list += (list.empty() ? "" : ", ") + m.name;
  return list;
}

bool valid_name(const std::string& name) {
  return !name.empty() && name.size() <= kMaxMaterialNameBytes &&
         std::all_of(name.begin(), name.end(), [](char c) {
           return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
         });
}

bool hertz(const Scene& scene) { return scene.config.contact_model.name == HertzMindlinLaw::kName; }

}  // namespace

void read_named_materials(YamlMap& top, Scene& scene) {
  Material& own = scene.materials.front();
  own.name = "default";
  own.pair = scene.config.particle_contact;
  own.wall = scene.config.wall_contact;
  own.elastic = scene.config.ball_material;
  if (!top.has("materials")) return;
  const YAML::Node list = top.node("materials");
  if (!list.IsMap() || list.size() == 0)
    YamlMap::fail_at(top.file(), list, "materials", describe_node(list),
                     "a map of material names to material maps (the keys of `material`)");
  if (list.size() + 1 > kMaxMaterials)
    YamlMap::fail_at(top.file(), list, "materials", std::to_string(list.size()) + " materials",
                     "at most " + std::to_string(kMaxMaterials - 1) + " besides `material`");
  const std::string law(scene.config.contact_model.name);
  const std::string rolling(rolling_resistance_name(scene.config.rolling_resistance));
  for (const auto& entry : list) {
    const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : describe_node(entry.first);
    const std::string key = "materials." + control_escaped(name);
    if (!valid_name(name) || name == "default")
      YamlMap::fail_at(top.file(), entry.first, "materials", "the name '" + control_escaped(name) + "'",
                       "a material name of 1 to 64 letters, digits, '_' or '-', not 'default' (the scene's "
                       "`material`)");
    for (const Material& m : scene.materials)
      if (m.name == name)
        YamlMap::fail_at(top.file(), entry.first, "materials", "'" + name + "' twice", "a name no other material has");
    Material mat;
    mat.name = name;
    SimulationConfig probe;
    const YAML::Node keys = material_keys(
        entry.second, top.file(),
        [](YamlMap m) {
          SimulationConfig c;
          Material unused;
          read_material(std::move(m), c, unused);
        },
        mat, key);
    YamlMap m(keys, key, top.file());
    // One law per scene: a material names the scene's law and rolling resistance or none.
    const std::string its_law = m.has("contact_law") ? m.text("contact_law") : law;
    if (its_law != law)
      m.fail("contact_law", "'" + control_escaped(its_law) + "'", "the scene's law '" + law + "' or none (one law per scene)");
    const std::string its_rolling = m.has("rolling_resistance") ? m.text("rolling_resistance") : rolling;
    if (its_rolling != rolling)
      m.fail("rolling_resistance", "'" + control_escaped(its_rolling) + "'",
             "the scene's rolling resistance '" + rolling + "' or none (one model per scene)");
    YAML::Node completed = keys;
    completed["contact_law"] = law;
    completed["rolling_resistance"] = rolling;
    read_material(YamlMap(completed, key, top.file()), probe, mat);
    mat.pair = probe.particle_contact;
    mat.wall = probe.wall_contact;
    mat.elastic = probe.ball_material;
    if (!hertz(scene)) {  // the linear laws' dashpots follow the damping block
      mat.pair.viscous_ratio = mat.wall.viscous_ratio = scene.config.particle_contact.viscous_ratio;
    } else if (scene.config.damping != DampingModel::viscous && (mat.pair.viscous_ratio > 0.0 || mat.wall.viscous_ratio > 0.0)) {
      YamlMap check(completed, key, top.file());
      check.fail("restitution", describe_node(completed["restitution"]),
                 "1 with a damping model other than viscous (the viscous model books the restitution dashpots' work)");
    }
    mat.pair.allow_pulling = mat.wall.allow_pulling = scene.config.particle_contact.allow_pulling;
    scene.materials.push_back(std::move(mat));
  }
}

std::uint32_t material_of(YamlMap& block, const Scene& scene) {
  if (!block.has("material")) return 0;
  const YAML::Node value = block.node("material");
  const std::string name = value.IsScalar() ? value.Scalar() : "";
  for (std::size_t k = 0; k < scene.materials.size(); ++k)
    if (scene.materials[k].name == name) return static_cast<std::uint32_t>(k);
  block.fail("material", describe_node(value), "the name of a material: one of " + names_of(scene) +
                                                   " (default: the scene's `material`; more under `materials`)");
}

void build_material_table(Scene& scene, const ParticleStore& balls, double reference_radius) {
  const bool walls_named = std::any_of(scene.wall_material.begin(), scene.wall_material.end(), [](int m) { return m >= 0; });
  if (scene.materials.size() < 2 && !walls_named) return;
  SimulationConfig& c = scene.config;
  MaterialTable& t = c.materials;
  const std::size_t n = scene.materials.size(), nw = scene.walls.size();
  t.ball_materials = static_cast<int>(n);
  t.walls = static_cast<int>(nw);
  t.pair.assign(n * n, ContactParameters{});
  t.wall.assign(n * nw, ContactParameters{});
  t.elastic.clear();
  const bool h = hertz(scene);
  auto paired = [&](const Material& a, const Material& b, bool pair) {
    ContactParameters p = h ? paired_hertz_parameters(a.elastic, a.pair, b.elastic, b.pair, reference_radius, pair)
                            : paired_spring_parameters(a.pair, b.pair);
    p.allow_pulling = a.pair.allow_pulling;
    return p;
  };
  for (std::size_t a = 0; a < n; ++a) {
    const Material& ma = scene.materials[a];
    t.elastic.push_back(ma.elastic);
    for (std::size_t b = 0; b < n; ++b) t.pair[a * n + b] = paired(ma, scene.materials[b], true);
    for (std::size_t w = 0; w < nw; ++w) {
      const int named = scene.wall_material[w];
      ContactParameters p = named >= 0 ? paired(ma, scene.materials[static_cast<std::size_t>(named)], false) : ma.wall;
      if (h && named < 0) set_reference_stiffness(p, reference_radius, false);
      t.wall[a * nw + w] = p;
    }
  }
  // The envelope over the materials that balls have (balls: the scene's and a feed's): a stiff
  // wall material that no ball is made of must not shorten the step.
  std::vector<bool> present(n, !balls.holds(OptionalField::material) && n > 0);
  if (balls.holds(OptionalField::material))
    for (std::uint32_t m : balls.material) present[m] = true;
  std::vector<ContactParameters> pairs, walls;
  for (std::size_t a = 0; a < n; ++a) {
    if (!present[a]) continue;
    for (std::size_t b = 0; b < n; ++b)
      if (present[b]) pairs.push_back(t.pair[a * n + b]);
    for (std::size_t w = 0; w < nw; ++w) walls.push_back(t.wall[a * nw + w]);
  }
  c.particle_contact = stiffest_of(c.particle_contact, pairs);
  c.wall_contact = stiffest_of(c.wall_contact, walls);
  const ContactModel* model = find_material_pairs_model(c.contact_model.name, c.rolling_resistance);
  if (!model)  // a law registered from outside (register_contact_model) has no form with material pairs
    throw SceneError(scene.file + ": materials: found a scene with " + std::to_string(n) +
                     " ball materials or a wall material under contact_law " + std::string(c.contact_model.name) +
                     ", expected one of the built-in laws (materials per ball and per wall are built for them)");
  c.contact_model = *model;
}

}  // namespace pressdem
