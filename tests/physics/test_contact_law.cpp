/// LinearContactLaw under prescribed motion (no integrator involved): the linear spring-Coulomb
/// model of Cundall & Strack (1979), as in the PFC linear contact model, ARCHITECTURE.md §4.
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "physics/contact_law.hpp"

using namespace pressdem;

namespace {

constexpr double kMass = 8.97968e-5;  // a 7 mm ball of 500 kg/m^3 (kg); only the dashpots use it

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

LinearContactLaw law(double mu = 0.3) {
  LinearContactLaw l;
  l.kn = 2000.0;
  l.ks = 2000.0;
  l.friction = mu;
  return l;
}

}  // namespace

TEST_CASE("normal force is the linear spring kn * overlap, reversible and never attractive", "[unit][contact]") {
  // Linear spring Fn = kn * delta (Cundall & Strack 1979): loading and unloading follow the same line.
  const LinearContactLaw l = law();
  const Vec3 n = Vec3(1.0, -2.0, 0.5).normalized();
  Vec3 shear = Vec3::Zero();
  const double dt = 1e-6;
  std::vector<double> delta;
  for (int k = 0; k <= 100; ++k) delta.push_back(1e-6 * k);          // loading to 0.1 mm
  for (int k = 100; k >= -20; --k) delta.push_back(1e-6 * k);        // unloading through separation
  for (double d : delta) {
    const double vn = 0.0;
    const ContactResult r = l.evaluate({n, d, vn * n, kMass}, shear, dt);
    if (d > 0.0) {
      REQUIRE(r.normal_force == Approx(l.kn * d).epsilon(1e-14));
      REQUIRE(rel(r.force.dot(n), l.kn * d) < 1e-14);
      REQUIRE((r.force - r.force.dot(n) * n).norm() <= 1e-14 * r.force.norm());
      REQUIRE(r.stored_energy == Approx(0.5 * l.kn * d * d).epsilon(1e-14));
    } else {
      // separated (a caller may hand in a negative overlap): no force at all, never a pull
      REQUIRE(r.normal_force == 0.0);
      REQUIRE(r.force.dot(n) >= 0.0);
      REQUIRE(r.force.norm() == 0.0);
    }
    REQUIRE(r.dashpot_force.norm() == 0.0);  // no dashpot without viscous damping
  }
}

TEST_CASE("a separating dashpot never pulls unless allow_pulling", "[unit][contact]") {
  // Dashpot Fd = -c vn, c = 2 z sqrt(m k) (critical damping ratio z). While the balls separate fast the
  // dashpot exceeds the spring; the no-tension clamp (PFC "no-tension" dashpot mode) keeps Fn >= 0.
  LinearContactLaw l = law();
  l.viscous_ratio = 0.14;
  const Vec3 n = Vec3::UnitZ();
  const double c = 2.0 * l.viscous_ratio * std::sqrt(kMass * l.kn);
  const double delta = 1e-6;
  const double vn = 1.0;  // separating: this particle moves away along n
  Vec3 shear = Vec3::Zero();
  SECTION("default: clamped at zero") {
    REQUIRE(l.kn * delta - c * vn < 0.0);  // the unclamped force would be tensile
    const ContactResult r = l.evaluate({n, delta, vn * n, kMass}, shear, 1e-6);
    REQUIRE(r.normal_force == 0.0);
    REQUIRE(r.force.dot(n) == 0.0);
    REQUIRE(r.dashpot_force.dot(vn * n) <= 0.0);  // the clamped dashpot still only dissipates
    // approaching: spring + dashpot add up
    const ContactResult a = l.evaluate({n, delta, -vn * n, kMass}, shear, 1e-6);
    REQUIRE(a.normal_force == Approx(l.kn * delta + c * vn).epsilon(1e-14));
  }
  SECTION("allow_pulling: the dashpot may pull") {
    l.allow_pulling = true;
    const ContactResult r = l.evaluate({n, delta, vn * n, kMass}, shear, 1e-6);
    REQUIRE(r.normal_force == Approx(l.kn * delta - c * vn).epsilon(1e-14));
    REQUIRE(r.force.dot(n) < 0.0);
  }
}

