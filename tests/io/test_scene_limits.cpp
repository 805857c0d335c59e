/// Scene limits (issue 25): every number finite and in its documented range, derived counts checked
/// after the derivation, resources checked before they are used, geometry that cannot be right
/// refused; each with the exact message. The scenes are configs/tiny_press.yaml with one change
/// (ctest runs the tests in the source folder).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "io/memory_estimate.hpp"
#include "io/scene.hpp"
#include "io/sweep.hpp"
#include "io/yaml_map.hpp"
#include "physics/simulation.hpp"

using namespace pressdem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// configs/tiny_press.yaml with `old` (which must occur once) replaced by `now`.
std::string tiny_press_with(const std::string& old, const std::string& now) {
  std::string text = read_text("configs/tiny_press.yaml");
  const std::size_t at = text.find(old);
  REQUIRE(at != std::string::npos);
  REQUIRE(text.find(old, at + 1) == std::string::npos);
  return text.replace(at, old.size(), now);
}

/// Line (1-based) of the first occurrence of `words` in `text`.
int line_of(const std::string& text, const std::string& words) {
  const std::size_t at = text.find(words);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "bad.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no SceneError thrown)";
}

}  // namespace

// ---- every number finite and in range ----

struct Case {
  const char* old;
  const char* now;
  const char* expected;  ///< after "bad.yaml:LINE: " (LINE: the line of `now`)
};

void check_cases(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const std::string text = tiny_press_with(c.old, c.now);
    const std::string expected = "bad.yaml:" + std::to_string(line_of(text, c.now)) + ": " + c.expected;
    INFO("change: " << c.now);
    const std::string message = error_of(text);
    CHECK(message.substr(0, expected.size()) == expected);
  }
}

TEST_CASE("inf, infinity, nan, .inf and 1e400 are refused in every section", "[unit][scene][limits]") {
  check_cases({
      {"friction: 0.1", "friction: inf", "material.friction: found 'inf', expected a finite number >= 0"},
      {"normal_stiffness: 2000", "normal_stiffness: 1e400",
       "material.normal_stiffness: found '1e400', expected a finite number > 0"},
      {"gravity: [0, -9.81, 0]", "gravity: [0, -inf, 0]", "gravity[1]: found '-inf', expected a finite number"},
      {"radius: 0.030, z_min", "radius: infinity, z_min", "walls[0].radius: found 'infinity', expected a finite number > 0"},
      {"angular_velocity: 4*pi      #", "angular_velocity: 1e400      #",
       "walls[2].angular_velocity: found '1e400', expected a finite number"},
      {"angular_velocity: pi\n", "angular_velocity: 1e308*pi\n",
       "walls[4].angular_velocity: found '1e308*pi', expected a finite number"},
      {"servo: {pressure: 4000}", "servo: {pressure: .inf}",
       "walls[4].servo.pressure: found '.inf', expected a finite number > 0"},
      {"radius: 0.0035", "radius: NaN", "particles[0].structured_fill.radius: found 'NaN', expected a finite number > 0"},
      {"z_range: [0.0, 0.120]", "z_range: [0.0, inf]",
       "particles[0].structured_fill.z_range[1]: found 'inf', expected a finite number"},
      {"  - structured_fill:\n", "  - ball: {position: [0, 1e400, 0.05], radius: 0.0035}\n  - structured_fill:\n",
       "particles[0].ball.position[1]: found '1e400', expected a finite number"},
      {"steps: 1400 ", "duration: nan ", "time.duration: found 'nan', expected a finite number >= 0"},
      {"steps: 1400 ", "steps: inf ", "time.steps: found 'inf', expected a finite number: an integer >= 0"},
      {"dt_fraction: 0.7", "dt_fraction: -.inf", "time.dt_fraction: found '-.inf', expected a finite number in (0, 1]"},
      {"bin_width: 0.020", "bin_width: .NaN", "measurements.bin_width: found '.NaN', expected a finite number > 0"},
      {"z_range: [0.0, 0.160]", "z_range: [-infinity, 0.160]",
       "measurements.z_range[0]: found '-infinity', expected a finite number"},
      {"window_steps: 300", "window_steps: 1e400",
       "measurements.window_steps: found '1e400', expected a finite number: an integer in [1, 1e+15]"},
      {"record_every: 50", "record_every: inf", "output.record_every: found 'inf', expected a finite number: an integer >= 0"},
  });
}

