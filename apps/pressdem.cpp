/// pressdem command line: run, check, sweep and plot a scene. Thin: parsing arguments only.
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <omp.h>

#include "io/child_process.hpp"
#include "io/folder_lock.hpp"
#include "io/memory_estimate.hpp"
#include "io/run_driver.hpp"
#include "io/scene.hpp"
#include "io/sweep.hpp"
#include "io/yaml_map.hpp"
#include "physics/hertz_mindlin_law.hpp"
#include "physics/size_distribution.hpp"
#include "physics/skin_rule.hpp"

#ifndef PRESSDEM_SOURCE_DIR
#define PRESSDEM_SOURCE_DIR "."
#endif

namespace {

constexpr int kExitInvalid = 2;

void usage() {
  std::fprintf(stderr,
               "usage: pressdem run SCENE.yaml [--quiet] [--restart CHECKPOINT] [--case K] [--output FOLDER]\n"
               "       pressdem check SCENE.yaml [--case K]\n"
               "       pressdem sweep SCENE.yaml\n"
               "       pressdem plot RESULTS_FOLDER\n"
               "Threads: OMP_NUM_THREADS (default: all cores). Exit status: 0 done, 2 invalid scene or usage,\n"
               "or the results folder in use by another run (FOLDER/run.lock), 3 stopped by a stability guard,\n"
               "1 other failure, 128+N stopped by signal N (checkpoint written).\n");
}

/// The continuous press's feed and outlets, as `pressdem check` reads them.
void print_flow_settings(const pressdem::FlowSettings& f) {
  if (f.feed) {
    const pressdem::FeedSettings& feed = *f.feed;
    const double m = pressdem::ball_mass(feed.radius, feed.density);
    if (feed.mass_rate > 0.0)
      std::printf("  feed               starve-fed %.4g kg/h (%.4g balls/s of radius %.4g m)\n", feed.mass_rate * 3600.0,
                  feed.mass_rate / m, feed.radius);
    else
      std::printf("  feed               flood-fed to %.3g of the region's free volume %.4g m^3 (%.0f balls of radius %.4g m)\n",
                  feed.solid_fraction, feed.free_volume,
                  feed.solid_fraction * feed.free_volume / (4.0 / 3.0 * std::numbers::pi * std::pow(feed.radius, 3)), feed.radius);
  }
  for (const pressdem::Outlet& o : f.outlets)
    std::printf("  outlet             %s: %s\n", o.name.c_str(),
                o.cover_wall >= 0 ? "the gap between the shaft and the cover's inner edge" : "a plane across the axis");
  std::printf("  flow events        every %llu steps; domain r <= %.4g m, z in [%.4g, %.4g] m\n",
              static_cast<unsigned long long>(f.every_steps), f.domain.radius, f.domain.z_min, f.domain.z_max);
}

void print_derived(const pressdem::Scene& s) {
  double mass = 0.0, min_mass = 1e300;
  for (double m : s.particles.mass) {
    mass += m;
    min_mass = std::min(min_mass, m);
  }
  double min_radius = INFINITY, mean_radius = 0.0;
  for (double r : s.particles.radius) {
    min_radius = std::min(min_radius, r);
    mean_radius += r / static_cast<double>(s.particles.size());
  }
  if (s.particles.size() == 0 && s.flow && s.flow->feed) {  // a press that starts empty: the fed balls
    min_mass = pressdem::ball_mass(s.flow->feed->radius, s.flow->feed->density);
    min_radius = mean_radius = s.flow->feed->radius;
  }
  const double contact_time = std::numbers::pi * std::sqrt(0.5 * min_mass / s.config.particle_contact.kn);
  const double skin = pressdem::chosen_skin(s.config.skin, min_radius);
  const pressdem::MemoryEstimate memory = pressdem::estimate_memory(s);  // the estimate the reader checks
  std::printf("scene %s (%s)\n", s.name.c_str(), s.file.c_str());
  std::printf("  particles          %zu\n", s.particles.size());
  std::vector<double> diameters(s.particles.radius.begin(), s.particles.radius.end());
  for (double& d : diameters) d *= 2.0;
  const pressdem::SizeMoments sizes = pressdem::size_moments(diameters);
  std::printf("  diameters          %zu balls: mean %.6g m, std %.6g m, min %.6g m, max %.6g m, Sauter mean d32 %.6g m\n",
              sizes.count, sizes.mean, sizes.std, sizes.min, sizes.max, sizes.sauter);
  std::printf("  total mass         %.6g kg\n", mass);
  std::printf("  walls              %zu\n", s.walls.size());
  if (s.config.materials.used()) {  // per material: its balls; per wall: its material
    std::vector<std::size_t> balls(s.materials.size(), 0);
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      ++balls[s.particles.holds(pressdem::OptionalField::material) ? s.particles.material[i] : 0];
    std::printf("  materials         ");
    for (std::size_t m = 0; m < s.materials.size(); ++m)
      std::printf(" %s (%zu %s)%s", s.materials[m].name.c_str(), balls[m], balls[m] == 1 ? "ball" : "balls",
                  m + 1 < s.materials.size() ? "," : "\n");
    for (std::size_t w = 0; w < s.walls.size(); ++w)
      if (s.wall_material[w] >= 0)
        std::printf("  wall material      %s: %s\n", s.walls[w].name.c_str(),
                    s.materials[static_cast<std::size_t>(s.wall_material[w])].name.c_str());
  }
  for (const pressdem::ServoSettings& servo : s.servos) {
    std::printf("  servo              %s holds %.6g Pa ", s.walls[servo.wall].name.c_str(), servo.target_pressure);
    if (servo.start_time > 0.0)
      std::printf("from t = %.6g s (static before)\n", servo.start_time);
    else
      std::printf("from the start\n");
  }
  std::printf("  dt_crit            %.6g s\n", s.dt_critical);
  if (s.config.contact_model.name == pressdem::HertzMindlinLaw::kName)
    std::printf("  (hertz_mindlin: dt_crit is the Rayleigh step of the smallest ball)\n");
  else
    std::printf("  one contact limit  %.6g s (dt_crit is this / sqrt(partners per ball))\n", s.dt_single_contact);
  std::printf("  dt                 %.6g s (%.3g dt_crit)\n", s.config.dt, s.config.dt / s.dt_critical);
  std::printf("  steps per contact  %.1f (ball-ball contact time %.4g s%s)\n", contact_time / s.config.dt, contact_time,
              s.config.contact_model.name == pressdem::HertzMindlinLaw::kName ? " at the stiffness of a 1 % overlap" : "");
  std::printf("  skin               %.6g m%s\n", skin, s.config.skin > 0.0 ? "" : " (chosen: a fifth of the smallest diameter)");
  std::printf("  list entries       %.3g per ball when packed (solid fraction %.2f, mean radius %.4g m)\n",
              pressdem::expected_list_entries_per_ball(mean_radius, skin, pressdem::kPackedSolidFraction),
              pressdem::kPackedSolidFraction, mean_radius);
  std::printf("  steps to run       %llu (%.6g s simulated)\n", static_cast<unsigned long long>(s.steps),
              static_cast<double>(s.steps) * s.config.dt);
  std::printf("  estimated memory   %.3g MiB (%.0f bytes per ball)\n", memory.total() / (1 << 20), memory.bytes_per_ball);
  std::printf("  machine memory     %.3g GiB available\n", pressdem::machine_memory_bytes() / (1 << 30));
  for (const std::string& line : s.fill_reports) std::printf("  fill               %s\n", line.c_str());
  if (s.flow) print_flow_settings(*s.flow);
}

std::string self_executable(const char* argv0) {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) return std::string(buf, static_cast<std::size_t>(n));
  return argv0;
}

