#include "io/run_driver.hpp"

#include <omp.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <exception>
#include <memory>
#include <optional>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/calibration_figures.hpp"
#include "io/checkpoint.hpp"
#include "io/folder_lock.hpp"
#include "io/progress.hpp"
#include "io/results_file.hpp"
#include "io/run_summary.hpp"
#include "io/xdmf.hpp"

#ifndef PRESSDEM_VERSION
#define PRESSDEM_VERSION "0.0.0"
#endif
#ifndef PRESSDEM_GIT_COMMIT
#define PRESSDEM_GIT_COMMIT "unknown"
#endif

namespace pressdem {

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void remember_signal(int s) { g_signal = s; }

/// The walls with a start time, the servo and the piston covers, driven in one controller slot of
/// the simulation.
class ServoGroup : public WallController {
 public:
  std::vector<WallStart> starts;
  std::vector<ServoController> servos;
  std::vector<PistonController> pistons;
  void update(std::vector<Wall>& walls, const std::vector<WallLoad>& loads, double dt, double time) override {
    for (WallStart& s : starts) s.update(walls, loads, dt, time);
    for (ServoController& s : servos) s.update(walls, loads, dt, time);
    for (PistonController& p : pistons) p.update(walls, loads, dt, time);
  }
};

std::string now_iso8601() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

void record_row(ResultsFile& out, const Scene& scene, const Simulation& sim, const ServoGroup& servos,
                const CalibrationRecorder& calibration) {
  const auto& loads = sim.wall_loads();
  out.append_series("time", sim.time(), "s");
  out.append_series("step", static_cast<double>(sim.step_count()), "1");
  for (std::size_t c = 0; c < scene.measurements.cover_walls.size(); ++c) {
    const int w = scene.measurements.cover_walls[c];
    out.append_series("cover_pressure_" + sim.walls()[w].name, loads[w].normal_force / scene.measurements.cover_areas[c],
                      "Pa");
  }
  if (!servos.servos.empty()) {
    const ServoController& s = servos.servos.front();
    out.append_series("servo_position", sim.walls()[s.settings().wall].motion.offset.z(), "m");
    out.append_series("servo_velocity", s.state().velocity, "m/s");
    out.append_series("servo_pressure", s.state().pressure, "Pa");
  }
  double torque = 0.0, power = 0.0;
  for (int w : scene.measurements.shaft_walls) {
    torque += loads[w].torque.z();
    power += loads[w].power;
  }
  out.append_series("shaft_torque", torque, "N m");
  out.append_series("shaft_power", power, "W");
  const EnergyLedger& l = sim.ledger();
  out.append_series("kinetic_translation", l.kinetic_translation, "J");
  out.append_series("kinetic_rotation", l.kinetic_rotation, "J");
  out.append_series("spring", l.spring, "J");
  out.append_series("gravity_work", l.gravity_work, "J");
  out.append_series("wall_work", l.wall_work, "J");
  out.append_series("slip", l.slip, "J");
  out.append_series("damping", l.damping, "J");
  out.append_series("residual", l.residual(), "J");
  calibration.record_row(out, sim, servos.pistons);
  out.end_row();
}

/// Names of the columns of the per-window datasets (their attribute `columns`, docs/outputs.md).
struct WindowColumns {
  std::vector<std::string> covers, bins, sectors;
  std::vector<std::string> energy{"shaft_torque", "shaft_power", "slip_energy", "heat_energy", "ledger_residual"};
};

WindowColumns window_columns(const Simulation& sim, const MeasurementSettings& ms) {
  WindowColumns c;
  for (int w : ms.cover_walls) c.covers.push_back(sim.walls()[w].name);
  const std::vector<double> edges = ms.bins.edges();
  char buf[96];
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    std::snprintf(buf, sizeof buf, "bin %zu: z in [%.6g, %.6g] m", b, edges[b], edges[b + 1]);
    c.bins.push_back(buf);
  }
  for (std::size_t k = 0; k < ms.sector_area.size(); ++k) {
    std::snprintf(buf, sizeof buf, "sector %zu: %zu to %zu deg from the thread's end", k, 60 * k, 60 * (k + 1));
    c.sectors.push_back(buf);
  }
  return c;
}