TEST_CASE("tangential cycle: elastic slope ks, Coulomb cap mu Fn, unloading slope ks, slip work = cap x slip",
          "[unit][contact]") {
  // Incremental tangential spring capped by Coulomb friction (Cundall & Strack 1979; PFC linear model):
  // |Fs| = ks u until mu Fn, then constant; on reversal the spring unloads elastically with slope ks and
  // slides again at -mu Fn. The dissipated work is the cap times the slip distance.
  const LinearContactLaw l = law(0.3);
  const Vec3 n = Vec3::UnitZ();
  const Vec3 t = Vec3::UnitX();
  const double delta = 1e-4;                       // fixed overlap: Fn = 0.2 N
  const double fn = l.kn * delta;
  const double cap = l.friction * fn;              // 0.06 N
  const double u_cap = cap / l.ks;                 // 3e-5 m of elastic travel
  const double dt = 1e-5, speed = 0.0137;          // du = 1.37e-7 m per step (not a divisor of u_cap)
  const double du = speed * dt;

  Vec3 shear = Vec3::Zero();
  double u = 0.0;                  // prescribed relative tangential displacement (m)
  double slip_energy = 0.0, work_in = 0.0;
  Vec3 previous_force = Vec3::Zero();
  double stored0 = 0.5 * l.kn * delta * delta;

  // Elastic-plastic reference for the spring length s (signed, along t): s' = du clamped to |s| <= u_cap.
  double s_ref = 0.0, slip_ref = 0.0;
  auto advance = [&](double direction, int steps) {
    for (int k = 0; k < steps; ++k) {
      const double inc = direction * du;
      u += inc;
      const ContactResult r = l.evaluate({n, delta, direction * speed * t, kMass}, shear, dt);
      const double s_trial = s_ref + inc;
      const double s_new = std::clamp(s_trial, -u_cap, u_cap);
      slip_ref += std::abs(s_trial - s_new);
      s_ref = s_new;
      REQUIRE(r.normal_force == fn);
      const double ft = r.force.dot(t);
      REQUIRE(std::abs(r.force.y()) < 1e-18);
      // force = -ks * (spring length): slope ks while elastic, flat at the cap while sliding
      REQUIRE(std::abs(ft - (-l.ks * s_ref)) <= 1e-12 * cap);
      REQUIRE(std::abs(ft) <= cap * (1.0 + 1e-14));
      REQUIRE(r.sliding == (std::abs(s_trial) > u_cap));
      if (r.sliding) REQUIRE(std::abs(ft) == Approx(cap).epsilon(1e-14));
      slip_energy += r.slip_energy;
      REQUIRE(r.slip_energy >= 0.0);
      // work done by the prescribed motion on the contact, trapezoidal in time (as the integrator sees it)
      work_in += -0.5 * (previous_force + r.force).dot(inc * t);
      previous_force = r.force;
      // closure: work in = stored energy change + slip (to round-off)
      REQUIRE(std::abs(work_in - (r.stored_energy - stored0) - slip_energy) <= 1e-12 * cap * u_cap * 10);
    }
  };

  const int forward = 600, back = 1300;
  advance(+1.0, forward);   // 8.2e-5 m: 3e-5 elastic then 5.2e-5 sliding
  const double slip1 = forward * du - u_cap;
  CHECK(slip_ref == Approx(slip1).epsilon(1e-9));
  CHECK(slip_energy == Approx(cap * slip1).epsilon(1e-5));
  advance(-1.0, back);      // unload 2 u_cap elastically, then slide the other way
  const double slip2 = back * du - 2.0 * u_cap;
  CHECK(slip_ref == Approx(slip1 + slip2).epsilon(1e-9));
  CHECK(slip_energy == Approx(cap * (slip1 + slip2)).epsilon(1e-5));
  advance(+1.0, back);      // and back again: a closed cycle
  const double slip3 = back * du - 2.0 * u_cap;
  CHECK(slip_energy == Approx(cap * (slip1 + slip2 + slip3)).epsilon(1e-5));
  INFO("slip energy " << slip_energy << " J vs cap x slip " << cap * (slip1 + slip2 + slip3) << " J");
}

TEST_CASE("objectivity: a rigidly rotating loaded contact keeps its force magnitude", "[unit][contact]") {
  // A rigid rotation of the pair (zero relative velocity at the contact) must not load or unload the
  // springs: the tangential history turns with the contact plane (objective incremental law).
  const LinearContactLaw l = law(1.0);
  const double delta = 1e-4, dt = 1e-5;
  const Vec3 n0 = Vec3::UnitZ();
  const Vec3 shear0(2e-5, -1e-5, 0.0);  // ks |shear| = 0.045 N < mu Fn = 0.2 N: sticking
  const double f0 = std::hypot(l.kn * delta, l.ks * shear0.norm());

  auto run = [&](const Vec3& axis, double rate, int steps, double& worst_magnitude, double& worst_direction) {
    Vec3 shear = shear0;
    const ContactResult first = l.evaluate({n0, delta, Vec3::Zero(), kMass}, shear, dt);
    worst_magnitude = 0.0;
    worst_direction = 0.0;
    for (int k = 1; k <= steps; ++k) {
      const Eigen::AngleAxisd rotation(rate * dt * k, axis.normalized());
      const Vec3 n = rotation * n0;
      const ContactResult r = l.evaluate({n, delta, Vec3::Zero(), kMass}, shear, dt);
      worst_magnitude = std::max(worst_magnitude, rel(r.force.norm(), f0));
      worst_direction = std::max(worst_direction, (r.force - rotation * first.force).norm() / f0);
      REQUIRE(std::abs(shear.dot(n)) <= 1e-12 * shear.norm());
      REQUIRE(r.slip_energy == 0.0);
    }
  };
  double magnitude = 0.0, direction = 0.0;
  SECTION("tilt of the contact plane about the axis normal to n and the shear") {
    run(n0.cross(shear0), 50.0, 2000, magnitude, direction);  // 1 rad in 2000 steps
    INFO("worst relative magnitude error " << magnitude << ", direction error " << direction);
    REQUIRE(magnitude < 1e-12);
    REQUIRE(direction < 1e-12);  // projection + rescale is exact for this rotation
  }
  SECTION("general axis, one full turn") {
    run(Vec3(1.0, 2.0, 3.0), 2.0 * M_PI / (4000 * dt), 4000, magnitude, direction);
    INFO("worst relative magnitude error " << magnitude << ", direction error " << direction);
    REQUIRE(magnitude < 1e-12);
  }
}
