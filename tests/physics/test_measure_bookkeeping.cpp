/// Bookkeeping of the press measurements (reference paper, section 2.6; ARCHITECTURE.md §8) in the
/// main scene (configs/okb1_main.yaml, shortened to 0.1 s with 500-step windows), run as the run driver
/// runs it (io/run_driver.cpp: servo cover, helicoid sectors from the worm query), with a second
/// observer of our own beside PressMeasurements:
///  - pressure: casing-bin pressure x bin area + cover pressure x area + sector pressure x sector area,
///    times the window's steps, equals the sum of the normal forces of the contacts on those surfaces in
///    the same steps (casing and covers: WallLoad.normal_force; sectors: front-face contacts of the worm
///    in its last 2 turns, selected here by Worm::thread_angle_from_end of the contact point, independently
///    of the turn angle the worm query reports);
///  - heat: the segment heat of a window equals the ledger's slip dissipation over it, and the sector
///    heat is the part of it on the front face's measured turns.
/// Tolerance 1e-9 relative: both sides add the same doubles in different orders and groupings (per
/// lane buffer, per step, divided by steps and areas and multiplied back), so they differ by
/// round-off, about 1e-15 per operation; 1e-9 leaves room for cancellation in the ledger differences.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "io/scene.hpp"
#include "physics/helicoid_sectors.hpp"
#include "physics/press_measurements.hpp"
#include "physics/servo_controller.hpp"

#ifndef PRESSDEM_SOURCE_DIR
#define PRESSDEM_SOURCE_DIR "."
#endif

using namespace pressdem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTolerance = 1e-9;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Replaces the one line holding `key` (the whole line from the key's first character).
std::string set_line(std::string text, const std::string& key, const std::string& line) {
  const std::size_t at = text.find(key);
  REQUIRE(at != std::string::npos);
  const std::size_t end = text.find('\n', at);
  return text.replace(at, end - at, line);
}

/// Sums per window of the contacts the measurements are about, by report lane.
class ContactTally : public ContactObserver {
 public:
  struct Sums {
    double casing_normal = 0.0;   ///< N*steps, casing contacts
    double sector_normal = 0.0;   ///< N*steps, worm front-face contacts in the measured turns
    double front_normal = 0.0;    ///< N*steps, all worm front-face contacts
    double sector_slip = 0.0;     ///< J, front-face contacts in the measured turns
    double slip = 0.0;            ///< J, all contacts (pairs and walls)
    std::uint64_t sector_contacts = 0;
  };
  ContactTally(const Simulation& sim, int casing, int worm, int turns) : sim_(sim), casing_(casing), worm_(worm), turns_(turns) {}

  void begin_step(int lanes) override {
    if (static_cast<int>(buffers_.size()) < lanes) buffers_.resize(lanes);
  }
  void on_pair(int lane, const PairContactEvent& e) override { buffers_[lane].slip += e.slip_energy; }
  void on_wall(int lane, const WallContactEvent& e) override {
    Sums& b = buffers_[lane];
    b.slip += e.slip_energy;
    if (e.wall == casing_) b.casing_normal += e.normal_force;
    if (e.wall == worm_ && e.feature == 0) {  // Worm feature 0: the front face (geometry/worm.hpp)
      b.front_normal += e.normal_force;
      const Wall& w = sim_.walls()[worm_];
      const double angle = std::get<Worm>(w.shape).thread_angle_from_end(w.motion.to_body(e.point));
      if (angle < turns_ * 2.0 * kPi) {
        b.sector_normal += e.normal_force;
        b.sector_slip += e.slip_energy;
        ++b.sector_contacts;
      }
    }
  }
  void end_step(double) override {
    for (Sums& b : buffers_) {
      window.casing_normal += b.casing_normal;
      window.sector_normal += b.sector_normal;
      window.front_normal += b.front_normal;
      window.sector_slip += b.sector_slip;
      window.slip += b.slip;
      window.sector_contacts += b.sector_contacts;
      b = Sums{};
    }
  }
  Sums window;

 private:
  const Simulation& sim_;
  int casing_, worm_, turns_;
  std::vector<Sums> buffers_;
};

/// Forwards every event to two observers.
class Tee : public ContactObserver {
 public:
  Tee(ContactObserver& a, ContactObserver& b) : a_(a), b_(b) {}
  void begin_step(int lanes) override {
    a_.begin_step(lanes);
    b_.begin_step(lanes);
  }
  void on_pair(int lane, const PairContactEvent& e) override {
    a_.on_pair(lane, e);
    b_.on_pair(lane, e);
  }
  void on_pairs(int lane, const PairContactBatch& batch) override {
    a_.on_pairs(lane, batch);  // PressMeasurements takes the batch whole, ContactTally pair by pair
    b_.on_pairs(lane, batch);
  }
  void on_wall(int lane, const WallContactEvent& e) override {
    a_.on_wall(lane, e);
    b_.on_wall(lane, e);
  }
  void end_step(double dt) override {
    a_.end_step(dt);
    b_.end_step(dt);
  }

 private:
  ContactObserver &a_, &b_;
};

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

}  // namespace