void write_window(ResultsFile& out, const WindowResult& w, const WindowColumns& c) {
  out.append_window(static_cast<std::int64_t>(w.step_begin), static_cast<std::int64_t>(w.step_end), w.time_begin,
                    w.time_end);
  if (!w.cover_pressure.empty()) out.append_row("/cover_pressure", w.cover_pressure, "Pa", c.covers);
  if (!w.casing_pressure.empty()) out.append_row("/casing_pressure", w.casing_pressure, "Pa", c.bins);
  if (!w.heat_rate.empty()) out.append_row("/heat_rate", w.heat_rate, "W", c.bins);
  if (!w.sector_pressure.empty()) {
    out.append_row("/helicoid/pressure", w.sector_pressure, "Pa", c.sectors);
    out.append_row("/helicoid/heat_flux", w.sector_heat_flux, "W/m^2", c.sectors);
  }
  const double energy[] = {w.shaft_torque, w.shaft_power, w.slip_energy, w.heat_energy, w.ledger.residual()};
  out.append_row("/window_energy", energy, "N m | W | J | J | J", c.energy);
}

/// Column names of the flow datasets (docs/outputs.md).
struct FlowColumns {
  std::vector<std::string> bins, residence;
  std::vector<std::string> balls{"inserted", "discharged", "lost", "held"};
  std::vector<std::string> mass{"inserted", "discharged", "lost", "held", "unplaced"};
  std::vector<std::string> residence_figures{"count", "mean", "std"};
};

FlowColumns flow_columns(const FlowSettings& f) {
  FlowColumns c;
  const std::vector<double> edges = f.bins.edges();
  char buf[96];
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    std::snprintf(buf, sizeof buf, "bin %zu: z in [%.6g, %.6g] m", b, edges[b], edges[b + 1]);
    c.bins.push_back(buf);
  }
  for (int k = 0; k < f.residence_bins; ++k) {
    std::snprintf(buf, sizeof buf, k + 1 < f.residence_bins ? "[%.6g, %.6g) s" : "[%.6g, inf) s",
                  k * f.residence_bin_width, (k + 1) * f.residence_bin_width);
    c.residence.push_back(buf);
  }
  return c;
}

/// One flow window's rows; own_windows: the scene has no measurement windows, so the flow's
/// windows are the rows of /windows.
void write_flow_window(ResultsFile& out, const FlowWindow& w, const FlowColumns& c, bool own_windows) {
  if (own_windows)
    out.append_window(static_cast<std::int64_t>(w.step_begin), static_cast<std::int64_t>(w.step_end), w.time_begin,
                      w.time_end);
  const double balls[] = {static_cast<double>(w.inserted), static_cast<double>(w.discharged),
                          static_cast<double>(w.lost), static_cast<double>(w.held)};
  out.append_row("/flow/balls", balls, "1", c.balls);
  const double mass[] = {w.inserted_mass, w.discharged_mass, w.lost_mass, w.held_mass, w.unplaced_mass};
  out.append_row("/flow/mass", mass, "kg", c.mass);
  const double throughput[] = {w.throughput};
  out.append_row("/flow/throughput", throughput, "kg/h");
  out.append_row("/flow/fill_degree", w.fill_degree, "1", c.bins);
  out.append_row("/flow/axial_velocity", w.axial_velocity, "m/s", c.bins);
  const double residence[] = {static_cast<double>(w.residence_count), w.residence_mean, w.residence_std};
  out.append_row("/flow/residence", residence, "1 | s | s", c.residence_figures);
  out.append_row("/flow/residence_histogram", w.residence_histogram, "1", c.residence);
}

/// Warns that balls left the domain other than through an outlet since the last warning.
void warn_lost(std::uint64_t lost, std::uint64_t& warned, double time, bool quiet) {
  std::fprintf(stderr, "%spressdem: warning: %llu ball(s) left the domain other than through an outlet by t = %.4g s "
                       "(counted as lost; %llu lost in all)\n",
               quiet ? "" : "\n", static_cast<unsigned long long>(lost - warned), time,
               static_cast<unsigned long long>(lost));
  warned = lost;
}

/// The array lengths a checkpoint of this scene has.
CheckpointShape checkpoint_shape(const Scene& scene, const Simulation& sim, const ServoGroup& servos,
                                 const MeasurementSettings& ms) {
  CheckpointShape shape;
  shape.scene_hash = text_hash(scene.text);
  shape.scene_file = scene.file;
  shape.particles = sim.particles().size();
  shape.walls = sim.walls().size();
  shape.servos = servos.servos.size();
  shape.covers = ms.cover_walls.size();
  shape.bins = static_cast<std::size_t>(ms.bins.count());
  shape.casing_bins = ms.casing_pressure ? shape.bins : 0;
  shape.heat_bins = ms.heat ? shape.bins : 0;
  shape.sectors = ms.sector_area.size();
  shape.extra_history = static_cast<std::uint32_t>(sim.config().contact_model.extra_history);
  if (scene.flow) {
    shape.particles_vary = shape.flow = true;
    shape.flow_bins = static_cast<std::size_t>(scene.flow->bins.count());
    shape.residence_bins = static_cast<std::size_t>(scene.flow->residence_bins);
  }
  return shape;
}

}  // namespace

