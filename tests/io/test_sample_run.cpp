/// Writes the sample folders the script tests read ($PRESSDEM_IO_TEST_DIR/sample_run):
///   run/      results.h5 with every kind of output of a press run, and particles.xdmf
///   partial/  results.h5 with cover pressures only (the plot script must skip the other figures)
///   sweep/    summary.csv of a three-case sweep
///   calibration_sweep/  summary.csv of a three-case calibration sweep (a heap's angle, no cover)
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

#include "core/particle_store.hpp"
#include "io/results_file.hpp"
#include "io/xdmf.hpp"
#include "tests/io/io_test_support.hpp"

using namespace pressdem;

namespace {

const RunInfo kInfo{"0.1.0", "abc1234", "scene: sample\n", 2, "2026-12-13T21:54:58Z"};

/// Cover pressure (Pa) of a run that compacts the bed: rises towards `level` with a ripple.
double cover_pressure(double t, double level) { return level * (1.0 - std::exp(-t / 0.2)) * (1.0 + 0.05 * std::sin(40.0 * t)); }

void write_series(ResultsFile& f, int rows, bool with_energy) {
  constexpr double dt = 1e-3;
  for (int i = 0; i < rows; ++i) {
    const double t = i * dt;
    f.append_series("time", t, "s");
    f.append_series("step", 100.0 * i, "1");
    f.append_series("cover_pressure_front", cover_pressure(t, 2.0e6), "Pa");
    f.append_series("cover_pressure_back", cover_pressure(t, 1.2e6), "Pa");
    if (with_energy) {
      f.append_series("servo_position", 0.01 * t, "m");
      f.append_series("servo_velocity", 0.01, "m/s");
      f.append_series("servo_pressure", 2.0e6, "Pa");
      f.append_series("shaft_torque", 12.0 + std::sin(t), "N m");
      f.append_series("shaft_power", 50.0 + std::sin(t), "W");
      f.append_series("kinetic_translation", 0.5 * std::exp(-t), "J");
      f.append_series("kinetic_rotation", 0.1 * std::exp(-t), "J");
      f.append_series("spring", 0.2 * (1.0 - std::exp(-t)), "J");
      f.append_series("gravity_work", 0.05 * t, "J");
      f.append_series("wall_work", 3.0 * t, "J");
      f.append_series("slip", 2.0 * t, "J");
      f.append_series("damping", 0.9 * t, "J");
      f.append_series("residual", 1e-6 * std::sin(t), "J");
    }
    f.end_row();
  }
}

void write_run(const std::filesystem::path& dir) {
  ResultsFile f = ResultsFile::create((dir / "results.h5").string(), kInfo);
  write_series(f, 400, true);
  constexpr int kBins = 20, kSectors = 12, kWindows = 8;
  std::vector<double> edges, areas(kSectors, 4.0e-4);
  for (int b = 0; b <= kBins; ++b) edges.push_back(0.005 * b);
  f.write_array("/bin_edges", edges, "m");
  f.write_array("/helicoid/sector_area", areas, "m^2");
  for (int w = 0; w < kWindows; ++w) {
    f.append_window(50 * w, 50 * w + 50, 0.05 * w, 0.05 * w + 0.05);
    std::vector<double> casing, heat, pressure, flux;
    const double wobble = 1.0 + 0.1 * std::sin(w);
    for (int b = 0; b < kBins; ++b) {
      casing.push_back(1.0e5 * (1 + b) * wobble);
      heat.push_back(0.5 * std::sin(std::numbers::pi * b / kBins) * wobble);
    }
    for (int s = 0; s < kSectors; ++s) {
      pressure.push_back(3.0e5 * (1 + s % 4) * wobble);
      flux.push_back(200.0 * (kSectors - s) * wobble);
    }
    f.append_row("/casing_pressure", casing, "Pa");
    f.append_row("/heat_rate", heat, "W");
    f.append_row("/helicoid/pressure", pressure, "Pa");
    f.append_row("/helicoid/heat_flux", flux, "W/m^2");
  }
  ParticleStore p;
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 10; ++i) p.add(Vec3(0.003 * i, 0.001 * k, 0.0), Vec3(0.0, 0.0, -0.1), 0.001, 1000.0);
    f.write_snapshot(100 * k, 0.1 * k, p);
    f.flush();
    write_xdmf((dir / "particles.xdmf").string(), "results.h5", f.snapshots());
  }
}

}  // namespace

TEST_CASE("sample result folders for the script tests", "[io]") {
  const auto root = test::output_dir("sample_run");
  std::filesystem::create_directories(root / "run");
  write_run(root / "run");

  std::filesystem::create_directories(root / "partial");
  {
    ResultsFile f = ResultsFile::create((root / "partial" / "results.h5").string(), kInfo);
    write_series(f, 50, false);
  }

  // A sweep's summary.csv in folder (under root), as `pressdem sweep` gathers it.
  auto write_sweep = [&](const char* folder, const char* text) {
    std::filesystem::create_directories(root / folder);
    std::ofstream csv(root / folder / "summary.csv");
    csv << text;
    csv.close();
    REQUIRE(csv.good());
  };
  write_sweep("sweep",
              "case,key,value,mean_cover_pressure_Pa,std_cover_pressure_Pa,mean_shaft_power_W\n"
              "friction_0.3,friction,0.3,1.5e6,1.0e5,40\n"
              "friction_0.5,friction,0.5,2.0e6,1.2e5,52\n"
              "friction_0.7,friction,0.7,2.6e6,0.9e5,61\n");
  // A calibration sweep: no cover (pressure 0), a heap's angle per case, no bulk density (nan).
  write_sweep("calibration_sweep",
              "case,key,value,mean_cover_pressure_Pa,std_cover_pressure_Pa,bulk_density,angle_of_repose,angle_of_repose_std\n"
              "0,material.rolling_friction,0.2,0,0,nan,28.0,3.5\n"
              "1,material.rolling_friction,0.0,0,0,nan,21.1,2.2\n"
              "2,material.rolling_friction,0.1,0,0,nan,25.1,1.9\n");
  CHECK(std::filesystem::exists(root / "run" / "particles.xdmf"));
}
