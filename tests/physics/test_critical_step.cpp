/// The limit of one contact alone: central differences are stable for every contact mode while w dt < 2.
/// For a ball on a wall the stiffest mode is the sticking tangential spring coupled to rotation,
/// 1/m_eff = 1/m + R^2/I = 3.5/m, so the limit is 2 / sqrt(3.5 ks / m) (ARCHITECTURE.md "Time step";
/// O'Sullivan & Bray 2004 for the rotational contribution). Just below it the run stays bounded; just
/// above it the guards stop the run and say so. The scene's dt_crit is the packed-bed bound below it.
#include <cmath>
#include <iomanip>
#include <string>

#include <catch2/catch.hpp>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

/// A ball on the floor under gravity with a tangential velocity (tangential-rotational mode excited) and,
/// when normal_excitation > 0, an overlap of (1 + normal_excitation) times the static one (normal mode
/// excited); mu = 10, so the contact sticks.
Simulation excited_ball(double dt_fraction, double max_energy_residual, double normal_excitation,
                        GuardAction action = GuardAction::stop) {
  SimulationConfig config = base_config(10.0);
  config.gravity = Vec3(0.0, 0.0, -9.81);
  config.guards.max_energy_residual = max_energy_residual;
  config.guards.action = action;
  const double static_overlap = kMass * 9.81 / kStiffness;
  ParticleStore p;
  p.add(Vec3(0.0, 0.0, kRadius - (1.0 + normal_excitation) * static_overlap), Vec3(1e-3, 0.0, 0.0), kRadius,
        kDensity);
  config.dt = dt_fraction * scene_single_contact_dt(config, p, 1);  // set directly: no scene refusal involved
  return Simulation(config, p, {floor_plane()});
}

struct Bounds {
  double e0 = 0.0, worst_energy = 0.0, worst_speed = 0.0, worst_overlap = 0.0;
  bool slid = false;
  std::string guard;  ///< message of a stop guard, if one tripped
};

Bounds run_bounded(Simulation& sim, int steps) {
  Bounds b;
  sim.initialise();
  b.e0 = sim.ledger().mechanical();
  try {
    for (int k = 0; k < steps; ++k) {
      sim.step();
      const EnergyLedger& l = sim.ledger();
      b.worst_energy = std::max(b.worst_energy, l.mechanical() - l.gravity_work);
      b.worst_speed = std::max(b.worst_speed, sim.particles().velocity[0].norm());
      b.worst_overlap = std::max(b.worst_overlap, sim.max_overlap_fraction());
      b.slid = b.slid || l.slip > 0.0;
    }
  } catch (const GuardTripped& e) {
    b.guard = e.what();
  }
  return b;
}

}  // namespace

TEST_CASE("the one-contact limit of a ball on a wall is 2 / sqrt(3.5 ks / m), dt_crit that / sqrt(12)",
          "[physics][stability]") {
  single_thread();
  const Simulation sim = excited_ball(1.0, 0.05, 0.0);
  const double single = sim.config().dt;  // 1.0 of the one-contact limit
  CHECK(single == Approx(2.0 / std::sqrt(3.5 * kStiffness / kMass)).epsilon(1e-12));
  CHECK(single == Approx(2.2653e-4).epsilon(1e-4));
  // Equal balls: 12 bodies can touch one at once (core/time_step.hpp, max_touching_partners).
  CHECK(sim.critical_dt() == Approx(single / std::sqrt(12.0)).epsilon(1e-12));
}

