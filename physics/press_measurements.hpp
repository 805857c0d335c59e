#pragma once
/// The measurements of the press study (reference paper, section 2.6), accumulated over windows:
/// cover pressures, casing pressure per axial bin, frictional heat rate per axial segment,
/// pressure and heat flux on sectors of the worm's front helicoid face, shaft torque and power,
/// and the energy ledger per window.
#include <cstdint>
#include <vector>

#include "physics/axial_bins.hpp"
#include "physics/contact_observer.hpp"
#include "physics/simulation.hpp"

namespace pressdem {

struct MeasurementSettings {
  std::uint64_t window_steps = 20000;       ///< steps per averaging window
  AxialBins bins;                           ///< axial bins for casing pressure and heat
  bool casing_pressure = false;             ///< measure pressure on the casing per bin
  bool heat = false;                        ///< measure slip heat per axial segment
  int casing_wall = -1;                     ///< wall index of the casing
  double casing_radius = 0.0;               ///< m
  std::vector<int> cover_walls;             ///< covers whose pressure is recorded
  std::vector<double> cover_areas;          ///< m^2, one per cover
  std::vector<int> shaft_walls;             ///< walls turning with the shaft (worm, shaft): torque, power
  /// Helicoid sectors: wall index of the worm, face feature of its front face, and the areas (m^2) of
  /// the sectors of the measured turns (six per turn, physics/helicoid_sectors.hpp); a front-face
  /// contact's sector comes from its turn angle (WallContactEvent::turn_angle).
  int helicoid_wall = -1;
  int helicoid_front_feature = 0;
  std::vector<double> sector_area;
};

/// Results of one window. Pressures are time averages over the window's steps.
struct WindowResult {
  std::uint64_t step_begin = 0, step_end = 0;  ///< steps (begin exclusive: the window covers steps begin+1..end)
  double time_begin = 0.0, time_end = 0.0;     ///< s
  std::vector<double> cover_pressure;          ///< Pa, per cover
  std::vector<double> casing_pressure;         ///< Pa, per bin
  std::vector<double> heat_rate;               ///< W, per axial segment
  std::vector<double> sector_pressure;         ///< Pa, per helicoid sector
  std::vector<double> sector_heat_flux;        ///< W/m^2, per helicoid sector
  double shaft_torque = 0.0;                   ///< mean axial torque the particles put on the shaft walls (N m)
  double shaft_power = 0.0;                    ///< mean power the shaft walls put into the particles (W)
  double slip_energy = 0.0;                    ///< ledger slip dissipation within the window (J)
  double heat_energy = 0.0;                    ///< sum of the segment heat within the window (J)
  EnergyLedger ledger;                         ///< ledger at the window's end
};

/// Partial sums of the window in progress (part of the run state for checkpoints).
struct WindowAccumulator {
  std::uint64_t steps = 0, step_begin = 0;
  double time_begin = 0.0, slip_begin = 0.0;
  std::vector<double> cover_force, casing_force, heat, sector_force, sector_heat;  ///< N*steps or J
  double torque = 0.0, power = 0.0;                                              ///< N m*steps, W*steps
};

class PressMeasurements : public ContactObserver {
 public:
  explicit PressMeasurements(MeasurementSettings settings);

  void begin_step(int lanes) override;
  void on_pair(int lane, const PairContactEvent& e) override;
  void on_pairs(int lane, const PairContactBatch& batch) override;
  void on_wall(int lane, const WallContactEvent& e) override;
  void end_step(double dt) override;

  /// Adds the wall loads of the step just taken; closes the window when it is full.
  /// Returns true when a window was closed (then windows().back() is it).
  bool after_step(const Simulation& sim);

  const MeasurementSettings& settings() const noexcept { return settings_; }
  const std::vector<WindowResult>& windows() const noexcept { return windows_; }
  const WindowAccumulator& accumulator() const noexcept { return acc_; }
  void restore(const WindowAccumulator& acc, std::vector<WindowResult> windows);
  /// Starts the first window at the simulation's current step.
  void start(const Simulation& sim);
  /// True when the scene asks for per-contact data (casing, heat or helicoid).
  bool needs_contacts() const noexcept;

 private:
  void reset_accumulator(const Simulation& sim);
  MeasurementSettings settings_;
  int bins_ = 0, sectors_ = 0;
  std::size_t stride_ = 0;                    ///< doubles per lane buffer
  std::vector<double> lane_buffers_;          ///< [lane][casing bins | heat bins | sector force | sector heat]
  int lanes_ = 0;
  WindowAccumulator acc_;
  std::vector<WindowResult> windows_;
};

/// Mean and sample standard deviation over windows of one entry.
struct MeanSpread {
  double mean = 0.0, spread = 0.0;
};
MeanSpread mean_spread(const std::vector<double>& values);

}  // namespace pressdem
