/// Collisions of the reference 7 mm ball against analytic results of the linear spring model:
/// restitution and contact time, undamped, with local (Cundall) damping and with viscous dashpots,
/// ball-ball head-on, and oblique impact in gross sliding.
#include <cmath>
#include <iomanip>
#include <numbers>

#include <catch2/catch.hpp>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;
using std::numbers::pi;

namespace {

/// Ball just above the floor moving at `velocity` (gap 1e-5 m).
Simulation ball_on_floor(SimulationConfig config, const Vec3& velocity, const Vec3& omega = Vec3::Zero()) {
  ParticleStore p;
  p.add(Vec3(0.0, 0.0, kRadius + 1e-5), velocity, kRadius, kDensity, omega);
  return Simulation(config, p, {floor_plane()});
}

double floor_gap(const Simulation& s) { return s.particles().position[0].z() - s.particles().radius[0]; }

}  // namespace

TEST_CASE("undamped normal impact on a plane: e = 1, contact time pi sqrt(m/k)", "[physics][impact]") {
  single_thread();
  // Linear spring: half a period of the undamped oscillator, t_c = pi sqrt(m/k) (Johnson 1985; any DEM
  // text, e.g. Cundall & Strack 1979), elastic: restitution 1.
  const double v0 = 0.5;
  Simulation sim = ball_on_floor(base_config(), Vec3(0, 0, -v0));
  LedgerWatch watch{0.5 * kMass * v0 * v0};
  const Collision c = collide(sim, floor_gap, [&](const Simulation& s) { watch.observe(s); });
  const double expected_tc = pi * std::sqrt(kMass / kStiffness);  // 6.657e-4 s
  const double e = sim.particles().velocity[0].z() / v0;
  INFO(std::setprecision(8) << "restitution " << e << ", contact time " << c.contact_time() << " s vs " << expected_tc
                      << " s, ledger residual " << watch.worst << " of KE0");
  CHECK(expected_tc == Approx(6.657e-4).epsilon(1e-4));
  CHECK(std::abs(e - 1.0) < 2e-3);
  CHECK(std::abs(c.contact_time() - expected_tc) < sim.config().dt);
  CHECK(watch.worst < 1e-3);
}

TEST_CASE("ball-ball head-on: contact time pi sqrt(m_eff/k), m_eff = m/2", "[physics][impact]") {
  single_thread();
  // Two equal balls: reduced mass m/2, t_c = pi sqrt(m / (2k)) = 4.707e-4 s; elastic, so the relative
  // velocity reverses with restitution 1 (Johnson 1985).
  const double expected_tc = pi * std::sqrt(kMass / (2.0 * kStiffness));
  CHECK(expected_tc == Approx(4.707e-4).epsilon(1e-4));
  struct Case {
    const char* name;
    double v_left, v_right;
  };
  for (const Case k : {Case{"symmetric 0.25 m/s each", 0.25, -0.25}, Case{"one at rest", 0.5, 0.0}}) {
    INFO(k.name);
    ParticleStore p;
    p.add(Vec3(-kRadius - 5e-6, 0, 0), Vec3(k.v_left, 0, 0), kRadius, kDensity);
    p.add(Vec3(kRadius + 5e-6, 0, 0), Vec3(k.v_right, 0, 0), kRadius, kDensity);
    Simulation sim(base_config(), p, {});
    auto position = [](const Simulation& s, std::uint32_t id) {
      return s.particles().position[s.particles().index_of_id[id]];
    };
    auto velocity = [](const Simulation& s, std::uint32_t id) {
      return s.particles().velocity[s.particles().index_of_id[id]];
    };
    auto gap = [&](const Simulation& s) { return (position(s, 1) - position(s, 0)).norm() - 2.0 * kRadius; };
    const double ke0 = 0.5 * kMass * (k.v_left * k.v_left + k.v_right * k.v_right);
    LedgerWatch watch{ke0};
    const Collision c = collide(sim, gap, [&](const Simulation& s) { watch.observe(s); });
    const double approach = k.v_left - k.v_right;
    const double e = (velocity(sim, 1).x() - velocity(sim, 0).x()) / approach;
    INFO(std::setprecision(8) << "restitution " << e << ", contact time " << c.contact_time() << " s vs " << expected_tc
                        << " s, ledger residual " << watch.worst << " of KE0");
    CHECK(std::abs(e - 1.0) < 2e-3);
    CHECK(std::abs(c.contact_time() - expected_tc) < sim.config().dt);
    // momentum is conserved exactly by the pair force
    CHECK(std::abs(velocity(sim, 0).x() + velocity(sim, 1).x() - (k.v_left + k.v_right)) < 1e-12);
    CHECK(watch.worst < 1e-3);
  }
}