/// A command line that is not one of usage()'s forms; what() is the message.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  const char* name;
  const char* value;     ///< what its value is (usage form), nullptr for a flag
  const char* expected;  ///< what its value must be (messages)
};

const std::map<std::string, std::vector<OptionSpec>>& command_options() {
  static const std::map<std::string, std::vector<OptionSpec>> options = {
      {"run",
       {{"--quiet", nullptr, ""},
        {"--restart", "CHECKPOINT", "a checkpoint file"},
        {"--case", "K", "a case index (a whole number >= 0)"},
        {"--output", "FOLDER", "a results folder"}}},
      {"check", {{"--case", "K", "a case index (a whole number >= 0)"}}},
      {"sweep", {}},
      {"plot", {}}};
  return options;
}

std::string list_options(const std::vector<OptionSpec>& specs) {
  if (specs.empty()) return "no options";
  std::string out;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    out += k == 0 ? "" : k + 1 == specs.size() ? " or " : ", ";
    out += std::string(specs[k].name) + (specs[k].value ? std::string(" ") + specs[k].value : "");
  }
  return out;
}

/// COMMAND PATH [OPTION [VALUE]]...: each option of the command at most once, each value present.
struct CommandLine {
  std::string command, path;
  std::map<std::string, std::string> options;  ///< option name -> value ("" for a flag)
};

