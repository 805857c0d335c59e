/// Speed/accuracy study on the main press scene:
///   accuracy_trade [SCENE.yaml] [duration_s] [out_dir]
/// Varies one setting at a time from the baseline (dt 0.7 dt_crit, 7 mm balls, kn = ks = 2000 N/m):
/// the time-step fraction (0.175, 0.35, 0.7, 1.4; the last with time.force_dt), the ball diameter (7, 5, 3.5 mm) and the
/// stiffness (x0.5, x1, x2, x4). Each group is compared with its most accurate member (smallest
/// dt, smallest balls, stiffest contacts): relative L2 error over bins of the casing pressure,
/// the heat rate and the helicoid sector pressure and heat flux profiles (means over the windows of
/// the second half of the run), beside the noise floor (the reference's window-to-window spread
/// over sqrt(windows), same norm) and the CPU time. Writes OUT/accuracy.csv and OUT/accuracy.md.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/run_driver.hpp"
#include "io/scene.hpp"

namespace {

using namespace pressdem;

struct Case {
  std::string group, label;
  double dt_fraction = 0.7, diameter = 0.007, stiffness_scale = 1.0;
  RunSummary summary;
  double cpu_seconds = 0.0;
  std::size_t particles = 0;
};

std::string scene_text(const std::string& base, const Case& c, double duration) {
  YAML::Node root = YAML::Load(base);
  root["time"]["dt_fraction"] = c.dt_fraction;
  if (c.dt_fraction > 1.0) root["time"]["force_dt"] = true;
  root["time"].remove("dt");
  root["time"]["duration"] = duration;
  root["particles"][0]["structured_fill"]["radius"] = c.diameter / 2;
  root["material"]["normal_stiffness"] = 2000.0 * c.stiffness_scale;
  root["material"]["shear_stiffness"] = 2000.0 * c.stiffness_scale;
  YAML::Node m = root["measurements"];
  m.remove("window_steps");
  m["window_revolutions"] = 0.125;  // 0.25 s windows at pi rad/s, whatever the step
  m["summary_from"] = duration / 2;
  m["summary_to"] = duration;
  YAML::Node o = root["output"];
  o["plots"] = false;
  o["snapshot_every"] = 0;
  o["checkpoint_every"] = 0;
  o["record_every"] = 1000;
  YAML::Emitter e;
  e << root;
  return e.c_str();
}

double norm(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s);
}

double relative_l2(const std::vector<double>& a, const std::vector<double>& ref) {
  if (a.size() != ref.size() || ref.empty() || norm(ref) == 0.0) return NAN;
  std::vector<double> d(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) d[k] = a[k] - ref[k];
  return norm(d) / norm(ref);
}

double noise(const std::vector<double>& spread, const std::vector<double>& ref, int windows) {
  if (ref.empty() || norm(ref) == 0.0 || windows < 1) return NAN;
  return norm(spread) / std::sqrt(static_cast<double>(windows)) / norm(ref);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scene_path = argc > 1 ? argv[1] : "configs/okb1_main.yaml";
  const double duration = argc > 2 ? std::atof(argv[2]) : 2.0;
  const std::string out = argc > 3 ? argv[3] : "results/accuracy_trade";
  std::ifstream in(scene_path);
  std::stringstream buf;
  buf << in.rdbuf();
  std::filesystem::create_directories(out);

  std::vector<Case> cases;
  auto make_case = [](std::string group, std::string label) {
    Case c;
    c.group = std::move(group);
    c.label = std::move(label);
    return c;
  };
  for (double f : {0.175, 0.35, 0.7, 1.4}) {
    Case c = make_case("dt", "dt " + std::to_string(f).substr(0, 4) + " dt_crit");
    c.dt_fraction = f;
    cases.push_back(c);
  }
  for (double d : {0.0035, 0.005, 0.007}) {
    Case c = make_case("diameter", std::to_string(d * 1e3).substr(0, 3) + " mm");
    c.diameter = d;
    cases.push_back(c);
  }
  for (double k : {4.0, 2.0, 1.0, 0.5}) {
    Case c = make_case("stiffness", "k x" + std::to_string(k).substr(0, 3));
    c.stiffness_scale = k;
    cases.push_back(c);
  }
  omp_set_num_threads(1);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Case& c = cases[i];
    const std::string folder = out + "/case_" + std::to_string(i);
    const Scene scene = parse_scene(scene_text(buf.str(), c, duration), scene_path + " (" + c.label + ")");
    c.particles = scene.particles.size();
    std::printf("[%zu/%zu] %s: %zu balls, dt %.3g s ...\n", i + 1, cases.size(), c.label.c_str(), c.particles,
                scene.config.dt);
    std::fflush(stdout);
    const std::clock_t t0 = std::clock();
    run_scene(scene, {true, "", folder}, &c.summary);
    c.cpu_seconds = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
  }

  std::ofstream csv(out + "/accuracy.csv");
  std::ofstream md(out + "/accuracy.md");
  csv << "group,setting,particles,cpu_s,err_casing,err_heat,err_sector_pressure,err_sector_heat,noise_casing,"
         "noise_heat,noise_sector_pressure,noise_sector_heat,energy_residual\n";
  md << "| group | setting | balls | CPU s | casing p err | heat err | sector p err | sector heat err | "
        "noise floor (casing / heat / sector p / sector heat) | ledger residual |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Case& c : cases) {
    const Case* ref = nullptr;
    for (const Case& r : cases)
      if (r.group == c.group && !ref) ref = &r;  // the first of each group is its most accurate
    const RunSummary& a = c.summary;
    const RunSummary& r = ref->summary;
    const double e[4] = {relative_l2(a.casing_pressure, r.casing_pressure), relative_l2(a.heat_rate, r.heat_rate),
                         relative_l2(a.sector_pressure, r.sector_pressure),
                         relative_l2(a.sector_heat_flux, r.sector_heat_flux)};
    const double nf[4] = {noise(r.casing_pressure_std, r.casing_pressure, r.windows),
                          noise(r.heat_rate_std, r.heat_rate, r.windows),
                          noise(r.sector_pressure_std, r.sector_pressure, r.windows),
                          noise(r.sector_heat_flux_std, r.sector_heat_flux, r.windows)};
    char line[512];
    std::snprintf(line, sizeof line, "%s,%s,%zu,%.2f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3g\n", c.group.c_str(),
                  c.label.c_str(), c.particles, c.cpu_seconds, e[0], e[1], e[2], e[3], nf[0], nf[1], nf[2], nf[3],
                  a.energy_residual);
    csv << line;
    std::snprintf(line, sizeof line, "| %s | %s | %zu | %.1f | %.3f | %.3f | %.3f | %.3f | %.3f / %.3f / %.3f / %.3f | %.2g |\n",
                  c.group.c_str(), c.label.c_str(), c.particles, c.cpu_seconds, e[0], e[1], e[2], e[3], nf[0], nf[1],
                  nf[2], nf[3], a.energy_residual);
    md << line;
    std::printf("%s", line);
  }
  std::printf("wrote %s/accuracy.csv and %s/accuracy.md\n", out.c_str(), out.c_str());
  return 0;
}