std::string checkpoint_path(const std::string& folder) { return folder + "/checkpoint.bin"; }

int run_scene(const Scene& scene, const RunOptions& options, RunSummary* summary_out) {
  const std::string folder = options.output.empty() ? scene.output.directory : options.output;
  const FolderLock lock(folder);  // before anything is written there, held to the end: one run per folder
  write_file_atomically(folder + "/scene.yaml", scene.text);

  Simulation sim(scene.config, scene.particles, scene.walls);
  ServoGroup servos;
  for (const ServoSettings& s : scene.servos) servos.servos.emplace_back(s, sim.config().skin, scene.config.dt);
  for (const PistonSettings& p : scene.pistons) servos.pistons.emplace_back(p, sim.config().skin, scene.config.dt);
  if (!servos.servos.empty() || !servos.pistons.empty() || !scene.wall_starts.empty()) sim.set_controller(&servos);
  CalibrationRecorder calibration(scene);

  const MeasurementSettings& ms = scene.measurements;
  PressMeasurements measurements(ms);
  const WindowColumns columns = window_columns(sim, ms);
  if (scene.measure && measurements.needs_contacts()) sim.set_observer(&measurements);
  std::optional<BallFlow> flow;
  if (scene.flow) flow.emplace(*scene.flow);
  const FlowColumns flow_cols = scene.flow ? flow_columns(*scene.flow) : FlowColumns{};
  std::uint64_t lost_warned = 0;  // balls lost that a warning has named

  const std::string h5_path = folder + "/results.h5";
  const std::string xdmf_path = folder + "/particles.xdmf";
  const std::uint64_t hash = text_hash(scene.text);
  std::unique_ptr<ResultsFile> out;
  // A run that stops on an error (a full disk) closes results.h5 quietly: the error says it once.
  struct AbandonOnError {
    std::unique_ptr<ResultsFile>& file;
    int exceptions = std::uncaught_exceptions();
    ~AbandonOnError() {
      if (std::uncaught_exceptions() > exceptions && file) file->abandon();
    }
  } abandon_on_error{out};
  if (!options.restart.empty()) {
    const RunState state = read_checkpoint(options.restart, checkpoint_shape(scene, sim, servos, ms));
    if (state.simulation.step >= scene.steps) {
      // Continuing a finished run would record its last row and window again: leave the folder as it is.
      std::printf("pressdem: %s: the run already finished (step %llu of %llu); %s is left as it is\n",
                  options.restart.c_str(), static_cast<unsigned long long>(state.simulation.step),
                  static_cast<unsigned long long>(scene.steps), folder.c_str());
      return 0;
    }
    sim.restore_state(state.simulation);
    for (std::size_t k = 0; k < servos.servos.size(); ++k) servos.servos[k].restore(state.servos[k]);
    measurements.restore(state.window, state.windows);
    if (flow) {
      flow->restore(state.flow);
      lost_warned = state.flow.totals.lost;
    }
    out = std::make_unique<ResultsFile>(ResultsFile::open_append(h5_path));
    // A run killed after its checkpoint recorded steps the continued run will record again.
    out->truncate_after(static_cast<std::int64_t>(sim.step_count()));
  } else {
    sim.initialise();
    measurements.start(sim);
    if (flow) flow->start(sim);
    out = std::make_unique<ResultsFile>(ResultsFile::create(
        h5_path, RunInfo{PRESSDEM_VERSION, PRESSDEM_GIT_COMMIT, scene.text, omp_get_max_threads(), now_iso8601()}));
    if (scene.measure) {
      const std::vector<double> edges = ms.bins.edges();
      out->write_array("/bin_edges", edges, "m");
      if (!ms.sector_area.empty()) out->write_array("/helicoid/sector_area", ms.sector_area, "m^2");
    }
    if (flow) {
      const std::vector<double> edges = scene.flow->bins.edges();
      out->write_array("/flow/bin_edges", edges, "m");
      out->write_array("/flow/bin_free_volume", scene.flow->bin_free_volume, "m^3");
    }
    record_row(*out, scene, sim, servos, calibration);
    out->flush();
  }
  for (const WallStartSettings& w : scene.wall_starts) servos.starts.emplace_back(w, sim.time());
  calibration.start(sim, servos.pistons);

  auto save = [&]() {
    out->flush();  // results.h5 holds every row up to the checkpoint's step before the checkpoint exists
    RunState state;
    state.scene_hash = hash;
    state.simulation = sim.save_state();
    for (const ServoController& s : servos.servos) state.servos.push_back(s.state());
    state.has_measurements = scene.measure;
    state.window = measurements.accumulator();
    state.windows = measurements.windows();
    state.has_flow = flow.has_value();
    if (flow) state.flow = flow->state();
    write_checkpoint(checkpoint_path(folder), state);
  };

  g_signal = 0;
  auto old_int = std::signal(SIGINT, remember_signal);
  auto old_term = std::signal(SIGTERM, remember_signal);
  const std::uint64_t start_step = sim.step_count();
  Progress progress(scene.steps, scene.config.dt, options.quiet);
  int status = 0;
  std::string guard_message;
  const OutputSettings& o = scene.output;
  while (sim.step_count() < scene.steps) {
    try {
      sim.step();
    } catch (const GuardTripped& e) {
      guard_message = e.what();
      status = 3;
      break;
    }
    const std::uint64_t step = sim.step_count();
    calibration.after_step(sim, servos.pistons);
    if (scene.measure && measurements.after_step(sim)) {
      write_window(*out, measurements.windows().back(), columns);
      out->flush();
    }
    const bool flow_window = flow && flow->after_step(sim);
    if (flow_window) {
      write_flow_window(*out, flow->windows().back(), flow_cols, !scene.measure);
      out->flush();
    }
    // Lost balls: said at the first loss, then at most once per window.
    if (flow && flow->state().totals.lost > lost_warned && (lost_warned == 0 || flow_window))
      warn_lost(flow->state().totals.lost, lost_warned, sim.time(), options.quiet);
    if (o.record_every && step % o.record_every == 0) record_row(*out, scene, sim, servos, calibration);
    if (o.snapshot_every && step % o.snapshot_every == 0) {
      out->write_snapshot(static_cast<std::int64_t>(step), sim.time(), sim.particles());
      out->flush();
      write_xdmf(xdmf_path, "results.h5", out->snapshots());
    }
    if (o.checkpoint_every && step % o.checkpoint_every == 0) save();
    if (g_signal != 0) break;
    if (!options.quiet) {
      std::string figure;
      if (flow && !flow->windows().empty()) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "out %.3g kg/h, held %zu  ", flow->windows().back().throughput,
                      sim.particles().size());
        figure = buf;
      }
      if (!servos.servos.empty()) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "servo %.0f Pa", servos.servos.front().state().pressure);
        figure += buf;
      } else if (!ms.cover_walls.empty()) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "cover %.0f Pa",
                      sim.wall_loads()[ms.cover_walls.back()].normal_force / ms.cover_areas.back());
        figure += buf;
      }
      progress.update(step, figure);
    }
  }
  progress.finish();
  if (flow && flow->state().totals.lost > lost_warned)
    warn_lost(flow->state().totals.lost, lost_warned, sim.time(), true);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  const double seconds = progress.elapsed_seconds();

  if (status == 0) save();
  if (o.record_every && sim.step_count() % o.record_every != 0 && g_signal == 0)
    record_row(*out, scene, sim, servos, calibration);
  const std::vector<CalibrationFigure> calibration_figures = calibration.finish(*out, sim);
  out->flush();
  out->close();

  std::optional<FlowSummary> flow_summary;
  if (flow) flow_summary = summarise_flow(*flow, sim);
  RunSummary summary = summarise(scene, sim, measurements, servos.servos, flow_summary ? &*flow_summary : nullptr);
  summary.steps = sim.step_count() - start_step;
  summary.wall_seconds = seconds;
  summary.threads = omp_get_max_threads();
  summary.particle_steps_per_second =
      seconds > 0 ? static_cast<double>(summary.steps) * static_cast<double>(sim.particles().size()) / seconds : 0.0;
  summary.interrupted = g_signal != 0;
  summary.calibration = calibration_figures;
  write_summary_files(folder, scene, sim, summary);
  print_summary(stdout, scene, sim, summary);
  if (!summary.no_window_reason.empty())
    std::fprintf(stderr, "pressdem: warning: %s\n", summary.no_window_reason.c_str());

  if (status == 3) {
    std::fprintf(stderr, "pressdem: stopped by a stability guard: %s\n", guard_message.c_str());
    std::fprintf(stderr, "pressdem: results up to the stop are in %s\n", folder.c_str());
  } else if (g_signal != 0) {
    std::fprintf(stderr, "pressdem: interrupted at step %llu; checkpoint %s; continue with --restart\n",
                 static_cast<unsigned long long>(sim.step_count()), checkpoint_path(folder).c_str());
    status = 128 + g_signal;
  } else if (o.plots) {
    draw_plots(folder);
  }
  if (summary_out) *summary_out = summary;
  return status;
}

}  // namespace pressdem
