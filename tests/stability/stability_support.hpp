#pragma once
/// Shared pieces of the stability tests (tests/stability, label `stability`): the reference ball of
/// the oil-press study, small scenes, and a bounded run that either finishes a fixed number of steps
/// or is stopped by a stability guard (physics/guards.hpp), recording what every test asserts on:
/// the ledger's relative residual, non-finite state, and whether the balls stayed in their container.
///
/// Every run is bounded in steps; nothing here loops on a physical condition alone.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "core/particle_store.hpp"
#include "geometry/wall.hpp"
#include "physics/guards.hpp"
#include "physics/simulation.hpp"
#include "tests/support/reference_ball.hpp"

namespace pressdem::stability {

using test_support::kDensity;
using test_support::kMass;
using test_support::kRadius;
using test_support::kStiffness;
inline constexpr double kPitch = 0.050;       ///< m, OKB-1 inaugurator section
inline constexpr double kRoot = 0.015;        ///< m, shaft / thread root
inline constexpr double kTip = 0.030;         ///< m, thread tip = casing radius
inline constexpr int kLeft = -1;              ///< left-handed: +omega conveys toward +z

/// The stability set must fit two shared cores: one OpenMP thread.
inline void single_thread() { omp_set_num_threads(1); }

/// Table 1 material with local damping 0.14, gravity along -y (the press axis z horizontal).
inline SimulationConfig reference_config() {
  SimulationConfig c;
  LinearContactLaw law;
  law.kn = kStiffness;
  law.ks = kStiffness;
  law.friction = 0.1;
  c.particle_contact = law;
  c.wall_contact = law;
  c.damping = DampingModel::local;
  c.local_damping = 0.14;
  c.gravity = Vec3(0.0, -9.81, 0.0);
  return c;
}

inline Wall plane_wall(const std::string& name, const Vec3& origin, const Vec3& normal) {
  Wall w;
  w.name = name;
  w.shape = Plane{origin, normal.normalized()};
  return w;
}

/// One-section worm wall (left-handed, reference pitch, root and tip) over [0, length].
inline Wall worm_wall(double length, double thickness_angle, double angular_velocity = 0.0,
                      const std::string& name = "worm") {
  WormSpec spec;
  spec.z_start = 0.0;
  spec.tip_radius = kTip;
  WormSection s;
  s.length = length;
  s.pitch = kPitch;
  s.thickness_angle = thickness_angle;
  s.root_radius = kRoot;
  s.hand = kLeft;
  spec.sections = {s};
  Wall w;
  w.name = name;
  w.shape = Worm(spec);
  w.motion.angular_velocity = angular_velocity;
  return w;
}

inline const Worm& worm_of(const Wall& w) { return std::get<Worm>(w.shape); }

/// Whether world point x lies in the thread material of the worm wall at its current pose.
inline bool inside_thread(const Wall& worm, const Vec3& x) {
  return worm_of(worm).contains(worm.motion.to_body(x));
}

/// What a bounded run did.
struct Outcome {
  std::uint64_t steps = 0;          ///< steps completed (the tripping step included)
  bool tripped = false;             ///< a stop guard threw GuardTripped
  std::string guard;                ///< its what()
  double worst_residual = 0.0;      ///< largest ledger relative residual seen (-)
  double final_residual = 0.0;      ///< at the end (-)
  double worst_overlap = 0.0;       ///< largest max_overlap_fraction() seen (-)
  bool finite = true;               ///< positions, velocities and spins finite at the end
  std::string escaped;              ///< first particle found outside its container, if any
  std::string describe() const {
    std::ostringstream s;
    s << steps << " steps, " << (tripped ? "stopped by the guard: " + guard : std::string("not stopped"))
      << "; worst relative residual " << worst_residual << ", final " << final_residual << ", worst overlap "
      << worst_overlap << " R, finite " << finite << (escaped.empty() ? "" : ", escaped: " + escaped);
    return s.str();
  }
};

/// With PRESSDEM_STABILITY_REPORT set in the environment, prints one line per run (what happened,
/// residuals, overlaps, the guard's message): the numbers the stability notes quote.
inline void report(const std::string& what, const std::string& outcome) {
  if (std::getenv("PRESSDEM_STABILITY_REPORT")) std::printf("[stability] %s: %s\n", what.c_str(), outcome.c_str());
}

inline bool state_finite(const ParticleStore& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() || !p.omega[i].allFinite()) return false;
  return true;
}

/// Runs at most `steps` steps; `inside(sim)` returns "" while the particles are where they belong,
/// else a description (checked every `check_every` steps and at the end). A GuardTripped ends the run.
inline Outcome run_bounded(Simulation& sim, std::uint64_t steps,
                           const std::function<std::string(const Simulation&)>& inside = {},
                           std::uint64_t check_every = 100) {
  Outcome o;
  sim.initialise();
  try {
    for (std::uint64_t k = 0; k < steps; ++k) {
      sim.step();
      o.worst_residual = std::max(o.worst_residual, sim.ledger().relative_residual());
      o.worst_overlap = std::max(o.worst_overlap, sim.max_overlap_fraction());
      if (inside && o.escaped.empty() && (k + 1) % check_every == 0) o.escaped = inside(sim);
    }
  } catch (const GuardTripped& e) {
    o.tripped = true;
    o.guard = e.what();
    // The tripping step completed its bookkeeping before the guard threw.
    o.worst_residual = std::max(o.worst_residual, sim.ledger().relative_residual());
    o.worst_overlap = std::max(o.worst_overlap, sim.max_overlap_fraction());
  }
  o.steps = sim.step_count();
  o.final_residual = sim.ledger().relative_residual();
  o.finite = state_finite(sim.particles());
  if (inside && o.escaped.empty()) o.escaped = inside(sim);
  return o;
}

inline std::string describe_particle(const ParticleStore& p, std::size_t i) {
  std::ostringstream s;
  s << "particle " << p.id[i] << " at (" << p.position[i].x() << ", " << p.position[i].y() << ", "
    << p.position[i].z() << ")";
  return s.str();
}

/// Container check of a press: every centre within the casing radius and between the two covers.
inline std::function<std::string(const Simulation&)> inside_press(double radius, double z_min, double z_max) {
  return [=](const Simulation& sim) -> std::string {
    const ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.position[i];
      if (!(std::hypot(x.x(), x.y()) < radius && x.z() > z_min && x.z() < z_max)) return describe_particle(p, i);
    }
    return "";
  };
}

/// Container check of an axis-aligned box [lo, hi].
inline std::function<std::string(const Simulation&)> inside_box(const Vec3& lo, const Vec3& hi) {
  return [=](const Simulation& sim) -> std::string {
    const ParticleStore& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.position[i];
      if (!((x.array() > lo.array()).all() && (x.array() < hi.array()).all())) return describe_particle(p, i);
    }
    return "";
  };
}

/// Centres found inside the worm's thread material (at its current pose), or "".
inline std::string centres_in_thread(const Simulation& sim, const Wall& worm) {
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (inside_thread(worm, p.position[i])) return describe_particle(p, i);
  return "";
}

inline bool contains(const std::string& text, const std::string& word) { return text.find(word) != std::string::npos; }

}  // namespace pressdem::stability

/// INFO(message) that also goes through report() under the current test case's name.
#define STABILITY_INFO(message)                                                                        \
  ::pressdem::stability::report(::Catch::getResultCapture().getCurrentTestName(),                      \
                                [&] {                                                                  \
                                  std::ostringstream stability_info_;                                  \
                                  stability_info_ << message;                                          \
                                  return stability_info_.str();                                        \
                                }());                                                                  \
  INFO(message)
