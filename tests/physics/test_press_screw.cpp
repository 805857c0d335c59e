/// The worm as a screw: the reference ball held on a frictionless axial rail (it may only move along
/// z, and may not spin) rests by gravity (along -z here) on the front face of the worm turning at
/// pi rad/s (pitch 50 mm, left-handed, beta = 90 deg: the reference thread of ARCHITECTURE.md §4).
/// Checks the conveying speed (kinematics of the helicoid) and the driving torque (the power-screw
/// relation of a square thread).
///
/// The rail is imposed after every step by zeroing the x and y components of the ball's velocity and
/// of its stored force (the force the next half-kick uses), and its angular velocity and torque: the
/// rail takes whatever lateral force and torque the worm exerts and, since the ball does not move
/// across it, does no work.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <numbers>

#include <catch2/catch.hpp>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;
using std::numbers::pi;

namespace {

constexpr double kPitch = 0.050;  ///< m
constexpr int kHand = -1;         ///< left-handed: +omega conveys toward +z (thread_solid.hpp)
constexpr double kOmega = pi;     ///< rad/s, Table 1
const double kC = kPitch / (2.0 * pi);

Wall turning_worm() {
  WormSpec spec;
  spec.z_start = 0.0;
  spec.tip_radius = 0.030;
  WormSection s;
  s.length = 0.300;
  s.pitch = kPitch;
  s.thickness_angle = pi / 2;
  s.root_radius = 0.015;
  s.hand = kHand;
  spec.sections = {s};
  Wall w;
  w.name = "worm";
  w.shape = Worm(spec);
  w.motion.angular_velocity = kOmega;
  return w;
}

/// Analytic unit normal of the front face at world point q: (h c sin t, -h c cos t, rho) normalised
/// (see test_press_helicoid_impact.cpp).
Vec3 helicoid_normal(const Vec3& q) {
  const double t = std::atan2(q.y(), q.x());
  const double rho = std::hypot(q.x(), q.y());
  return Vec3(kHand * kC * std::sin(t), -kHand * kC * std::cos(t), rho).normalized();
}

struct WormContact : ContactObserver {
  double rho_sum = 0.0;
  long events = 0, other_features = 0;
  bool record = false;
  void begin_step(int) override {}
  void on_pair(int, const PairContactEvent&) override {}
  void on_wall(int, const WallContactEvent& e) override {
    if (!record) return;
    if (e.feature != 0) ++other_features;
    rho_sum += std::hypot(e.point.x(), e.point.y());
    ++events;
  }
  void end_step(double) override {}
};

struct RailRun {
  double axial_speed = 0;        ///< m/s, mean over the window
  double torque = 0;             ///< mean wall_loads()[worm].torque.z() over the window (N m)
  double axial_force = 0;        ///< mean wall_loads()[worm].force.z() over the window (N)
  double contact_rho = 0;        ///< mean radius of the contact point (m)
  double worst_power_mismatch = 0;  ///< max |power + omega torque.z| / |omega torque.z|
  long steps_without_contact = 0;
  long other_features = 0;
};

/// The ball starts touching the front face at world angle t0 with its contact point at radius rho;
/// it is left `settle` s to lose the impact of the face reaching it, then measured for `window` s.
RailRun run_on_rail(double rho, double mu, double settle, double window) {
  SimulationConfig config = base_config(mu);
  // Contact dashpots (ratio 0.3, e = 0.37) kill the start-up bounce and are silent in steady sliding
  // (normal velocity 0; the shear dashpot is off while the Coulomb cap holds). The reference local
  // damping cannot do it: it acts on the absolute velocity, whose z component stays at +0.025 m/s
  // while the ball rides the face, so -a |F_z| sign(v_z) never changes sign with the oscillation and
  // does not damp it (the ball keeps bouncing, the mean load exceeds m g by the damping force).
  config.damping = DampingModel::viscous;
  config.wall_contact.viscous_ratio = 0.3;
  config.gravity = Vec3(0, 0, -9.81);
  config.dt = 2e-5;                      // dt_crit against a wall 1.7e-4 s with the dashpots
  config.guards.max_energy_residual = 1e9;  // the rail takes energy out of the ledger's view
  const double t0 = 0.4;
  const double z_face = kHand * kC * t0 + 2 * kPitch;  // the front face at t0 on the third turn (worm angle 0)
  const Vec3 q(rho * std::cos(t0), rho * std::sin(t0), z_face);
  ParticleStore p;
  p.add(q + kRadius * helicoid_normal(q), Vec3::Zero(), kRadius, kDensity);
  Simulation sim(config, p, {turning_worm()});
  WormContact obs;
  sim.set_observer(&obs);
  sim.initialise();
  auto rail = [](Simulation& s) {
    ParticleStore& b = s.particles();
    b.velocity[0].x() = b.velocity[0].y() = 0.0;
    b.force[0].x() = b.force[0].y() = 0.0;
    b.omega[0].setZero();
    b.torque[0].setZero();
  };
  rail(sim);
  const auto settle_steps = static_cast<long>(std::lround(settle / config.dt));
  const auto window_steps = static_cast<long>(std::lround(window / config.dt));
  for (long k = 0; k < settle_steps; ++k) {
    sim.step();
    rail(sim);
  }
  RailRun r;
  const double z0 = sim.particles().position[0].z(), time0 = sim.time();
  obs.record = true;
  for (long k = 0; k < window_steps; ++k) {
    sim.step();
    rail(sim);
    const WallLoad& load = sim.wall_loads()[0];
    if (load.contacts == 0) ++r.steps_without_contact;
    r.torque += load.torque.z();
    r.axial_force += load.force.z();
    const double expected_power = -kOmega * load.torque.z();
    if (load.contacts > 0)
      r.worst_power_mismatch =
          std::max(r.worst_power_mismatch, std::abs(load.power - expected_power) / std::abs(expected_power));
  }
  r.axial_speed = (sim.particles().position[0].z() - z0) / (sim.time() - time0);
  r.torque /= window_steps;
  r.axial_force /= window_steps;
  r.contact_rho = obs.events > 0 ? obs.rho_sum / obs.events : 0.0;
  r.other_features = obs.other_features;
  return r;
}

}  // namespace

