/// Bad scene files are refused with a message naming file, line, key, what was found and what was
/// expected (ARCHITECTURE.md §9), and the CLI exits with status 2 without creating a results folder.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <numbers>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/memory_estimate.hpp"
#include "io/scene.hpp"
#include "io/yaml_map.hpp"
#include "physics/contact_model_registry.hpp"

using namespace pressdem;

namespace {

/// A valid one-ball scene; the line numbers below are quoted by the tests.
const std::string kGoodScene =
    "name: ball_drop\n"                                  // 1
    "material:\n"                                        // 2
    "  density: 500\n"                                   // 3
    "  normal_stiffness: 2000\n"                         // 4
    "  shear_stiffness: 2000\n"                          // 5
    "  friction: 0.1\n"                                  // 6
    "damping:\n"                                         // 7
    "  model: local\n"                                   // 8
    "  coefficient: 0.14\n"                              // 9
    "gravity: [0, 0, -9.81]\n"                           // 10
    "particles:\n"                                       // 11
    "  - ball:\n"                                        // 12
    "      position: [0, 0, 0.01]\n"                     // 13
    "      radius: 0.0035\n"                             // 14
    "walls:\n"                                           // 15
    "  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}\n"  // 16
    "time:\n"                                            // 17
    "  dt: 1.0e-5\n"                                     // 18
    "  steps: 10\n";                                     // 19

/// kGoodScene with line `line` (1-based) replaced by `text` ("" deletes it).
std::string with_line(int line, const std::string& text) {
  std::string out;
  std::size_t start = 0;
  for (int k = 1; start < kGoodScene.size(); ++k) {
    const std::size_t end = kGoodScene.find('\n', start);
    const std::string original = kGoodScene.substr(start, end - start);
    if (k != line) out += original + "\n";
    else if (!text.empty()) out += text + "\n";
    start = end + 1;
  }
  return out;
}

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "bad.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no SceneError thrown)";
}

struct BadScene {
  const char* what;
  std::string text;
  std::vector<std::string> substrings;
};

