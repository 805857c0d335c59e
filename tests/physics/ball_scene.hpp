#pragma once
/// Small scenes shared by the analytic physics tests: the reference 7 mm ball of the oil-press study
/// (tests/support/reference_ball.hpp) on a plane or against another ball, with an energy-ledger
/// watcher.
#include <algorithm>
#include <cmath>
#include <vector>

#include <omp.h>

#include "core/particle_store.hpp"
#include "geometry/wall.hpp"
#include "physics/simulation.hpp"
#include "tests/support/reference_ball.hpp"

namespace pressdem::test {

using test_support::kDensity;
using test_support::kInertia;
using test_support::kMass;
using test_support::kRadius;
using test_support::kStiffness;

/// One or two balls gain nothing from threads, and on a loaded machine idle OpenMP threads cost more
/// than the work: the single-ball tests run on one thread.
inline void single_thread() { omp_set_num_threads(1); }

/// Undamped, gravity-free, kn = ks = 2000 N/m, friction mu, dt = 1e-6 s (dt_crit / 226 against a wall).
inline SimulationConfig base_config(double friction = 0.1) {
  SimulationConfig c;
  LinearContactLaw law;
  law.kn = kStiffness;
  law.ks = kStiffness;
  law.friction = friction;
  c.particle_contact = law;
  c.wall_contact = law;
  c.damping = DampingModel::none;
  c.local_damping = 0.0;
  c.gravity = Vec3::Zero();
  c.dt = 1e-6;
  c.guards.max_energy_residual = 0.5;  // the tests measure the residual themselves (LedgerWatch)
  return c;
}

/// The bed tests' settling configuration: base_config with gravity, local damping 0.14, dt = 1e-5 s,
/// a 1 mm skin and a re-sort every resort_every_steps steps.
inline SimulationConfig settling_bed_config(double friction, int resort_every_steps) {
  SimulationConfig c = base_config(friction);
  c.gravity = Vec3(0.0, 0.0, -9.81);
  c.damping = DampingModel::local;
  c.local_damping = 0.14;
  c.dt = 1e-5;
  c.skin = 0.001;
  c.resort_every_steps = resort_every_steps;
  return c;
}

/// The plane z = 0, free side z > 0.
inline Wall floor_plane() {
  Wall w;
  w.name = "floor";
  w.shape = Plane{Vec3::Zero(), Vec3::UnitZ()};
  return w;
}

/// Six planes bounding the box [0, lx] x [0, ly] x [0, lz] (m), free sides inward.
inline std::vector<Wall> box_walls(double lx, double ly, double lz) {
  auto plane = [](const char* name, const Vec3& point, const Vec3& normal) {
    Wall w;
    w.name = name;
    w.shape = Plane{point, normal};
    return w;
  };
  return {plane("x_low", Vec3::Zero(), Vec3::UnitX()), plane("x_high", Vec3(lx, 0, 0), -Vec3::UnitX()),
          plane("y_low", Vec3::Zero(), Vec3::UnitY()), plane("y_high", Vec3(0, ly, 0), -Vec3::UnitY()),
          plane("floor", Vec3::Zero(), Vec3::UnitZ()), plane("lid", Vec3(0, 0, lz), -Vec3::UnitZ())};
}

/// Largest |ledger residual| / reference energy seen over a run.
struct LedgerWatch {
  double reference = 0.0;  ///< J
  double worst = 0.0;      ///< -
  void observe(const Simulation& s) { worst = std::max(worst, std::abs(s.ledger().residual()) / reference); }
};

/// Times the contact and the normal velocities of one collision. gap(sim) < 0 while in contact; the
/// contact time is measured between the crossings of gap = 0 of the free flight lines before and after
/// (linear interpolation, exact for free flight). per_step(sim) is called after every step.
struct Collision {
  double t_in = -1.0, t_out = -1.0;
  double contact_time() const { return t_out - t_in; }
  std::uint64_t steps_in_contact = 0;
};

template <class Gap, class PerStep>
Collision collide(Simulation& sim, Gap&& gap, PerStep&& per_step, std::uint64_t max_steps = 100000,
                  int steps_after = 20) {
  Collision c;
  sim.initialise();
  const double dt = sim.config().dt;
  double g_prev = gap(sim);
  double t_prev = sim.time();
  int after = -1;
  for (std::uint64_t k = 0; k < max_steps && after != 0; ++k) {
    sim.step();
    per_step(sim);
    const double g = gap(sim);
    if (g < 0.0) ++c.steps_in_contact;
    if (c.t_in < 0.0 && g_prev >= 0.0 && g < 0.0) c.t_in = t_prev + dt * g_prev / (g_prev - g);
    if (c.t_in >= 0.0 && c.t_out < 0.0 && g_prev < 0.0 && g >= 0.0) {
      c.t_out = t_prev + dt * (-g_prev) / (g - g_prev);
      after = steps_after;
    }
    if (after > 0) --after;
    g_prev = g;
    t_prev = sim.time();
  }
  return c;
}

}  // namespace pressdem::test