TEST_CASE("derived counts are checked after the derivation, naming the key written", "[unit][scene][limits]") {
  check_cases({
      // dt = 0.7 dt_crit = 3.2e-5 s: 1e15 s is 3e19 steps, above the cap of time.steps
      {"steps: 1400 ", "duration: 1e15 ",
       "time.duration: found '1e15', expected a run of at most 9e+15 steps, as time.steps (2.91"},
      // a revolution at 4 pi rad/s is 15400 steps: 1e-9 of it rounds to no step at all
      {"window_steps: 300", "window_revolutions: 1e-9",
       "measurements.window_revolutions: found '1e-9', expected a window of 1 to 1e+15 steps, as "
       "measurements.window_steps (one revolution at 12.5664 rad/s is 15447.8 steps of 3.23672e-05 s); this one is 0 "
       "steps"},
      {"window_steps: 300", "window_revolutions: 1e12",
       "measurements.window_revolutions: found '1e12', expected a window of 1 to 1e+15 steps"},
      {"bin_width: 0.020", "bin_width: 1e-9",
       "measurements.bin_width: found '1e-9', expected a bin width (m) that makes at most 10000 bins over [0, 0.16] m "
       "(at least 1.6e-05 m); this one makes 1.6e+08 bins"},
      {"pitch: 0.050\n", "pitch: 1e6\n",
       "particles[0].structured_fill.pitch: found '1e6', expected a pitch (m) of at most 1e+06 ball spacings (7070 m "
       "for radius 0.0035 m)"},
  });
}

/// Every numeric scalar of `root` with its dotted path (as messages name it) and how to reach it.
struct NumericKey {
  std::string path;
  std::vector<std::string> keys;  ///< map key, or "#k" for list item k
};

void collect_numbers(const YAML::Node& n, const std::string& path, std::vector<std::string>& keys,
                     std::vector<NumericKey>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (k == "sweep") continue;
      keys.push_back(k);
      collect_numbers(kv.second, path.empty() ? k : path + "." + k, keys, out);
      keys.pop_back();
    }
  } else if (n.IsSequence()) {
    for (std::size_t k = 0; k < n.size(); ++k) {
      keys.push_back("#" + std::to_string(k));
      collect_numbers(n[k], path + "[" + std::to_string(k) + "]", keys, out);
      keys.pop_back();
    }
  } else if (n.IsScalar()) {
    const std::string& v = n.Scalar();
    const bool numeric = !v.empty() && (std::isdigit(static_cast<unsigned char>(v[0])) || v.find("pi") != std::string::npos ||
                                        (v.size() > 1 && (v[0] == '-' || v[0] == '.') &&
                                         (std::isdigit(static_cast<unsigned char>(v[1])) || v[1] == '.')));
    if (numeric) out.push_back({path, keys});
  }
}

std::string with_inf_at(const std::string& text, const NumericKey& key) {
  YAML::Node root = YAML::Load(text);
  YAML::Node node;
  node.reset(root);
  for (const std::string& k : key.keys) {
    YAML::Node next;
    if (k[0] == '#') next.reset(node[std::stoul(k.substr(1))]);
    else next.reset(node[k]);
    node.reset(next);
  }
  node = "inf";
  YAML::Emitter e;
  e << root;
  return e.c_str();
}