std::vector<BadScene> bad_scenes() {
  return {
      {"unknown key with a did-you-mean suggestion", with_line(6, "  frction: 0.1"),
       {"bad.yaml:6: material.frction: unknown key (did you mean 'friction'?)"}},
      {"unknown top-level key", with_line(10, "gravty: [0, 0, -9.81]"),
       {"bad.yaml:10: gravty: unknown key (did you mean 'gravity'?)"}},
      {"negative stiffness", with_line(4, "  normal_stiffness: -2000"),
       {"bad.yaml:4: material.normal_stiffness: found '-2000', expected a number > 0"}},
      {"missing density", with_line(3, ""),
       {"bad.yaml:", "material.density: found nothing (the key is required), expected a number > 0"}},
      {"wrong type: text for a number", with_line(14, "      radius: big"),
       {"bad.yaml:14: particles[0].ball.radius: found 'big', expected a number > 0"}},
      {"wrong type: scalar for a vector", with_line(10, "gravity: 9.81"),
       {"bad.yaml:10: gravity: found '9.81', expected a list of 3 numbers [x, y, z]"}},
      {"wrong choice with a suggestion", with_line(8, "  model: locall"),
       {"bad.yaml:8: damping.model: found 'locall', expected one of local, viscous, none (did you mean 'local'?)"}},
      {"negative rolling friction",
       with_line(6, "  friction: 0.1\n  rolling_resistance: constant_torque\n  rolling_friction: -0.1"),
       {"bad.yaml:8: material.rolling_friction: found '-0.1', expected a number >= 0"}},
      {"unknown rolling resistance model", with_line(6, "  friction: 0.1\n  rolling_resistance: constant"),
       {"bad.yaml:7: material.rolling_resistance: found 'constant', expected one of none, constant_torque, epsd"}},
      {"rolling damping with the constant torque",
       with_line(6, "  friction: 0.1\n  rolling_resistance: constant_torque\n  rolling_friction: 0.05\n  rolling_damping: 0.3"),
       {"bad.yaml:9: material.rolling_damping: found '0.3', expected no rolling damping with rolling_resistance "
        "constant_torque (only epsd has one)"}},
      {"negative rolling damping",
       with_line(6, "  friction: 0.1\n  rolling_resistance: epsd\n  rolling_friction: 0.05\n  rolling_damping: -0.3"),
       {"bad.yaml:9: material.rolling_damping: found '-0.3', expected a number >= 0"}},
      {"epsd without a rolling friction", with_line(6, "  friction: 0.1\n  rolling_resistance: epsd"),
       {"bad.yaml:", "material.rolling_friction: found nothing (the key is required), expected a number >= 0"}},
      {"rolling friction without a rolling resistance model", with_line(6, "  friction: 0.1\n  rolling_friction: 0.05"),
       {"bad.yaml:7: material.rolling_friction: found '0.05', expected no rolling friction with rolling_resistance "
        "none (the default)"}},
      {"hysteretic law without an unloading stiffness", with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear"),
       {"bad.yaml:", "material.unloading_stiffness: found nothing (the key is required), expected a number > 0"}},
      {"unloading stiffness not above the loading one",
       with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear\n  unloading_stiffness: 2000"),
       {"bad.yaml:8: material.unloading_stiffness: found '2000', expected a stiffness above "
        "material.normal_stiffness = 2000 N/m (the unloading branch is the stiffer one)"}},
      {"wall unloading stiffness below the wall's loading one",
       with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear\n  unloading_stiffness: 8000\n"
                    "  wall_normal_stiffness: 9000\n  wall_unloading_stiffness: 8500"),
       {"bad.yaml:10: material.wall_unloading_stiffness: found '8500', expected a stiffness above "
        "material.wall_normal_stiffness = 9000 N/m (the unloading branch is the stiffer one)"}},
      {"wall unloading stiffness by default below the wall's loading one",
       with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear\n  unloading_stiffness: 8000\n"
                    "  wall_normal_stiffness: 9000"),
       {"bad.yaml:", "material.wall_unloading_stiffness: found nothing, so material.unloading_stiffness = 8000, "
        "expected a stiffness above material.wall_normal_stiffness = 9000 N/m (the unloading branch is the stiffer one)"}},
      {"plastic overlap limit above 1",
       with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear\n  unloading_stiffness: 8000\n"
                    "  plastic_overlap_limit: 1.5"),
       {"bad.yaml:9: material.plastic_overlap_limit: found '1.5', expected a number in (0, 1]"}},
      {"plastic overlap limit with another law", with_line(6, "  friction: 0.1\n  plastic_overlap_limit: 0.05"),
       {"bad.yaml:7: material.plastic_overlap_limit: found '0.05', expected no plastic overlap limit with contact_law "
        "linear (only hysteretic_linear has one)"}},
      {"unloading stiffness with another law", with_line(6, "  friction: 0.1\n  unloading_stiffness: 8000"),
       {"bad.yaml:7: material.unloading_stiffness: found '8000', expected no unloading stiffness with contact_law "
        "linear (only hysteretic_linear has one)"}},
      // dt_crit of a 7 mm, 500 kg/m^3 ball on a wall, kn = ks = 2000 N/m: 2 / sqrt(3.5 ks / m) = 2.265e-4 s
      {"dt above the critical step", with_line(18, "  dt: 1.0e-3"),
       {"bad.yaml:18: time.dt: found '1.0e-3', expected a time step <= dt_crit = 6.539", "force_dt"}},
  };
}

}  // namespace

TEST_CASE("the reference scene parses", "[unit][scene]") {
  const Scene s = parse_scene(kGoodScene, "good.yaml");
  REQUIRE(s.particles.size() == 1);
  REQUIRE(s.walls.size() == 1);
  REQUIRE(s.steps == 10);
  REQUIRE(s.config.dt == 1e-5);
  REQUIRE(s.dt_critical == Approx(2.2653e-4 / std::sqrt(12.0)).epsilon(1e-4));  // 2 / sqrt(3.5 ks / m) / sqrt(12)
}

TEST_CASE("rolling resistance keys: the model and mu_r for balls and walls", "[unit][scene]") {
  const Scene none = parse_scene(kGoodScene, "good.yaml");
  CHECK(none.config.contact_model.pair_region == linear_contact_model().pair_region);
  const Scene s = parse_scene(with_line(6, "  friction: 0.1\n  rolling_resistance: constant_torque\n"
                                           "  rolling_friction: 0.05\n  wall_rolling_friction: 0.02"),
                              "good.yaml");
  CHECK(s.config.contact_model.name == "linear");
  CHECK(s.config.contact_model.pair_region == find_contact_model("linear", RollingResistance::constant_torque)->pair_region);
  CHECK(s.config.contact_model.pair_region != linear_contact_model().pair_region);
  CHECK(s.config.particle_contact.rolling_friction == 0.05);
  CHECK(s.config.wall_contact.rolling_friction == 0.02);
}

