/// Free fall with and without local damping, sliding to rolling on a plane, and a ball on an incline:
/// rigid-body mechanics of a sphere with Coulomb friction against the analytic answers.
#include <cmath>
#include <iomanip>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;
using std::numbers::pi;

namespace {

constexpr double kG = 9.81;  // m/s^2

/// Least-squares slope of y(t).
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sy += y[k];
  }
  const double tm = st / n, ym = sy / n;
  double num = 0, den = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    num += (t[k] - tm) * (y[k] - ym);
    den += (t[k] - tm) * (t[k] - tm);
  }
  return num / den;
}

/// A ball resting on the floor at its static overlap under gravity g (normal component g_n, m/s^2).
Simulation resting_ball(SimulationConfig config, const Vec3& velocity) {
  const double overlap = kMass * std::abs(config.gravity.z()) / config.wall_contact.kn;
  ParticleStore p;
  p.add(Vec3(0.0, 0.0, kRadius - overlap), velocity, kRadius, kDensity);
  Simulation probe(config, p, {floor_plane()});
  config.dt = probe.critical_dt() / 100.0;
  return Simulation(config, p, {floor_plane()});
}

}  // namespace

TEST_CASE("free fall accelerates at g, and at (1 - alpha) g with local damping", "[physics][damping]") {
  single_thread();
  // Local damping acts on the total unbalanced force, gravity included (PFC manual, "local damping";
  // Cundall 1987): F = m g - alpha |m g| sign(v) = (1 - alpha) m g for a falling ball.
  for (const double alpha : {0.0, 0.14, 0.7}) {
    INFO(std::setprecision(8) << "alpha = " << alpha);
    SimulationConfig config = base_config();
    config.gravity = Vec3(0.0, -kG, 0.0);
    config.damping = alpha > 0.0 ? DampingModel::local : DampingModel::none;
    config.local_damping = alpha;
    config.dt = 1e-5;
    ParticleStore p;
    const double v0 = 0.1;
    p.add(Vec3(0.0, 1.0, 0.0), Vec3(0.0, -v0, 0.0), kRadius, kDensity);
    Simulation sim(config, p, {});
    sim.initialise();
    LedgerWatch watch{0.5 * kMass * v0 * v0};
    sim.run(10);
    const double v1 = sim.particles().velocity[0].y(), t1 = sim.time();
    for (int k = 0; k < 2000; ++k) {
      sim.step();
      watch.observe(sim);
    }
    const double a = (sim.particles().velocity[0].y() - v1) / (sim.time() - t1);
    INFO(std::setprecision(8) << "acceleration " << a << " vs " << -(1 - alpha) * kG << ", damping work " << sim.ledger().damping
                         << " J, ledger residual " << watch.worst << " of KE0");
    CHECK(std::abs(a / (-(1.0 - alpha) * kG) - 1.0) < 1e-6);
    CHECK(sim.particles().velocity[0].x() == 0.0);
    CHECK(sim.particles().velocity[0].z() == 0.0);
    // damping work = alpha x gravity work
    CHECK(sim.ledger().damping == Approx(alpha * sim.ledger().gravity_work).epsilon(1e-6).margin(1e-15));
    CHECK(watch.worst < 1e-3);
  }
}

