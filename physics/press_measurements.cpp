#include "physics/press_measurements.hpp"

#include <cmath>
#include <numbers>

#include "physics/helicoid_sectors.hpp"

namespace pressdem {

PressMeasurements::PressMeasurements(MeasurementSettings settings) : settings_(std::move(settings)) {
  bins_ = settings_.bins.count();
  sectors_ = static_cast<int>(settings_.sector_area.size());
  const std::size_t used = 2 * static_cast<std::size_t>(bins_) + 2 * static_cast<std::size_t>(sectors_);
  stride_ = (used + 7) / 8 * 8 + 8;  // whole cache lines plus one spare: no false sharing
}

bool PressMeasurements::needs_contacts() const noexcept {
  return settings_.casing_pressure || settings_.heat || settings_.helicoid_wall >= 0;
}

void PressMeasurements::begin_step(int lanes) {
  if (lanes != lanes_) {
    lanes_ = lanes;
    lane_buffers_.assign(stride_ * static_cast<std::size_t>(lanes), 0.0);
  }
}

void PressMeasurements::on_pair(int lane, const PairContactEvent& e) {
  if (!settings_.heat || e.slip_energy == 0.0) return;
  double* buf = lane_buffers_.data() + stride_ * lane;
  buf[bins_ + settings_.bins.bin_of(e.point.z())] += e.slip_energy;
}

void PressMeasurements::on_pairs(int lane, const PairContactBatch& b) {
  if (!settings_.heat) return;
  double* heat = lane_buffers_.data() + stride_ * lane + bins_;
  // Pairs in storage order lie mostly in one bin after another: the bin's sum stays in a register
  // while the bin does not change, adding in the same order as one += per pair would. A sticking
  // pair adds its zero (no branch on it: half the pairs of a pressed bed stick, at random).
  int bin = -1;
  double sum = 0.0;
  for (int k = 0; k < b.count; ++k) {
    const double z = b.position[b.i[k]].z() - b.arm_i[k] * b.nz[k];  // the z of event(k).point
    const int here = settings_.bins.bin_of(z, bins_);
    if (here != bin) {
      if (bin >= 0) heat[bin] = sum;
      bin = here;
      sum = heat[bin];
    }
    sum += b.slip_energy[k];
  }
  if (bin >= 0) heat[bin] = sum;
}

void PressMeasurements::on_wall(int lane, const WallContactEvent& e) {
  double* buf = lane_buffers_.data() + stride_ * lane;
  const int bin = settings_.bins.bin_of(e.point.z());
  if (settings_.heat) buf[bins_ + bin] += e.slip_energy;
  if (settings_.casing_pressure && e.wall == settings_.casing_wall) buf[bin] += e.normal_force;
  if (e.wall == settings_.helicoid_wall && e.feature == settings_.helicoid_front_feature && sectors_ > 0) {
    const int s = helicoid_sector(e.turn_angle, sectors_ / kSectorsPerTurn);
    if (s >= 0) {
      buf[2 * bins_ + s] += e.normal_force;
      buf[2 * bins_ + sectors_ + s] += e.slip_energy;
    }
  }
}

void PressMeasurements::end_step(double) {
  for (int lane = 0; lane < lanes_; ++lane) {
    double* buf = lane_buffers_.data() + stride_ * lane;
    for (int b = 0; b < bins_; ++b) {
      acc_.casing_force[b] += buf[b];
      acc_.heat[b] += buf[bins_ + b];
    }
    for (int s = 0; s < sectors_; ++s) {
      acc_.sector_force[s] += buf[2 * bins_ + s];
      acc_.sector_heat[s] += buf[2 * bins_ + sectors_ + s];
    }
    std::fill(buf, buf + stride_, 0.0);
  }
}

void PressMeasurements::reset_accumulator(const Simulation& sim) {
  acc_ = WindowAccumulator{};
  acc_.step_begin = sim.step_count();
  acc_.time_begin = sim.time();
  acc_.slip_begin = sim.ledger().slip;
  acc_.cover_force.assign(settings_.cover_walls.size(), 0.0);
  acc_.casing_force.assign(bins_, 0.0);
  acc_.heat.assign(bins_, 0.0);
  acc_.sector_force.assign(sectors_, 0.0);
  acc_.sector_heat.assign(sectors_, 0.0);
}

void PressMeasurements::start(const Simulation& sim) {
  reset_accumulator(sim);
  windows_.clear();
}

void PressMeasurements::restore(const WindowAccumulator& acc, std::vector<WindowResult> windows) {
  acc_ = acc;
  windows_ = std::move(windows);
}

bool PressMeasurements::after_step(const Simulation& sim) {
  const auto& loads = sim.wall_loads();
  for (std::size_t c = 0; c < settings_.cover_walls.size(); ++c)
    acc_.cover_force[c] += loads[settings_.cover_walls[c]].normal_force;
  for (int w : settings_.shaft_walls) {
    acc_.torque += loads[w].torque.z();
    acc_.power += loads[w].power;
  }
  ++acc_.steps;
  if (acc_.steps < settings_.window_steps) return false;

  WindowResult r;
  const double steps = static_cast<double>(acc_.steps);
  r.step_begin = acc_.step_begin;
  r.step_end = sim.step_count();
  r.time_begin = acc_.time_begin;
  r.time_end = sim.time();
  const double duration = r.time_end - r.time_begin;
  for (std::size_t c = 0; c < acc_.cover_force.size(); ++c)
    r.cover_pressure.push_back(acc_.cover_force[c] / steps / settings_.cover_areas[c]);
  const std::vector<double> edges = settings_.bins.edges();
  for (int b = 0; b < bins_; ++b) {
    const double area = 2.0 * std::numbers::pi * settings_.casing_radius * (edges[b + 1] - edges[b]);
    if (settings_.casing_pressure) r.casing_pressure.push_back(acc_.casing_force[b] / steps / area);
    if (settings_.heat) r.heat_rate.push_back(acc_.heat[b] / duration);
    r.heat_energy += acc_.heat[b];
  }
  for (int s = 0; s < sectors_; ++s) {
    r.sector_pressure.push_back(acc_.sector_force[s] / steps / settings_.sector_area[s]);
    r.sector_heat_flux.push_back(acc_.sector_heat[s] / duration / settings_.sector_area[s]);
  }
  r.shaft_torque = acc_.torque / steps;
  r.shaft_power = acc_.power / steps;
  r.slip_energy = sim.ledger().slip - acc_.slip_begin;
  r.ledger = sim.ledger();
  windows_.push_back(std::move(r));
  reset_accumulator(sim);
  return true;
}

MeanSpread mean_spread(const std::vector<double>& values) {
  MeanSpread m;
  if (values.empty()) return m;
  for (double v : values) m.mean += v;
  m.mean /= static_cast<double>(values.size());
  if (values.size() > 1) {
    double s = 0.0;
    for (double v : values) s += (v - m.mean) * (v - m.mean);
    m.spread = std::sqrt(s / static_cast<double>(values.size() - 1));
  }
  return m;
}

}  // namespace pressdem