TEST_CASE("press measurements: pressure and heat sums equal the contact sums of the same steps",
          "[physics][measure][bookkeeping]") {
  // Two threads: the per-lane buffers of PressMeasurements are part of what is checked.
  omp_set_num_threads(2);
  std::string text = read_text(std::string(PRESSDEM_SOURCE_DIR) + "/configs/okb1_main.yaml");
  text = set_line(text, "duration:", "duration: 0.1");
  text = set_line(text, "window_steps:", "window_steps: 500");
  const Scene scene = parse_scene(text, "configs/okb1_main.yaml (shortened by measure_bookkeeping)");
  REQUIRE(scene.servos.size() == 1);
  REQUIRE(scene.sectors.worm_wall >= 0);

  Simulation sim(scene.config, scene.particles, scene.walls);
  ServoController servo(scene.servos.front(), sim.config().skin, scene.config.dt);
  sim.set_controller(&servo);
  const MeasurementSettings& ms = scene.measurements;
  const int worm = scene.sectors.worm_wall, turns = scene.sectors.turns;
  REQUIRE(ms.helicoid_wall == worm);
  REQUIRE(ms.sector_area.size() == static_cast<std::size_t>(kSectorsPerTurn * turns));
  REQUIRE(ms.casing_pressure);
  REQUIRE(ms.heat);
  PressMeasurements meas(ms);
  ContactTally tally(sim, ms.casing_wall, worm, turns);
  Tee tee(meas, tally);
  sim.set_observer(&tee);
  sim.initialise();
  meas.start(sim);

  std::vector<double> cover_load(ms.cover_walls.size(), 0.0);
  double casing_load = 0.0;
  int windows = 0, windows_with_sector_contacts = 0;
  const std::vector<double> edges = ms.bins.edges();
  for (std::uint64_t k = 0; k < scene.steps; ++k) {
    sim.step();
    casing_load += sim.wall_loads()[ms.casing_wall].normal_force;
    for (std::size_t c = 0; c < ms.cover_walls.size(); ++c) cover_load[c] += sim.wall_loads()[ms.cover_walls[c]].normal_force;
    if (!meas.after_step(sim)) continue;
    const WindowResult& w = meas.windows().back();
    const double steps = static_cast<double>(w.step_end - w.step_begin);
    const double duration = w.time_end - w.time_begin;
    ++windows;

    // Pressure x area, per surface.
    double casing = 0.0;
    for (std::size_t b = 0; b < w.casing_pressure.size(); ++b)
      casing += w.casing_pressure[b] * 2.0 * kPi * ms.casing_radius * (edges[b + 1] - edges[b]) * steps;
    double covers = 0.0, cover_contacts = 0.0;
    for (std::size_t c = 0; c < ms.cover_walls.size(); ++c) {
      covers += w.cover_pressure[c] * ms.cover_areas[c] * steps;
      cover_contacts += cover_load[c];
    }
    double sectors = 0.0, sector_heat = 0.0;
    for (std::size_t s = 0; s < w.sector_pressure.size(); ++s) {
      sectors += w.sector_pressure[s] * ms.sector_area[s] * steps;
      sector_heat += w.sector_heat_flux[s] * ms.sector_area[s] * duration;
    }
    double heat_from_rates = 0.0;
    for (double rate : w.heat_rate) heat_from_rates += rate * duration;
    const ContactTally::Sums& t = tally.window;
    const double measured_total = casing + covers + sectors;
    const double contact_total = casing_load + cover_contacts + t.sector_normal;
    INFO(std::setprecision(17) << "window " << windows << " (steps " << w.step_begin << ".." << w.step_end
                               << "): casing " << casing << " vs WallLoad " << casing_load << " vs events "
                               << t.casing_normal << " N*steps; covers " << covers << " vs " << cover_contacts
                               << "; sectors " << sectors << " vs front-face contacts in the last " << turns
                               << " turns " << t.sector_normal << " (" << t.sector_contacts << " contact-steps; whole front face "
                               << t.front_normal << "); total " << measured_total << " vs " << contact_total
                               << "\nheat: segments " << w.heat_energy << " J, rates x duration " << heat_from_rates
                               << " J, ledger slip " << w.slip_energy << " J, event slip " << t.slip
                               << " J, sectors " << sector_heat << " J vs front-face events " << t.sector_slip << " J");
    CHECK(relative(measured_total, contact_total) < kTolerance);
    CHECK(relative(casing, casing_load) < kTolerance);
    CHECK(relative(t.casing_normal, casing_load) < kTolerance);
    CHECK(relative(covers, cover_contacts) < kTolerance);
    if (t.sector_normal > 0.0) {
      ++windows_with_sector_contacts;
      CHECK(relative(sectors, t.sector_normal) < kTolerance);
    } else {
      CHECK(sectors == 0.0);
    }
    CHECK(sectors <= t.front_normal * (1.0 + kTolerance));
    // Heat: segments = ledger slip = all contacts' slip; sector heat a subset.
    CHECK(w.slip_energy > 0.0);
    CHECK(relative(w.heat_energy, w.slip_energy) < kTolerance);
    CHECK(relative(heat_from_rates, w.heat_energy) < kTolerance);
    CHECK(relative(t.slip, w.slip_energy) < kTolerance);
    CHECK(sector_heat <= w.heat_energy * (1.0 + kTolerance));
    if (t.sector_slip > 0.0) CHECK(relative(sector_heat, t.sector_slip) < kTolerance);

    tally.window = ContactTally::Sums{};
    casing_load = 0.0;
    std::fill(cover_load.begin(), cover_load.end(), 0.0);
  }
  CHECK(windows == static_cast<int>(scene.steps / ms.window_steps));
  // Not vacuous: the worm's last two turns are loaded in most windows.
  CHECK(windows_with_sector_contacts >= windows / 2);
}