TEST_CASE("every numeric key of the reference scenes refuses inf, naming that key", "[unit][scene][limits]") {
  // tiny_press and tiny_box hold every wall type and particle block; the extensions write out the
  // optional keys whose defaults the configs leave implicit.
  std::vector<std::string> scenes = {read_text("configs/tiny_press.yaml"), read_text("configs/tiny_box.yaml")};
  scenes.push_back(tiny_press_with("servo: {pressure: 4000}", "servo: {pressure: 4000, relaxation: 0.2, integral_time: "
                                                              "0.05, max_speed: 0.1}"));
  std::string& extended = scenes.back();
  for (const auto& [old, now] : std::vector<std::pair<std::string, std::string>>{
           {"friction: 0.1\n", "friction: 0.1\n  wall_normal_stiffness: 2000\n  wall_shear_stiffness: 2000\n  "
                               "wall_friction: 0.1\n"},
           {"    hand: left\n", "    hand: left\n    start_angle: 10\n"},
           {"thickness_angle: 90}", "thickness_angle: 90, root_radius: 0.015}"},
           {"      pitch: 0.050\n", "      pitch: 0.050\n      gap: 0.0001\n"},
           {"resort_every_steps: 500\n", "resort_every_steps: 500\nguards: {max_overlap_fraction: 0.5, "
                                         "max_energy_residual: 0.05}\n"},
           {"steps: 1400 ", "duration: 0.05 "},
           {"window_steps: 300", "window_revolutions: 1"},
           {"helicoid: {worm: worm, turns: 2}", "helicoid: {worm: worm, turns: 2}\n  summary_from: 0.01\n  summary_to: 1"},
       }) {
    const std::size_t at = extended.find(old);
    REQUIRE(at != std::string::npos);
    extended.replace(at, old.size(), now);
  }
  scenes.push_back(tiny_press_with("dt_fraction: 0.7", "dt: 1e-5"));
  std::size_t tried = 0;
  for (const std::string& scene : scenes) {
    REQUIRE_NOTHROW(parse_scene(scene, "reference.yaml"));
    std::vector<NumericKey> keys;
    std::vector<std::string> walk;
    collect_numbers(YAML::Load(scene), "", walk, keys);
    for (const NumericKey& key : keys) {
      INFO("key " << key.path);
      const std::string message = error_of(with_inf_at(scene, key));
      CHECK(message.find(": " + key.path + ": found 'inf', expected a finite number") != std::string::npos);
      ++tried;
    }
  }
  CHECK(tried >= 100);
}

// ---- geometry that cannot be right ----

TEST_CASE("walls that cannot fit the casing are refused", "[unit][scene][geometry]") {
  check_cases({
      {"tip_radius: 0.030", "tip_radius: 0.032",
       "walls[2].tip_radius: found '0.032', expected a tip radius (m) not above the radius of the casing 'casing' "
       "(0.03 m)"},
      {"radius: 0.015, z_min: 0.0, z_max: 0.160, angular_velocity", "radius: 0.030, z_min: 0.0, z_max: 0.160, "
                                                                    "angular_velocity",
       "walls[1].radius: found '0.030', expected a shaft radius (m) below the radius of the casing 'casing' (0.03 m)"},
      {"outer_radius: 0.030, facing: +z}", "outer_radius: 0.031, facing: +z}",
       "walls[3].outer_radius: found '0.031', expected an outer radius (m) not above the radius of the casing "
       "'casing' (0.03 m) around the cover"},
      {"    z: 0.120", "    z: 0.170",
       "walls[4].z: found '0.170', expected a cover position (m) within the axial range of a casing ([0, 0.16] m of "
       "'casing')"},
      // thread gap = 0.008 m x (1 - 90/360) = 0.006 m, below one 7 mm ball
      {"{length: 0.100, pitch: 0.050, thickness_angle: 90}", "{length: 0.100, pitch: 0.008, thickness_angle: 90}",
       "walls[2].sections[0].pitch: found '0.008', expected a pitch (m) whose thread gap (pitch minus the axial thread "
       "thickness: 0.006 m here) holds one ball of the largest radius (0.0035 m: a gap of at least 0.007 m)"},
  });
}

TEST_CASE("coincident balls are refused, naming both", "[unit][scene][geometry]") {
  const std::string text = tiny_press_with("  - structured_fill:\n",
                                           "  - ball: {position: [0, 0.022, 0.15], radius: 0.0035}\n"
                                           "  - ball: {position: [0, 0.022, 0.15], radius: 0.003}\n"
                                           "  - structured_fill:\n");
  const int line = line_of(text, "radius: 0.003}");
  CHECK(error_of(text) == "bad.yaml:" + std::to_string(line) +
                              ": particles[1]: found balls 0 and 1 both at [0, 0.022, 0.15] m (ball 0 from "
                              "particles[0]), expected distinct ball positions (coincident balls have no contact normal)");
  // the same two positions apart by a micrometre are a valid scene
  REQUIRE_NOTHROW(parse_scene(tiny_press_with("  - structured_fill:\n",
                                              "  - ball: {position: [0, 0.022, 0.15], radius: 0.0035}\n"
                                              "  - ball: {position: [0, 0.022, 0.150001], radius: 0.003}\n"
                                              "  - structured_fill:\n"),
                              "good.yaml"));
}