TEST_CASE("sliding to rolling: final speed 5/7 v0, slip work = kinetic energy lost", "[physics][friction]") {
  single_thread();
  // A ball launched without spin slides under friction mu m g until v = R w; angular momentum about the
  // contact point is conserved, so v_final = 5/7 v0 (Goldstein, Classical Mechanics; any rigid-body text),
  // and the kinetic energy lost, 2/7 of 1/2 m v0^2, is all Coulomb slip work.
  const double v0 = 0.5, mu = 0.3;
  SimulationConfig config = base_config(mu);
  config.gravity = Vec3(0.0, 0.0, -kG);
  Simulation sim = resting_ball(config, Vec3(v0, 0.0, 0.0));
  sim.initialise();
  const double ke0 = sim.ledger().kinetic();
  LedgerWatch watch{ke0};
  const double t_roll = (2.0 / 7.0) * v0 / (mu * kG);  // end of sliding: 0.0485 s
  const double t_end = 1.3 * t_roll;
  double speed_sum = 0.0, spin_sum = 0.0;
  int samples = 0;
  while (sim.time() < t_end) {
    sim.step();
    watch.observe(sim);
    if (sim.time() > 1.1 * t_roll) {  // average out the tangential spring's small residual oscillation
      speed_sum += sim.particles().velocity[0].x();
      spin_sum += sim.particles().omega[0].y() * kRadius;
      ++samples;
    }
  }
  const double speed = speed_sum / samples, rolling = spin_sum / samples;
  const double ke_lost = ke0 - sim.ledger().kinetic();
  INFO(std::setprecision(8) << "final speed " << speed << " vs " << 5.0 / 7.0 * v0 << ", R w " << rolling << ", slip " << sim.ledger().slip
                      << " J vs KE lost " << ke_lost << " J vs 2/7 KE0 " << 2.0 / 7.0 * ke0
                      << " J, ledger residual " << watch.worst << " of KE0");
  CHECK(speed == Approx(5.0 / 7.0 * v0).epsilon(5e-3));
  CHECK(rolling == Approx(speed).epsilon(5e-3));
  CHECK(sim.ledger().slip == Approx(ke_lost).epsilon(1e-3));
  CHECK(sim.ledger().slip == Approx(2.0 / 7.0 * ke0).epsilon(5e-3));
  CHECK(watch.worst < 1e-3);
}

TEST_CASE("ball on an incline: rolls at 5/7 g sin(theta) below tan(theta) = 3.5 mu, slides above",
          "[physics][friction]") {
  single_thread();
  // Rolling without slip needs friction 2/7 m g sin(theta) <= mu m g cos(theta), i.e. tan(theta) <= 3.5 mu;
  // then a = 5/7 g sin(theta). Above, the ball slides with a = g (sin(theta) - mu cos(theta)) (any
  // rigid-body text, e.g. Goldstein). The plane stays horizontal and gravity is tilted instead.
  const double mu = 0.1;  // threshold: tan(theta) = 0.35, theta = 19.3 deg
  for (const double degrees : {5.0, 15.0, 25.0, 30.0}) {
    const double theta = degrees * pi / 180.0;
    const bool rolls = std::tan(theta) < 3.5 * mu;
    const double expected = rolls ? 5.0 / 7.0 * kG * std::sin(theta) : kG * (std::sin(theta) - mu * std::cos(theta));
    INFO(std::setprecision(8) << "theta = " << degrees << " deg, " << (rolls ? "rolling" : "sliding"));
    SimulationConfig config = base_config(mu);
    config.gravity = kG * Vec3(std::sin(theta), 0.0, -std::cos(theta));
    Simulation sim = resting_ball(config, Vec3::Zero());
    sim.initialise();
    LedgerWatch watch{0.0};
    std::vector<double> t, v, slip;
    const double t0 = 0.005, t1 = 0.025;  // after the start transient of the tangential spring
    while (sim.time() < t1) {
      sim.step();
      if (sim.time() >= t0) {
        t.push_back(sim.time());
        v.push_back(sim.particles().velocity[0].x());
        slip.push_back(sim.particles().velocity[0].x() - kRadius * sim.particles().omega[0].y());
      }
      // no initial kinetic energy here: the yardstick is the energy scale (gravity work)
      watch.reference = std::max(sim.ledger().scale, 1e-300);
      watch.observe(sim);
    }
    const double a = slope(t, v);
    const double slip_rate = slope(t, slip);
    INFO(std::setprecision(8) << "acceleration " << a << " vs " << expected << " m/s^2, slip-velocity rate " << slip_rate
                         << " m/s^2, ledger residual " << watch.worst << " of the energy scale");
    CHECK(a == Approx(expected).epsilon(5e-3));
    if (rolls) CHECK(std::abs(slip_rate) < 1e-3 * expected);
    else CHECK(slip_rate == Approx(a - 2.5 * mu * kG * std::cos(theta)).epsilon(5e-3));
    CHECK(watch.worst < 1e-3);
  }
}
