/// Regression run of the main scene: configs/okb1_main.yaml for 0.5 s with 1000-step (0.032 s)
/// windows, compared with the figures stored in tests/validation/okb1_main_regression.json:
/// cover pressures (mean over the windows), casing pressure and heat rate profiles (per bin, mean over
/// the windows), helicoid sector pressures, and the energy ledger at the end (residual, slip, shaft
/// work), and the servo cover's position.
///
/// The stored file is written only by scripts/regenerate_regression.sh, which runs this test with
/// PRESSDEM_REGENERATE_REGRESSION set to the file's path (new figures, from this build alone), or with
/// PRESSDEM_REGRESSION_ADD_BUILD (this build joins the builds that reproduce the stored figures bit for
/// bit, which it must do); review its diff like code.
///
/// Tolerance. DEM is chaotic, and this scene strongly so: the structured fill starts in unstable
/// stacked positions, which amplify a disturbance at about sqrt(g / r) = 50 /s. Measured on this scene
/// (0.5 s, 1 thread): moving one ball's start position by 1e-12 m (seven trials, different balls) or 1e-9 m
/// changed the figures, relative to each figure's largest magnitude, by up to 0.12 (casing profile),
/// 0.13 (heat profile), 0.17 (sector pressures), 0.0026 (cover pressures, held by the servo), 0.033
/// (residual), 0.078 (slip), 0.099 (shaft work) and 0.048 (servo position). That is as much as a real
/// physics change: friction 0.1 -> 0.11 moved them by 0.21, 0.05, 0.16, 0.005, 0.036, 0.012, 0.091, 0.048;
/// kn 2000 -> 2200 by 0.025, 0.075, 0.22, 0.003, 0.02, 0.0017, 0.031, 0.016. Starting in cell order
/// instead of the fill's order (a change of summation order only) moved them by 0.126,
/// 0.046, 0.139, 0.0107, 0.020, 0.0098, 0.087, 0.022: the cover pressures by four times the spread of
/// the seven trials, so their loose tolerance is 0.025, not 0.01. Cutting the pair regions by cost
/// (again summation order only) moved them by 0.070, 0.061, 0.274 (sectors: above the
/// trials' 0.17, inside the loose 0.35), 0.0069, 0.072, 0.052, 0.054, 0.0059. So a tolerance on aggregates
/// that survives a round-off change cannot see a 10 % physics change in a 0.5 s run. Hence two tiers:
///  - a build listed with the figures (compiler, instruction set, C library: build_fingerprint()
///    below; every listed build reproduced the figures bit for bit): the run is bit-reproducible (the
///    engine's trajectory does not depend on the thread count, and the run uses one thread), so every
///    figure must match within 1e-9 of its largest magnitude. Any change of the engine that alters
///    round-off fails here: regenerate the file with the script if the change is intended, and review
///    the diff;
///  - another build (where -march=native or another compiler may change the round-off): only the loose
///    tolerances of kLoose below, about twice the spread a round-off change produces, so gross breakage
///    (a lost wall, a pressure off by a third, an empty sector map) is caught; the test warns that the
///    exact comparison was skipped.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>
#include <gnu/libc-version.h>
#include <yaml-cpp/yaml.h>

#include "okb1_main_run.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

/// Tolerances, relative to the largest magnitude of a figure (for a profile: so that nearly empty bins
/// do not dominate; for a scalar: itself). See the file comment.
constexpr double kExact = 1e-9;
const std::map<std::string, double> kLoose = {{"casing_pressure", 0.25}, {"cover_pressure", 0.025}, {"heat_rate", 0.25},
                                              {"residual", 0.1},         {"sector_pressure", 0.35}, {"servo_position", 0.1},
                                              {"shaft_work", 0.2},       {"slip", 0.15}};

/// What decides the round-off of a run: compiler, the instruction set it may use (-march=native),
/// the C library (sin, cos, log).
std::string build_fingerprint() {
  std::string s = "gcc-compatible " __VERSION__;
#ifdef __FMA__
  s += " fma";
#endif
#ifdef __AVX2__
  s += " avx2";
#endif
#ifdef __AVX512F__
  s += " avx512f";
#endif
#ifdef __FAST_MATH__
  s += " fast-math";
#endif
#ifndef __OPTIMIZE__
  s += " unoptimised";
#endif
  s += std::string(" glibc ") + gnu_get_libc_version();
  return s;
}

using Figures = std::map<std::string, std::vector<double>>;

std::vector<double> window_mean(const std::vector<WindowResult>& windows,
                                const std::vector<double> WindowResult::*field) {
  std::vector<double> mean;
  for (const WindowResult& w : windows) {
    const std::vector<double>& v = w.*field;
    mean.resize(v.size(), 0.0);
    for (std::size_t k = 0; k < v.size(); ++k) mean[k] += v[k] / static_cast<double>(windows.size());
  }
  return mean;
}