// ---- resources: a sweep expands in time linear in its values ----

TEST_CASE("a 1000-value sweep expands into 1000 cases with their values, fast", "[unit][scene][sweep]") {
  std::string values;
  for (int k = 0; k < 1000; ++k) values += (k ? ", " : "") + std::to_string(6 + k);
  const std::string text = read_text("configs/tiny_sweep.yaml");
  const std::string old = "values: [6.283185307179586, 12.566370614359172]";
  const std::size_t at = text.find(old);
  REQUIRE(at != std::string::npos);
  const std::string scene = std::string(text).replace(at, old.size(), "values: [" + values + "]");
  const auto start = std::chrono::steady_clock::now();
  const SweepPlan plan = expand_sweep(scene, "sweep1000.yaml");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  REQUIRE(plan.cases.size() == 1000);
  for (int k : {0, 1, 499, 998, 999}) {
    const SweepCase& c = plan.cases[k];
    INFO("case " << k);
    CHECK(c.index == k);
    CHECK(c.value == std::to_string(6 + k));
    CHECK(c.folder == "results/tiny_sweep/case_" + std::to_string(k));
    CHECK(c.scene_text.find("name: tiny_sweep_case" + std::to_string(k) + "\n") != std::string::npos);
    CHECK(c.scene_text.find("angular_velocity: " + std::to_string(6 + k) + "\n") != std::string::npos);
    CHECK(c.scene_text.find("sweep:") == std::string::npos);
  }
  // The case texts do not grow with the number of values (no case holds the value list).
  CHECK(plan.cases[999].scene_text.size() < plan.cases[0].scene_text.size() + 20);
  // Copying the whole tree per case took 90 to 130 s here; one copy takes 0.2 s of CPU. The bound
  // is a hundred times that and catches only a quadratic expansion, not a slow machine.
  CHECK(seconds < 30.0);
}

// ---- resources: memory and scene files checked before they are used ----

TEST_CASE("the memory check names the key, what is needed and what the machine has", "[unit][scene][memory]") {
  const double GiB = 1024.0 * 1024.0 * 1024.0;
  const std::string where = "bad.yaml:12: particles[0].lattice.counts";
  CHECK_NOTHROW(require_memory(2 * GiB, 1e6, 2 * GiB, where, "x"));
  try {
    require_memory(3 * GiB, 1e6, 2 * GiB, where, "a list of 3 items (1e+06 balls)");
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(std::string(e.what()) == "bad.yaml:12: particles[0].lattice.counts: found a list of 3 items (1e+06 balls), "
                                   "expected a scene that fits in memory: it needs 3 GiB, this machine has 2 GiB");
  }
  try {
    require_memory(1.0, 5e9, 1e18, where, "a list of 3 items (5e+09 balls)");
    FAIL("no SceneError");
  } catch (const SceneError& e) {
    CHECK(std::string(e.what()) == "bad.yaml:12: particles[0].lattice.counts: found a list of 3 items (5e+09 balls), "
                                   "expected at most 4294967295 balls in all (ball ids are 32-bit)");
  }
  CHECK(machine_memory_bytes() > 0.0);
}

TEST_CASE("a block asking for more balls than memory holds is refused before it allocates", "[unit][scene][memory]") {
  // 879 bytes per ball with tiny_press's 5 walls (4e9 balls: 3.27e3 GiB), 883 with tiny_box's 6 (1e12: 8.22e5 GiB)
  CHECK(scene_bytes_per_ball(5) == 879.0);
  const std::string lattice = tiny_press_with(
      "  - structured_fill:\n",
      "  - lattice: {origin: [0, 0.02, 0.2], counts: [1000, 1000, 4000], spacing: 0.01, radius: 0.0035}\n"
      "  - structured_fill:\n");
  const std::string huge_fill = tiny_press_with("z_range: [0.0, 0.120]", "z_range: [0.0, 1e6]");
  std::string box = read_text("configs/tiny_box.yaml");
  const std::string random_1e12 = box.replace(box.find("count: 120"), 10, "count: 1e12");
  struct Need {
    std::string text, expected;
  };
  for (const Need& n : {Need{lattice, "particles[0].lattice.counts: found a list of 3 items (4e+09 balls), expected a "
                                      "scene that fits in memory: it needs 3.27e+03 GiB, this machine has "},
                        Need{huge_fill, "particles[0].structured_fill.radius: found '0.0035' in the region (8.74e+09 "
                                        "balls), expected a scene that fits in memory: it needs 7.16e+03 GiB, this "
                                        "machine has "},
                        Need{random_1e12, "particles[1].random_fill.count: found '1e12', expected a scene that fits in "
                                          "memory: it needs 8.22e+05 GiB, this machine has "}}) {
    const std::string message = error_of(n.text);
    INFO(message);
    CHECK(message.find(n.expected) != std::string::npos);
    CHECK(message.substr(message.size() - 4) == " GiB");
  }
}

