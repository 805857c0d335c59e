/// Stability test 6: a reference ball launched at 50 m/s along -z into the front face of a still worm
/// (two turns, left-handed, in its casing between two covers). The contact cannot hold it: a linear
/// spring of kn = 2000 N/m stops a 50 m/s ball only after v sqrt(m / kn) = 10.6 mm = 3 R of
/// overlap, deeper than the thread is thick, so with the reference stiffness the run must be stopped
/// by the overlap guard; with kn = 1e6 N/m (and the automatic dt) the ball bounces back.
///
/// With the automatic dt (0.7 dt_crit = 46 us) the ball travels 2.29 mm = 0.65 R per step, and the
/// overlap guard, checked after each step, would see overlaps anywhere between 0.5 and 1.15 R at the
/// tripping step: for some start heights the ball's centre would already be inside the 90 deg thread
/// (or through the zero-thickness helicoid). The travel guard (physics/travel_guard.hpp) stops such a
/// run before its first step: no ball may travel more than (1 - guards.max_overlap_fraction) R = 0.5 R
/// relative to the walls in a step. With a step such that v dt <= 0.1 R the overlap guard stops every
/// phase with the centre outside.
#include <catch2/catch.hpp>

#include "core/time_step.hpp"
#include "stability_support.hpp"

using namespace pressdem;
using namespace pressdem::stability;
using std::numbers::pi;

namespace {

constexpr double kSpeed = 50.0;     ///< m/s
constexpr double kRho = 0.0225;     ///< m, radius of the ball's path (mid-flight between root and tip)
constexpr double kTheta = -pi / 2;  ///< rad, world angle of the path
const double kC = kPitch / (2.0 * pi);
constexpr int kWorm = 2;

/// Height of the front face of the still worm at the path's angle on the turn near z = 0.05 m.
double front_height() {
  const double z = -kC * kTheta;  // left-handed, start angle 0 at z = 0: z = -c theta
  return z + kPitch * std::round((0.05 - z) / kPitch);
}

struct Shot {
  std::vector<Wall> walls;
  ParticleStore particles;
  SimulationConfig config;
};

/// The ball `clearance` above the front face (m, along z), moving at -kSpeed along z; stiffness k.
/// dt = dt_fraction * dt_crit, or dt_override when > 0.
Shot shot(double beta, double clearance, double k = kStiffness, double dt_override = 0.0) {
  Shot s;
  Wall casing, shaft, inlet, outlet;
  casing.name = "casing";
  casing.shape = Casing{kTip, 0.0, 0.120};
  shaft.name = "shaft";
  shaft.shape = Shaft{kRoot, 0.0, 0.120};
  inlet.name = "inlet_cover";
  inlet.shape = AnnularDisc{0.0, kRoot, kTip, +1};
  outlet.name = "outlet_cover";
  outlet.shape = AnnularDisc{0.120, kRoot, kTip, -1};
  s.walls = {casing, shaft, worm_wall(0.100, beta), inlet, outlet};
  const Vec3 x(kRho * std::cos(kTheta), kRho * std::sin(kTheta), front_height() + clearance);
  s.particles.add(x, Vec3(0.0, 0.0, -kSpeed), kRadius, kDensity);
  s.config = reference_config();
  for (ContactParameters* law : {&s.config.particle_contact, &s.config.wall_contact}) law->kn = law->ks = k;
  s.config.dt = dt_override > 0.0 ? dt_override : kDefaultDtFraction * Simulation(s.config, s.particles, s.walls).critical_dt();
  return s;
}

/// Whether the ball's centre is on the far side of the front face it was shot at (through the thread):
/// below the front face height at its own angle, within the thread's band.
bool through_front_face(const Vec3& x, double beta) {
  const double t = std::atan2(x.y(), x.x());
  double z = -kC * t;
  z += kPitch * std::round((front_height() - z) / kPitch);  // the turn that was hit
  return x.z() < z && x.z() > z - kC * beta - 0.5 * kRadius;
}

}  // namespace

TEST_CASE("the shot's path meets the front face, away from root and tip", "[stability]") {
  const Shot s = shot(pi / 2, 0.010);
  const Vec3 x = s.particles.position[0];
  const SurfacePoint sp = worm_of(s.walls[kWorm]).closest(x);
  CHECK(sp.feature == 0);
  CHECK(sp.distance == Approx(0.010 * sp.normal.z()).epsilon(1e-3));
  CHECK(sp.normal.z() > 0.9);
  CHECK(kRho - kRoot > kRadius);
  CHECK(kTip - kRho > kRadius);
}

TEST_CASE("50 m/s at the reference stiffness: stopped by the overlap guard naming the ball and the worm",
          "[stability]") {
  single_thread();
  const double beta_deg = GENERATE(90.0, 0.0);
  const double beta = beta_deg * pi / 180.0;
  // v dt = 0.1 R: the guard sees the overlap grow in steps of 0.1 R.
  const double dt = 0.1 * kRadius / kSpeed;
  for (int phase = 0; phase < 8; ++phase) {
    const double clearance = 0.010 + phase * 0.125 * kSpeed * dt;  // start phases spread over a step
    DYNAMIC_SECTION("beta " << beta_deg << " deg, start phase " << phase << "/8 of a step") {
      Shot s = shot(beta, clearance, kStiffness, dt);
      Simulation sim(s.config, s.particles, s.walls);
      const Outcome o = run_bounded(sim, 2000, inside_press(kTip, 0.0, 0.120));
      const Vec3 x = sim.particles().position[0];
      STABILITY_INFO(o.describe() << "; centre at " << x.transpose());
      REQUIRE(o.tripped);
      CHECK(contains(o.guard, "between particle 0 at ("));
      CHECK(contains(o.guard, "and wall 'worm'"));
      CHECK(contains(o.guard, "exceeds guards.max_overlap_fraction = 0.5"));
      CHECK(sim.max_overlap_fraction() < 0.5 + 0.15);
      CHECK(o.finite);
      CHECK(o.escaped.empty());
      CHECK_FALSE(inside_thread(sim.walls()[kWorm], x));
      CHECK_FALSE(through_front_face(x, beta));
      CHECK(o.steps < 100);
    }
  }
}