TEST_CASE("epsd rolling resistance keys: mu_r and eta_r for balls and walls", "[unit][scene]") {
  const Scene s = parse_scene(with_line(6, "  friction: 0.1\n  rolling_resistance: epsd\n  rolling_friction: 0.05"),
                              "good.yaml");
  CHECK(s.config.contact_model.name == "linear");
  CHECK(s.config.contact_model.pair_region == find_contact_model("linear", RollingResistance::epsd)->pair_region);
  CHECK(s.config.contact_model.extra_history == 3);
  CHECK(s.config.particle_contact.rolling_friction == 0.05);
  CHECK(s.config.particle_contact.rolling_damping == 0.3);  // Ai et al. (2011)
  CHECK(s.config.wall_contact.rolling_damping == 0.3);
  const Scene w = parse_scene(with_line(6, "  friction: 0.1\n  rolling_resistance: epsd\n  rolling_friction: 0.05\n"
                                           "  rolling_damping: 0.5\n  wall_rolling_damping: 0.1"),
                              "good.yaml");
  CHECK(w.config.particle_contact.rolling_damping == 0.5);
  CHECK(w.config.wall_contact.rolling_damping == 0.1);
}

TEST_CASE("hysteretic law keys: k2 for balls and walls, dt_crit from k2", "[unit][scene]") {
  const Scene s = parse_scene(with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear\n  unloading_stiffness: 8000"),
                              "good.yaml");
  CHECK(s.config.contact_model.name == "hysteretic_linear");
  CHECK(s.config.contact_model.extra_history == 1);
  CHECK(s.config.particle_contact.kn == 2000.0);
  CHECK(s.config.particle_contact.unloading_stiffness == 8000.0);
  CHECK(s.config.wall_contact.unloading_stiffness == 8000.0);  // wall_unloading_stiffness defaults to it
  // A ball on a wall, kn = 8000 N/m: the normal mode 2 / sqrt(k2 / m) is the stiffest, over sqrt(12).
  const double mass = 500.0 * 4.0 / 3.0 * std::numbers::pi * 0.0035 * 0.0035 * 0.0035;
  CHECK(s.dt_critical == Approx(2.0 / std::sqrt(8000.0 / mass) / std::sqrt(12.0)).epsilon(1e-12));
  const Scene w = parse_scene(with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear\n  unloading_stiffness: 8000\n"
                                           "  wall_normal_stiffness: 3000\n  wall_unloading_stiffness: 12000"),
                              "good.yaml");
  CHECK(w.config.wall_contact.kn == 3000.0);
  CHECK(w.config.wall_contact.unloading_stiffness == 12000.0);
  CHECK(s.config.particle_contact.plastic_overlap_limit == 0.0);  // k2 constant unless given
  const Scene grown = parse_scene(with_line(6, "  friction: 0.1\n  contact_law: hysteretic_linear\n  unloading_stiffness: 8000\n"
                                               "  plastic_overlap_limit: 0.05"),
                                  "good.yaml");
  CHECK(grown.config.particle_contact.plastic_overlap_limit == 0.05);
  CHECK(grown.config.wall_contact.plastic_overlap_limit == 0.05);  // wall_plastic_overlap_limit defaults to it
  CHECK(grown.dt_critical == s.dt_critical);                        // from k2^, the cap
  // The memory estimate adds the extra history: the wall slots' field and a double on ~7 list entries.
  CHECK(estimate_memory(s).bytes_per_ball ==
        estimate_memory(parse_scene(kGoodScene, "good.yaml")).bytes_per_ball + sizeof(WallExtraHistory) + 7.0 * 8.0);
  CHECK(w.dt_critical == Approx(2.0 / std::sqrt(12000.0 / mass) / std::sqrt(12.0)).epsilon(1e-12));
  // A servo's gain reads the stiffer branch, k2 (configs/tiny_press.yaml with the law; ctest runs in the root).
  std::ifstream in("configs/tiny_press.yaml");
  std::string press((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = press.find("  friction: 0.1\n");
  REQUIRE(at != std::string::npos);
  press.insert(at, "  contact_law: hysteretic_linear\n  unloading_stiffness: 8000\n");
  const Scene servo = parse_scene(press, "configs/tiny_press.yaml");
  REQUIRE(servo.servos.size() == 1);
  CHECK(servo.servos[0].stiffness == 8000.0);
}

TEST_CASE("bad scenes throw SceneError naming file, line and key", "[unit][scene]") {
  for (const BadScene& b : bad_scenes()) {
    INFO(b.what);
    const std::string message = error_of(b.text);
    INFO("message: " << message);
    for (const std::string& s : b.substrings) CHECK(message.find(s) != std::string::npos);
  }
}

TEST_CASE("pressdem run on a bad scene exits 2 and writes no results", "[unit][scene][cli]") {
  namespace fs = std::filesystem;
  const fs::path work = fs::temp_directory_path() / ("pressdem_bad_scene_" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  auto run_cli = [&](const std::string& command, const std::string& text) {
    {
      std::ofstream out(work / "scene.yaml");
      out << text;
    }
    const std::string line = "cd '" + work.string() + "' && '" + PRESSDEM_BINARY + "' " + command +
                             " scene.yaml > out.txt 2> err.txt";
    const int status = std::system(line.c_str());
    REQUIRE(WIFEXITED(status));
    return WEXITSTATUS(status);
  };
  // positive control: the good scene passes `check`
  REQUIRE(run_cli("check", kGoodScene) == 0);
  for (const BadScene& b : bad_scenes()) {
    INFO(b.what);
    CHECK(run_cli("run", b.text) == 2);
    std::ifstream err(work / "err.txt");
    const std::string stderr_text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    std::string expected = b.substrings.front();
    expected.replace(expected.find("bad.yaml"), 8, "scene.yaml");
    INFO("stderr: " << stderr_text);
    CHECK(stderr_text.find(expected) != std::string::npos);
    CHECK_FALSE(fs::exists(work / "results"));
  }
  fs::remove_all(work);
}

namespace {

const std::string kNameRule =
    "expected a name, not a path: 1 to 128 bytes, no '/', '\\' or control character, not starting with '.'";
const std::string kDirectoryRule =
    "expected a relative folder below the working folder: not empty, not starting with '/', no '..' component, "
    "no control character (run --output FOLDER may name any folder)";

/// kGoodScene with an output block whose directory line (line 21) is `value` as written in YAML.
std::string with_directory(const std::string& value) { return kGoodScene + "output:\n  directory: " + value + "\n"; }

}  // namespace

TEST_CASE("a scene name that is a path or not a plain name is refused", "[unit][scene]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"name: ../x", "'../x'"},
      {"name: ../../etc", "'../../etc'"},
      {"name: /tmp", "'/tmp'"},
      {"name: a/b", "'a/b'"},
      {"name: 'a\\b'", "'a\\b'"},
      {"name: '..'", "'..'"},
      {"name: '.'", "'.'"},
      {"name: .hidden", "'.hidden'"},
      {"name: ''", "''"},
      {"name: \"a\\tb\"", "'a\\x09b'"},
      {"name: \"a\\x7fb\"", "'a\\x7fb'"},
      {"name: " + std::string(129, 'x'), "'" + std::string(129, 'x') + "'"},
  };
  for (const auto& [line, found] : cases) {
    INFO(line);
    CHECK(error_of(with_line(1, line)) == "bad.yaml:1: name: found " + found + ", " + kNameRule);
  }
  // The default name (the file name without .yaml) follows the same rule.
  std::string message;
  try {
    parse_scene(with_line(1, ""), "configs/.hidden.yaml");
  } catch (const SceneError& e) {
    message = e.what();
  }
  CHECK(message == "configs/.hidden.yaml:1: name: found '.hidden' (the scene file's name without .yaml), " + kNameRule);
}

TEST_CASE("plain names are accepted whatever characters they hold", "[unit][scene]") {
  for (const std::string& name : {std::string(128, 'x'), std::string("rapsöl-üß \"q\" 'a' $(x) `y`; z, w"),
                                  std::string("a..b"), std::string("x.")}) {
    INFO(name);
    YAML::Emitter e;
    e << YAML::DoubleQuoted << name;
    const Scene s = parse_scene(with_line(1, "name: " + std::string(e.c_str())), "good.yaml");
    CHECK(s.name == name);
    CHECK(s.output.directory == "results/" + name);
  }
}

TEST_CASE("an output.directory outside the working folder is refused", "[unit][scene]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/tmp/x", "'/tmp/x'"},
      {"/", "'/'"},
      {"..", "'..'"},
      {"../x", "'../x'"},
      {"results/../../x", "'results/../../x'"},
      {"results/..", "'results/..'"},
      {"''", "''"},
      {"\"results/a\\nb\"", "'results/a\\x0ab'"},
  };
  for (const auto& [value, found] : cases) {
    INFO(value);
    CHECK(error_of(with_directory(value)) == "bad.yaml:21: output.directory: found " + found + ", " + kDirectoryRule);
  }
  for (const char* ok : {"results/x", "./results/x", "out", "a/..b/c", "results/q'$(touch x)';y"}) {
    INFO(ok);
    YAML::Emitter e;
    e << YAML::DoubleQuoted << ok;
    CHECK(parse_scene(with_directory(e.c_str()), "good.yaml").output.directory == std::string(ok));
  }
}