TEST_CASE("press measurements: a batch of pairs books the heat of its events, bin by bin", "[physics][measure]") {
  // Balls at z = 0.010, 0.030, 0.049 and 0.090 m in bins of 0.025 m over [0, 0.1]; the contact
  // points lie arm_i below ball i along n = -z (0.002 m): in bins 0, 1, 1 and 3.
  ParticleStore p;
  for (double z : {0.010, 0.030, 0.049, 0.090}) p.add(Vec3(0.0, 0.0, z), Vec3::Zero(), 0.001, 500.0);
  SimulationConfig config;
  config.dt = 1e-5;
  const Simulation sim(config, p, {});
  MeasurementSettings ms;
  ms.heat = true;
  ms.bins = AxialBins{0.0, 0.1, 0.025};
  PressMeasurements whole(ms), one_by_one(ms);
  const std::uint32_t i[] = {0, 1, 2, 3, 2}, j[] = {1, 2, 3, 0, 0};
  const double arm[] = {0.002, 0.002, 0.002, 0.002, 0.002}, nx[] = {0, 0, 0, 0, 0}, ny[] = {0, 0, 0, 0, 0};
  const double nz[] = {1, 1, 1, 1, 1}, normal[] = {1, 2, 3, 4, 5}, slip[] = {1e-3, 2e-3, 0.0, 4e-3, 8e-3};
  const PairContactBatch batch{5, i, j, sim.particles().position.data(), arm, nx, ny, nz, normal, slip};
  for (PressMeasurements* m : {&whole, &one_by_one}) {
    m->start(sim);
    m->begin_step(2);
  }
  whole.on_pairs(1, batch);
  for (int k = 0; k < batch.count; ++k) one_by_one.on_pair(1, batch.event(k));
  whole.end_step(config.dt);
  one_by_one.end_step(config.dt);
  const std::vector<double> expected = {1e-3, 2e-3 + 8e-3, 0.0, 4e-3};
  REQUIRE(whole.accumulator().heat.size() == expected.size());
  for (std::size_t b = 0; b < expected.size(); ++b) {
    CHECK(whole.accumulator().heat[b] == Approx(expected[b]).margin(1e-18));
    CHECK(whole.accumulator().heat[b] == one_by_one.accumulator().heat[b]);
  }
}