Figures measure() {
  omp_set_num_threads(1);
  const Scene scene = okb1_main({{"duration:", "0.5"}, {"window_steps:", "1000"}});
  MainRun run(scene);
  run.run();
  const auto& windows = run.measurements().windows();
  REQUIRE(windows.size() == 15);
  Figures f;
  f["cover_pressure"] = window_mean(windows, &WindowResult::cover_pressure);  // inlet, outlet (Pa)
  f["casing_pressure"] = window_mean(windows, &WindowResult::casing_pressure);  // Pa per 25 mm bin
  f["heat_rate"] = window_mean(windows, &WindowResult::heat_rate);              // W per 25 mm segment
  f["sector_pressure"] = window_mean(windows, &WindowResult::sector_pressure);  // Pa per sector
  const EnergyLedger& l = run.sim().ledger();
  f["residual"] = {l.residual()};        // J
  f["slip"] = {l.slip};                  // J
  f["shaft_work"] = {run.shaft_work()};  // J
  f["servo_position"] = {run.sim().walls()[scene.servos.front().wall].motion.offset.z()};  // m
  return f;
}

void write_json(const std::string& path, const std::vector<std::string>& builds, const Figures& f) {
  std::ofstream out(path);
  REQUIRE(out.good());
  out << "{\n  \"scene\": \"configs/okb1_main.yaml, duration 0.5 s, window_steps 1000, 1 thread\",\n"
      << "  \"builds\": [";
  for (std::size_t k = 0; k < builds.size(); ++k) out << (k ? ",\n             \"" : "\"") << builds[k] << "\"";
  out << "],\n  \"units\": \"cover_pressure, casing_pressure, sector_pressure Pa; heat_rate W; residual, slip, shaft_work J; "
         "servo_position m\",\n  \"figures\": {\n";
  std::size_t n = 0;
  for (const auto& [name, values] : f) {
    out << "    \"" << name << "\": [";
    for (std::size_t k = 0; k < values.size(); ++k) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", values[k]);
      out << (k ? ", " : "") << buf;
    }
    out << "]" << (++n < f.size() ? "," : "") << "\n";
  }
  out << "  }\n}\n";
}

/// The stored figures and the builds that reproduce them bit for bit.
Figures read_json(const std::string& path, std::vector<std::string>& builds) {
  const YAML::Node root = YAML::LoadFile(path);  // JSON is YAML
  builds = root["builds"].as<std::vector<std::string>>();
  Figures f;
  for (const auto& item : root["figures"]) f[item.first.as<std::string>()] = item.second.as<std::vector<double>>();
  return f;
}

}  // namespace

TEST_CASE("okb1_main regression: 0.5 s of the main scene reproduces the stored figures", "[validation][regression]") {
  const std::string stored = std::string(PRESSDEM_SOURCE_DIR) + "/tests/validation/okb1_main_regression.json";
  const Figures got = measure();
  if (const char* target = std::getenv("PRESSDEM_REGENERATE_REGRESSION")) {
    write_json(target, {build_fingerprint()}, got);
    WARN("wrote " << target);
    return;
  }
  std::vector<std::string> builds;
  const Figures expected = read_json(stored, builds);
  const bool same_build = std::find(builds.begin(), builds.end(), build_fingerprint()) != builds.end();
  if (const char* target = std::getenv("PRESSDEM_REGRESSION_ADD_BUILD")) {
    INFO("this build (" << build_fingerprint() << ") does not reproduce the stored figures bit for bit, so it "
                        << "cannot join their builds: regenerate the figures instead if the change is intended");
    REQUIRE(got == expected);
    if (!same_build) builds.push_back(build_fingerprint());
    write_json(target, builds, expected);
    WARN("wrote " << target);
    return;
  }
  if (!same_build) {
    std::string listed;
    for (const std::string& b : builds) listed += (listed.empty() ? "" : "; ") + b;
    WARN("the stored figures come from other builds (" << listed << "; this one: " << build_fingerprint()
                                                       << "): compared with the loose tolerances only");
  }
  REQUIRE(expected.size() == got.size());
  for (const auto& [name, want] : expected) {
    REQUIRE(got.count(name) == 1);
    REQUIRE(kLoose.count(name) == 1);
    const std::vector<double>& have = got.at(name);
    REQUIRE(have.size() == want.size());
    double scale = 0.0, worst = 0.0;
    std::size_t identical = 0;
    for (double v : want) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < want.size(); ++k) {
      worst = std::max(worst, std::abs(have[k] - want[k]) / scale);
      identical += have[k] == want[k];
    }
    std::ostringstream detail;
    detail << std::setprecision(10);
    for (std::size_t k = 0; k < want.size(); ++k) detail << " " << have[k] << " (" << want[k] << ")";
    const double tolerance = same_build ? kExact : kLoose.at(name);
    INFO(name << ": got (stored):" << detail.str() << "\n  worst difference " << worst << " of the largest magnitude "
              << scale << " (tolerance " << tolerance << "); " << identical << " of " << want.size()
              << " values bit-identical"
              << (same_build ? "; same build: an engine change altered the run (if intended, run "
                               "scripts/regenerate_regression.sh and review the diff)"
                             : ""));
    std::printf("%s: worst relative difference %.3g (tolerance %g), %zu of %zu bit-identical\n", name.c_str(), worst,
                tolerance, identical, want.size());
    CHECK(worst <= tolerance);
  }
}