TEST_CASE("50 m/s with kn = ks = 1e6 N/m and the automatic dt: the ball bounces back, bounded", "[stability]") {
  single_thread();
  const double beta_deg = GENERATE(90.0, 0.0);
  const double beta = beta_deg * pi / 180.0;
  for (const double clearance : {0.010, 0.0105, 0.0112}) {
    DYNAMIC_SECTION("beta " << beta_deg << " deg, clearance " << clearance * 1e3 << " mm") {
      Shot s = shot(beta, clearance, 1e6);
      Simulation sim(s.config, s.particles, s.walls);
      const Wall& worm = sim.walls()[kWorm];
      // 3000 steps = 6 ms: the impact (at 0.2 ms), the flight back up and a few more wall impacts.
      std::string in_thread;
      double rebound = -kSpeed;  // largest z velocity after the impact (m/s)
      sim.initialise();
      Outcome o;
      try {
        for (int k = 0; k < 3000; ++k) {
          sim.step();
          o.worst_residual = std::max(o.worst_residual, sim.ledger().relative_residual());
          o.worst_overlap = std::max(o.worst_overlap, sim.max_overlap_fraction());
          const Vec3& x = sim.particles().position[0];
          if (in_thread.empty() && (inside_thread(worm, x) || through_front_face(x, beta)))
            in_thread = describe_particle(sim.particles(), 0);
          rebound = std::max(rebound, sim.particles().velocity[0].z());
        }
      } catch (const GuardTripped& e) {
        o.tripped = true;
        o.guard = e.what();
      }
      o.steps = sim.step_count();
      o.final_residual = sim.ledger().relative_residual();
      o.finite = state_finite(sim.particles());
      STABILITY_INFO(o.describe() << "; dt " << s.config.dt << " s; rebound " << rebound << " m/s; in thread: " << in_thread);
      CHECK_FALSE(o.tripped);
      CHECK(o.finite);
      CHECK(rebound > 0.5 * kSpeed);  // bounced back, mildly damped (it then rattles between the walls)
      CHECK(o.worst_overlap < 0.2);                           // v sqrt(m / kn) = 0.47 mm = 0.135 R
      CHECK(in_thread.empty());
      // The onset error of a 50 m/s impact and of the rattles after it (chaotic in their phases):
      // measured 0.0067 to 0.0145 over the clearances at the default step.
      CHECK(o.worst_residual < 0.02);
      CHECK(inside_press(kTip, 0.0, 0.120)(sim).empty());
    }
  }
}

TEST_CASE("contract: with the automatic dt the guard stops a 50 m/s ball before it is inside the thread",
          "[stability]") {
  // Before the travel guard, start phase 4/8 stopped with overlap 1.03 R (beta = 90 deg), the centre
  // inside the thread, or with the centre 0.03 R through the helicoid (beta = 0; the unsigned distance
  // then read an overlap of 0.97 R and pushed the ball out on the far side).
  single_thread();
  const double beta_deg = GENERATE(90.0, 0.0);
  const double beta = beta_deg * pi / 180.0;
  const double step_travel = kSpeed * shot(beta, 0.010).config.dt;  // 2.29 mm
  for (int phase = 0; phase < 8; ++phase) {
    DYNAMIC_SECTION("beta " << beta_deg << " deg, start phase " << phase << "/8 of a step") {
      Shot s = shot(beta, 0.010 + phase * 0.125 * step_travel);
      Simulation sim(s.config, s.particles, s.walls);
      const Outcome o = run_bounded(sim, 2000);
      const Vec3 x = sim.particles().position[0];
      STABILITY_INFO(o.describe());
      REQUIRE(o.tripped);
      CHECK(o.finite);
      CHECK_FALSE(inside_thread(sim.walls()[kWorm], x));
      CHECK_FALSE(through_front_face(x, beta));
      CHECK(sim.max_overlap_fraction() < 1.0);
      // The travel guard, in the first step right after the drift: the ball named with its speed and travel.
      CHECK(o.steps == 0);
      CHECK(contains(o.guard, "step 0 (t = 0 s): particle 0 at ("));
      CHECK(contains(o.guard, ") moving at 50 m/s travels 0.002289 m relative to the walls in one step"));
      CHECK(contains(o.guard, "0.654 of its radius 0.0035 m, more than 1 - guards.max_overlap_fraction = 0.5"));
      CHECK(contains(o.guard, "it could pass through a thread or cover within the step"));
      // The suggestion resolves the approach: at it the ball travels half its limit, 0.25 R.
      const auto at = o.guard.find("suggested dt <= ");
      REQUIRE(at != std::string::npos);
      const double suggested = std::stod(o.guard.substr(at + 16));
      CHECK(suggested < s.config.dt);
      CHECK(kSpeed * suggested == Approx(0.25 * kRadius).epsilon(1e-3));
    }
  }
}