TEST_CASE("0.98 of the one-contact limit stays bounded with the contact sticking", "[physics][stability]") {
  single_thread();
  const int steps = 50000;  // 11 s, ~4000 periods of the normal mode
  // 0.5: the overlap swings between 0.5 and 1.5 times the static one, so the normal force never
  // vanishes and the contact sticks throughout (the premise of the linear stability limit)
  const double normal_excitation = GENERATE(0.5, 0.0);
  INFO(std::setprecision(8) << "normal excitation " << normal_excitation << " x the static overlap");
  {
    SECTION("the scheme: energy, speed and overlap stay bounded (guards only warn)") {
      Simulation sim = excited_ball(0.98, 1e6, normal_excitation, GuardAction::warn);
      const Bounds b = run_bounded(sim, steps);
      INFO(std::setprecision(8) << "dt " << sim.config().dt << " s; max (mechanical - gravity work) " << b.worst_energy << " J vs initial "
                 << b.e0 << " J; max speed " << b.worst_speed << " m/s; max overlap " << b.worst_overlap
                 << " of R; final relative residual " << sim.ledger().relative_residual());
      CHECK(sim.step_count() == steps);
      CHECK(!b.slid);                          // the tangential mode really stuck all along
      CHECK(b.worst_energy < 1.01 * b.e0);     // no growth
      CHECK(b.worst_speed < 0.01);             // started at 1e-3 m/s tangential + the normal mode
      CHECK(b.worst_overlap < 0.01);           // static overlap 1.3e-4 R
      CHECK(sim.ledger().relative_residual() < 1e-3);
    }
    SECTION("no stop guard trips (a large residual limit leaves only the instability detectors)") {
      Simulation sim = excited_ball(0.98, 1e6, normal_excitation);
      const Bounds b = run_bounded(sim, steps);
      INFO(std::setprecision(8) << "guard: " << b.guard);
      CHECK(b.guard.empty());
      CHECK(sim.step_count() == steps);
    }
  }
}

TEST_CASE("1.05 of the one-contact limit is stopped by a guard naming dt_crit and a suggested dt", "[physics][stability]") {
  single_thread();
  for (const double normal_excitation : {0.5, 0.0}) {
    for (const double residual_limit : {1e6, 0.05}) {
      INFO(std::setprecision(8) << "normal excitation " << normal_excitation << ", guards.max_energy_residual = " << residual_limit);
      Simulation sim = excited_ball(1.05, residual_limit, normal_excitation);
      const Bounds b = run_bounded(sim, 20000);
      INFO(std::setprecision(8) << "stopped at step " << sim.step_count() << ": " << b.guard);
      REQUIRE(!b.guard.empty());
      CHECK(b.guard.find("dt_crit") != std::string::npos);
      CHECK(b.guard.find("suggested dt") != std::string::npos);
      CHECK(sim.step_count() < 1000);  // the unstable mode grows by a factor ~1.9 per step
    }
  }
}

TEST_CASE("no guard trips at the apex of a free flight", "[physics][stability]") {
  single_thread();
  // A ball thrown upward under gravity, no contacts at all: nothing is unstable. The time-centred kinetic
  // energy 1/2 m (v^2 - dt^2/4 g^2) is slightly negative around the apex (v -> 0), which is no sign of
  // instability: the central-difference invariant of a body force is 1/2 m v(n-1/2).v(n+1/2) + potential.
  SimulationConfig config = base_config();
  config.gravity = Vec3(0.0, 0.0, -9.81);
  config.dt = 1e-5;
  config.guards.max_energy_residual = 0.05;
  ParticleStore p;
  p.add(Vec3(0.0, 0.0, 1.0), Vec3(0.0, 0.0, 0.1), kRadius, kDensity);
  Simulation sim(config, p, {});
  std::string guard;
  try {
    sim.run(3000);  // apex at t = v / g = 0.0102 s, step 1019
  } catch (const GuardTripped& e) {
    guard = e.what();
  }
  INFO(std::setprecision(8) << "guard: " << guard);
  CHECK(guard.empty());
  CHECK(sim.step_count() == 3000);
}

TEST_CASE("investigation: 0.98 of the one-contact limit with the normal force vanishing each period", "[.][investigation]") {
  // Not part of the suite (hidden tag): with an overlap swinging between 0 and twice the static one the
  // Coulomb cap mu Fn collapses at the top of every normal period; at w dt = 1.96 the sticking spring
  // reverses within a step, the cap truncates it and the contact law books negative slip work, and the
  // tangential energy grows. Kept to reproduce the numbers quoted in the issue notes.
  single_thread();
  Simulation sim = excited_ball(0.98, 1e6, 1.0, GuardAction::warn);
  const Bounds b = run_bounded(sim, 50000);
  WARN("max (mechanical - gravity work) / initial = " << b.worst_energy / b.e0 << ", slip " << sim.ledger().slip
                                                      << " J, max speed " << b.worst_speed << " m/s");
}