CommandLine parse_command_line(int argc, char** argv) {
  if (argc < 2) throw UsageError("missing the command, expected run, check, sweep or plot");
  CommandLine line;
  line.command = argv[1];
  const auto known = command_options().find(line.command);
  if (known == command_options().end())
    throw UsageError("unknown command '" + line.command + "', expected run, check, sweep or plot");
  const std::string what = line.command == "plot" ? "results folder" : "scene file";
  if (argc < 3) throw UsageError(line.command + ": missing the " + what);
  line.path = argv[2];
  if (line.path.rfind("--", 0) == 0)
    throw UsageError(line.command + ": found the option '" + line.path + "' where the " + what + " goes, expected " +
                     "pressdem " + line.command + " " + (line.command == "plot" ? "FOLDER" : "SCENE.yaml") +
                     " [options]");
  const std::vector<OptionSpec>& specs = known->second;
  for (int k = 3; k < argc; ++k) {
    const std::string a = argv[k];
    const auto spec = std::find_if(specs.begin(), specs.end(), [&](const OptionSpec& o) { return a == o.name; });
    if (spec == specs.end()) {
      if (a.rfind("-", 0) == 0)
        throw UsageError(line.command + ": unknown option '" + a + "', expected " + list_options(specs));
      throw UsageError(line.command + ": unexpected argument '" + a + "' after the " + what + ", expected " +
                       list_options(specs));
    }
    std::string value;
    if (spec->value) {
      if (k + 1 >= argc) throw UsageError(a + ": missing its value, expected " + spec->expected);
      value = argv[k + 1];
      if (value.rfind("--", 0) == 0)
        throw UsageError(a + ": missing its value (found the option '" + value + "'), expected " + spec->expected);
      if (value.empty()) throw UsageError(a + ": found '', expected " + spec->expected);
      ++k;
    }
    if (const auto given = line.options.find(a); given != line.options.end())
      throw UsageError(a + ": given twice" + (spec->value ? " ('" + given->second + "' and '" + value + "')" : "") +
                       ", expected it at most once");
    line.options[a] = value;
  }
  return line;
}

/// The value of --case: a whole number >= 0 in decimal digits only; one too large for 64 bits gives
/// UINT64_MAX (out of every sweep's range, refused once the case count is known).
std::uint64_t parse_case_index(const std::string& text) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range && end == text.data() + text.size())
    return std::numeric_limits<std::uint64_t>::max();
  if (ec != std::errc() || end != text.data() + text.size())
    throw UsageError("--case: found '" + text + "', expected a case index (a whole number >= 0)");
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine line;
  std::optional<std::uint64_t> case_index;
  try {
    line = parse_command_line(argc, argv);
    if (line.options.count("--case")) case_index = parse_case_index(line.options["--case"]);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "pressdem: %s\n", e.what());
    usage();
    return kExitInvalid;
  }
  const std::string& command = line.command;
  const std::string& path = line.path;
  pressdem::RunOptions options;
  options.quiet = line.options.count("--quiet") > 0;
  options.restart = line.options["--restart"];
  options.output = line.options["--output"];
  try {
    if (command == "plot") {
      const bool sweep = std::filesystem::exists(path + "/summary.csv");
      std::vector<std::string> args = {"/usr/bin/python3", std::string(PRESSDEM_SOURCE_DIR) + "/scripts/plot_results.py"};
      if (sweep) args.push_back("--sweep");
      args.insert(args.end(), {"--", path});  // no shell; "--": the folder is never read as an option
      std::string error;
      const int status = pressdem::run_program(args, "", &error);
      if (status < 0) std::fprintf(stderr, "pressdem: plot: %s\n", error.c_str());
      return status == 0 ? 0 : 1;
    }
    if (command == "sweep") return pressdem::run_sweep(path, {self_executable(argv[0]), true});
    pressdem::Scene scene = pressdem::read_scene(path);
    if (case_index) {
      const pressdem::SweepPlan plan = pressdem::expand_sweep(scene.text, path);
      if (*case_index >= plan.cases.size()) {
        std::fprintf(stderr, "pressdem: --case: found '%s', expected a case index from 0 to %zu (%s has %zu sweep cases)\n",
                     line.options["--case"].c_str(), plan.cases.size() - 1, path.c_str(), plan.cases.size());
        return kExitInvalid;
      }
      scene = pressdem::parse_sweep_case(plan, plan.cases[*case_index], path);
    } else if (scene.has_sweep && command == "run") {
      std::fprintf(stderr, "pressdem: %s declares a sweep: run all cases with 'pressdem sweep %s', or one with --case K\n",
                   path.c_str(), path.c_str());
      return kExitInvalid;
    }
    if (command == "check") {
      print_derived(scene);
      return 0;
    }
    print_derived(scene);
    std::printf("  threads            %d\n", omp_get_max_threads());
    std::fflush(stdout);
    return pressdem::run_scene(scene, options);
  } catch (const pressdem::SceneError& e) {
    std::fprintf(stderr, "pressdem: invalid scene: %s\n", e.what());
    return kExitInvalid;
  } catch (const pressdem::FolderInUse& e) {
    std::fprintf(stderr, "pressdem: %s\n", e.what());
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pressdem: %s\n", e.what());
    return 1;
  }
}