TEST_CASE("conveying: a ball kept from turning rides the worm at pitch x revolutions per second",
          "[physics][press][screw]") {
  single_thread();
  // Kinematics of the helicoid (thread_solid.hpp): at a fixed world angle the front face moves
  // axially at -h c omega. A ball that stays on the face and does not turn with the worm is carried
  // at that speed: pitch * omega / 2 pi = 0.05 m * 0.5 rev/s = 0.025 m/s, at any radius and friction.
  const double expected = kPitch * kOmega / (2.0 * pi);
  CHECK(expected == Approx(0.025).epsilon(1e-12));
  for (double rho : {0.019, 0.026}) {
    const RailRun r = run_on_rail(rho, 0.1, 0.3, 0.6);
    std::printf("press_screw: conveying at rho %.4f m: axial speed %.6f m/s (expected %.6f, relative error %.2e)\n", rho,
                r.axial_speed, expected, r.axial_speed / expected - 1);
    INFO(std::setprecision(8) << "rho " << rho << ": axial speed " << r.axial_speed << " m/s, steps without contact "
                              << r.steps_without_contact);
    CHECK(r.steps_without_contact == 0);
    CHECK(r.other_features == 0);
    CHECK(r.axial_speed == Approx(expected).epsilon(0.02));
  }
}

TEST_CASE("power screw: worm torque / axial force = rho tan(lead + atan(mu))", "[physics][press][screw]") {
  single_thread();
  // Square-thread power screw raising a load (Shigley, Mechanical Engineering Design, "The mechanics
  // of power screws", f = mu, thread angle 0): T = F rho tan(lambda + phi), tan lambda = pitch / (2 pi rho),
  // phi = atan(mu).
  // Derivation for this contact, forces on the ball at the contact point at radius rho: the normal
  // N (c e_t + rho e_z) / L (L = sqrt(rho^2 + c^2), e_t azimuthal) and, since the ball slides down the
  // thread relative to the face along u = (rho e_t - c e_z) / L (the face passes under the non-turning
  // ball), Coulomb friction +mu N u. So F_t / F_z = (c + mu rho) / (rho - mu c) = tan(lambda + phi).
  // The worm receives the opposite force at the same point: its axial force is force.z() = -F_z and
  // its axial torque is torque.z() = (x_contact x (-F)).z = -rho F_t. Hence
  //   wall_loads()[worm].torque.z() / wall_loads()[worm].force.z() = rho tan(lambda + phi),
  // using the worm's own axial force (= m g once the transient has died out) and rho of the contact
  // point (not of the ball centre, which sits r c / L aside along the normal).
  for (double mu : {0.0, 0.1, 0.3}) {
    for (double rho : {0.018, 0.0225, 0.027}) {
      const RailRun r = run_on_rail(rho, mu, 0.25, 0.25);
      const double lead = std::atan(kPitch / (2 * pi * r.contact_rho));
      const double expected = r.contact_rho * std::tan(lead + std::atan(mu));
      const double ratio = r.torque / r.axial_force;
      std::printf("press_screw: mu %.1f, contact rho %.5f m: T/F = %.6e m (expected %.6e, relative error %.2e), axial force "
                  "%.5e N (m g %.5e N)\n",
                  mu, r.contact_rho, ratio, expected, ratio / expected - 1, -r.axial_force, kMass * 9.81);
      INFO(std::setprecision(8) << "mu " << mu << " rho " << rho << ": contact rho " << r.contact_rho << ", T "
                                << r.torque << " N m, F " << r.axial_force << " N, steps without contact "
                                << r.steps_without_contact << ", power mismatch " << r.worst_power_mismatch);
      CHECK(r.steps_without_contact == 0);
      CHECK(r.other_features == 0);
      CHECK(std::abs(r.contact_rho - rho) < 1e-3 * rho);
      CHECK(ratio == Approx(expected).epsilon(0.01));
      // The load it lifts at constant speed is the ball's weight.
      CHECK(-r.axial_force == Approx(kMass * 9.81).epsilon(0.01));
      // The worm's power on the ball is omega times the torque the ball resists with.
      CHECK(r.worst_power_mismatch < 1e-9);
    }
  }
}