TEST_CASE("local damping 0.14: e = sqrt((1-a)/(1+a)), asymmetric half periods", "[physics][impact][damping]") {
  single_thread();
  // Cundall's local damping (PFC manual, "local damping"): the damping force -a|F|sign(v) stiffens the
  // loading half (k(1+a)) and softens the unloading half (k(1-a)) of the contact, so
  // e = sqrt((1-a)/(1+a)) = 0.8686 and t_c = pi/2 (sqrt(m/(k(1+a))) + sqrt(m/(k(1-a)))) = 6.706e-4 s.
  const double a = 0.14, v0 = 0.5;
  SimulationConfig config = base_config();
  config.damping = DampingModel::local;
  config.local_damping = a;
  Simulation sim = ball_on_floor(config, Vec3(0, 0, -v0));
  LedgerWatch watch{0.5 * kMass * v0 * v0};
  const Collision c = collide(sim, floor_gap, [&](const Simulation& s) { watch.observe(s); });
  const double expected_e = std::sqrt((1 - a) / (1 + a));
  const double expected_tc =
      0.5 * pi * (std::sqrt(kMass / (kStiffness * (1 + a))) + std::sqrt(kMass / (kStiffness * (1 - a))));
  const double e = sim.particles().velocity[0].z() / v0;
  INFO(std::setprecision(8) << "restitution " << e << " vs " << expected_e << ", contact time " << c.contact_time() << " s vs "
                      << expected_tc << " s, damping work " << sim.ledger().damping << " J, ledger residual "
                      << watch.worst << " of KE0");
  CHECK(expected_e == Approx(0.8686).epsilon(1e-4));
  CHECK(expected_tc == Approx(6.706e-4).epsilon(1e-4));
  CHECK(e == Approx(expected_e).epsilon(3e-3));
  CHECK(std::abs(c.contact_time() - expected_tc) < sim.config().dt);
  // the energy lost is the damping work
  CHECK(sim.ledger().damping == Approx(0.5 * kMass * v0 * v0 * (1 - e * e)).epsilon(1e-3));
  CHECK(watch.worst < 1e-3);
}

TEST_CASE("viscous damping ratio 0.14: e = exp(-pi z / sqrt(1 - z^2))", "[physics][impact][damping]") {
  single_thread();
  // Damped linear oscillator with c = 2 z sqrt(m k): the overlap returns to zero after half a damped
  // period pi / (w sqrt(1 - z^2)) with the velocity scaled by exp(-pi z / sqrt(1 - z^2)) = 0.6413
  // (any vibrations text; Tsuji et al. 1992 for DEM).
  const double z = 0.14, v0 = 0.5;
  SimulationConfig config = base_config();
  config.damping = DampingModel::viscous;
  config.wall_contact.viscous_ratio = config.particle_contact.viscous_ratio = z;

  SECTION("allow_pulling: contact ends when the overlap returns to zero") {
    config.wall_contact.allow_pulling = config.particle_contact.allow_pulling = true;
    Simulation sim = ball_on_floor(config, Vec3(0, 0, -v0));
    LedgerWatch watch{0.5 * kMass * v0 * v0};
    const Collision c = collide(sim, floor_gap, [&](const Simulation& s) { watch.observe(s); });
    const double expected_e = std::exp(-pi * z / std::sqrt(1 - z * z));
    const double expected_tc = pi * std::sqrt(kMass / kStiffness) / std::sqrt(1 - z * z);
    const double e = sim.particles().velocity[0].z() / v0;
    INFO(std::setprecision(8) << "restitution " << e << " vs " << expected_e << ", contact time " << c.contact_time() << " s vs "
                        << expected_tc << " s, ledger residual " << watch.worst << " of KE0");
    CHECK(expected_e == Approx(0.6413).epsilon(1e-4));
    CHECK(e == Approx(expected_e).epsilon(5e-3));
    CHECK(std::abs(c.contact_time() - expected_tc) < sim.config().dt);
    CHECK(watch.worst < 1e-3);
  }
  SECTION("default no-pull clamp: the normal force never goes tensile") {
    Simulation sim = ball_on_floor(config, Vec3(0, 0, -v0));
    LedgerWatch watch{0.5 * kMass * v0 * v0};
    double most_tensile = 0.0;
    int contact_steps = 0;
    const Collision c = collide(sim, floor_gap, [&](const Simulation& s) {
      watch.observe(s);
      const WallLoad& load = s.wall_loads()[0];
      if (load.contacts > 0) ++contact_steps;
      most_tensile = std::min({most_tensile, load.normal_force, -load.force.z(), s.particles().force[0].z()});
    });
    const double e = sim.particles().velocity[0].z() / v0;
    INFO(std::setprecision(8) << "restitution " << e << ", contact time " << c.contact_time() << " s, most tensile " << most_tensile
                        << " N, ledger residual " << watch.worst << " of KE0");
    CHECK(contact_steps > 500);
    CHECK(most_tensile == 0.0);
    // without the pull the ball leaves a little faster than with it
    CHECK(e > std::exp(-pi * z / std::sqrt(1 - z * z)));
    CHECK(watch.worst < 1e-3);
  }
}