TEST_CASE("a random fill count beyond the densest packing of its region is refused", "[unit][scene][memory]") {
  std::string box = read_text("configs/tiny_box.yaml");
  box.replace(box.find("count: 120"), 10, "count: 5000");
  CHECK(error_of(box) == "bad.yaml:" + std::to_string(line_of(box, "count: 5000")) +
                             ": particles[1].random_fill.count: found '5000', expected at most 707 balls of radius 0.003 "
                             "m, what the region can hold at the densest packing (0.741 of its volume 0.000108 m^3)");
}

TEST_CASE("check's memory estimate is the one the reader uses", "[unit][scene][memory]") {
  const Scene s = parse_scene(read_text("configs/tiny_press.yaml"), "tiny_press.yaml");
  const MemoryEstimate m = estimate_memory(s);
  CHECK(m.balls == static_cast<double>(s.particles.size()));
  CHECK(m.bytes_per_ball == scene_bytes_per_ball(s.walls.size()));
  CHECK(m.total() == m.balls * m.bytes_per_ball + m.measurement_bytes);
  CHECK(m.measurement_bytes > 0.0);  // 8 axial bins, 12 helicoid sectors
}

TEST_CASE("scene files that are not regular or too big are refused before reading", "[unit][scene][files]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pressdem_scene_files_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto error_reading = [](const std::string& path) {
    try {
      read_scene_text(path);
    } catch (const SceneError& e) {
      return std::string(e.what());
    }
    return std::string("(no SceneError thrown)");
  };
  CHECK(error_reading("/dev/zero") == "/dev/zero: is a character device, expected a regular YAML scene file");
  const std::string fifo = (dir / "fifo.yaml").string();
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(error_reading(fifo) == fifo + ": is a FIFO, expected a regular YAML scene file");
  CHECK(error_reading(dir.string()) == dir.string() + ": is a folder, expected a YAML scene file");
  CHECK(error_reading((dir / "none.yaml").string()) == (dir / "none.yaml").string() + ": no such scene file");
  // A valid scene padded with a comment to exactly 1 MiB is read; one byte more is refused.
  const std::string scene = read_text("configs/tiny_press.yaml");
  const std::string padded = scene + "#" + std::string(kMaxSceneFileBytes - scene.size() - 2, 'x') + "\n";
  REQUIRE(padded.size() == kMaxSceneFileBytes);
  const std::string path = (dir / "big.yaml").string();
  std::ofstream(path, std::ios::binary) << padded;
  CHECK(read_scene_text(path).size() == kMaxSceneFileBytes);
  std::ofstream(path, std::ios::binary) << padded << "\n";
  CHECK(error_reading(path) == path + ": is 1048577 bytes, expected a scene file of at most 1048576 bytes (1 MiB)");
  fs::remove_all(dir);
}

TEST_CASE("the memory estimate bounds what a running scene holds", "[unit][scene][memory]") {
  // The estimate is made before anything is allocated; Simulation::memory_bytes() counts the arrays
  // of the running scene (capacities) after a few steps. The estimate must not be below it by more
  // than the pair histories the formula leaves out (a quarter), nor far above it (a factor 3).
  const Scene s = parse_scene(read_text("configs/tiny_press.yaml"), "tiny_press.yaml");
  Simulation sim(s.config, s.particles, s.walls);
  for (int k = 0; k < 20; ++k) sim.step();
  const double held = static_cast<double>(sim.memory_bytes());
  const double estimate = estimate_memory(s).total();
  INFO("estimate " << estimate << " bytes, held " << held << " bytes");
  CHECK(estimate > 0.75 * held);
  CHECK(estimate < 3.0 * held);
}