TEST_CASE("oblique impact in gross sliding: tangential impulse mu (1+e) m vn", "[physics][impact][friction]") {
  single_thread();
  // Gross sliding throughout the contact (Maw, Barber & Fawcett 1976; Thornton & Yin 1991, regime of
  // large tangential to normal velocity ratio): the friction impulse is mu times the normal impulse, so
  // vt' = vt - mu (1+e) vn and, with I = 2/5 m R^2 and lever arm R, R w' = (5/2) mu (1+e) vn. The slip
  // condition holds throughout because 3.5 mu (1+e) vn = 0.7 vt < vt.
  //
  // The engine's lever arm is R - delta/2 (contact point at the middle of the overlap, as for ball-ball),
  // so the spin is the rigid value times the force-weighted mean arm: for a half-sine force
  // delta = delta_max sin(w t), mean arm = R (1 - pi delta_max / (8 R)), delta_max = vn sqrt(m/k).
  // At vn = 1 m/s delta_max = 0.21 mm = 6 % of R and the correction is 2.4 %, at 0.1 m/s 0.24 %.
  const double mu = 0.1;
  for (const double speed : {1.0, 0.1}) {
    const double vn = speed, vt = speed;
    INFO(std::setprecision(8) << "vn = vt = " << speed << " m/s");
    Simulation sim = ball_on_floor(base_config(mu), Vec3(vt, 0, -vn));
    LedgerWatch watch{0.5 * kMass * (vn * vn + vt * vt)};
    const Collision c = collide(sim, floor_gap, [&](const Simulation& s) { watch.observe(s); });
    const Vec3 v = sim.particles().velocity[0];
    const Vec3 w = sim.particles().omega[0];
    const double e = v.z() / vn;
    const double expected_dvt = mu * (1 + e) * vn;
    const double rigid_spin = 2.5 * mu * (1 + e) * vn;  // R w', along +y for motion along +x
    const double delta_max = vn * std::sqrt(kMass / kStiffness);
    const double engine_spin = rigid_spin * (1.0 - pi * delta_max / (8.0 * kRadius));
    INFO(std::setprecision(8) << "e " << e << ", tangential drop " << vt - v.x() << " vs " << expected_dvt << ", R w' " << kRadius * w.y()
              << " vs rigid " << rigid_spin << " / mid-overlap arm " << engine_spin << ", slip "
              << sim.ledger().slip << " J, ledger residual " << watch.worst << " of KE0, contact "
              << c.contact_time() << " s");
    CHECK(std::abs(e - 1.0) < 2e-3);
    CHECK(vt - v.x() == Approx(expected_dvt).epsilon(5e-3));
    CHECK(vt - v.x() == Approx(0.2 * speed).epsilon(5e-3));
    CHECK(kRadius * w.y() == Approx(engine_spin).epsilon(5e-3));
    if (speed < 0.5) CHECK(kRadius * w.y() == Approx(rigid_spin).epsilon(5e-3));
    CHECK(std::abs(w.x()) + std::abs(w.z()) < 1e-9);
    CHECK(watch.worst < 1e-3);
  }
}
