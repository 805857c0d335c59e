/// Stability test 4: the reference paper's "stretched" balls (section 2.4, 3.1: at thread thickness
/// angles 0 and 45 deg single balls squeezed between the worm and the closing cover stretch instead of
/// bouncing back). One reference ball sits on the front face of a still worm 30 deg back from the
/// thread's end, at the casing (gravity -y holds it there), and the closing cover (an AnnularDisc
/// facing -z) is driven down onto it with motion.velocity.
///
/// The ball is caught in the wedge between the cover and the helicoid, whose opening angle is the helix
/// angle alpha at the ball's contact radius (tan alpha = pitch / (2 pi rho) = 0.30 at rho = 26.5 mm,
/// alpha = 16.7 deg). A sphere squeezed in a wedge slides out unless friction locks it, which needs
/// mu > tan(alpha / 2) = 0.147 (it cannot roll on both faces at once):
///  - mu = 0.1 (Table 1), slow cover: the ball is squeezed out along the helix, overlaps stay small;
///  - mu = 0.3, or mu = 0.1 with a cover too fast for the ball to get out of the way: the ball is held
///    and stretched; the overlap guard stops the run at the configured guards.max_overlap_fraction
///    (0.3 here, not the default) with a message naming the particle and the wall.
/// The slow runs keep the default energy-residual guard (5 %): the first touch of the moving cover on
/// the resting ball is a contact-onset error of ~1e-9 J while the energy scale is ~4e-9 J (the ledger's
/// relative residual reads 0.29 at that step); the guard's yardstick has a floor of one contact's
/// energy at 1 % overlap (1.2e-6 J), so it does not trip on it. A cover arriving at 2 m/s makes an
/// onset error of 1.35e-6 J against a scale of 6.5e-6 J, above that floor; the guard's limit also
/// allows for the most one contact onset can add in the step, kn a^2 / 8 with a the step's largest
/// approach (physics/onset_error.hpp; here a = 2 m/s dt = 91 um, 2.1e-6 J), so it lets the touch pass
/// (the run's residual ends at 6e-4). The stretched-ball run with that cover lifts the limit to 0.5
/// all the same, so that only the overlap guard can stop it.
#include <catch2/catch.hpp>

#include "core/time_step.hpp"
#include "stability_support.hpp"

using namespace pressdem;
using namespace pressdem::stability;
using std::numbers::pi;

namespace {

constexpr double kWormLength = 0.100;             ///< m, two turns
constexpr double kBack = 30.0 * pi / 180.0;       ///< rad, ball position back from the thread's end
constexpr double kGap = 2e-4;                     ///< m, cover above the top of the ball at the start
constexpr double kLimit = 0.3;                    ///< guards.max_overlap_fraction of these runs
const double kC = kPitch / (2.0 * pi);

struct Squeeze {
  std::vector<Wall> walls;   ///< casing, shaft, worm, inlet_cover, outlet_cover
  ParticleStore particles;
  SimulationConfig config;
  static constexpr int kWorm = 2, kCover = 4;
};

/// The scene: worm of thickness angle beta (rad) turned so that the ball's spot (kBack before the end)
/// is at the bottom of the casing; the cover moving toward -z at cover_speed (m/s).
Squeeze squeeze(double beta, double friction, double cover_speed, double max_energy_residual = 0.05) {
  Squeeze s;
  WormSpec spec;
  spec.z_start = 0.0;
  spec.tip_radius = kTip;
  WormSection sec;
  sec.length = kWormLength;
  sec.pitch = kPitch;
  sec.thickness_angle = beta;
  sec.root_radius = kRoot;
  sec.hand = kLeft;
  spec.sections = {sec};
  // Left-handed: the end angle is start - length / c; the ball's body angle end + kBack = -pi/2.
  spec.start_angle = -pi / 2 - kBack + kWormLength / kC;
  Wall worm;
  worm.name = "worm";
  worm.shape = Worm(spec);
  const Worm& w = worm_of(worm);

  // Ball centre at rho = tip - R, world (= body) angle -pi/2, at distance R above the front face.
  const double rho = kTip - kRadius;
  const Vec3 dir(0.0, -1.0, 0.0);
  double lo = kWormLength - kC * kBack, hi = lo + 2.0 * kRadius;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (w.closest(rho * dir + mid * Vec3::UnitZ()).distance < kRadius ? lo : hi) = mid;
  }
  const Vec3 x = rho * dir + hi * Vec3::UnitZ();
  s.particles.add(x, Vec3::Zero(), kRadius, kDensity);

  Wall casing, shaft, inlet, cover;
  casing.name = "casing";
  casing.shape = Casing{kTip, 0.0, 0.140};
  shaft.name = "shaft";
  shaft.shape = Shaft{kRoot, 0.0, 0.140};
  inlet.name = "inlet_cover";
  inlet.shape = AnnularDisc{0.0, kRoot, kTip, +1};
  cover.name = "outlet_cover";
  cover.shape = AnnularDisc{x.z() + kRadius + kGap, kRoot, kTip, -1};
  cover.motion.velocity = Vec3(0.0, 0.0, -cover_speed);
  s.walls = {casing, shaft, worm, inlet, cover};

  s.config = reference_config();
  s.config.particle_contact.friction = s.config.wall_contact.friction = friction;
  s.config.guards.max_overlap_fraction = kLimit;
  s.config.guards.max_energy_residual = max_energy_residual;
  s.config.dt = kDefaultDtFraction * Simulation(s.config, s.particles, s.walls).critical_dt();
  return s;
}

double cover_height(const Simulation& sim) {
  const Wall& c = sim.walls()[Squeeze::kCover];
  return std::get<AnnularDisc>(c.shape).z_c + c.motion.offset.z();
}

double reported_overlap(const std::string& guard) {
  const auto at = guard.find("overlap ");
  return at == std::string::npos ? -1.0 : std::stod(guard.substr(at + 8));
}

}  // namespace

TEST_CASE("the squeeze starts with the ball on the front face, clear of the cover", "[stability]") {
  const double beta = GENERATE(0.0, 45.0) * pi / 180.0;
  const Squeeze s = squeeze(beta, 0.1, 0.05);
  const Vec3 x = s.particles.position[0];
  const SurfacePoint sp = worm_of(s.walls[Squeeze::kWorm]).closest(x);
  CHECK(sp.distance == Approx(kRadius).epsilon(1e-9));
  CHECK(sp.feature == 0);                 // the front face
  CHECK(sp.normal.z() > 0.9);             // facing +z (the cover)
  CHECK(std::hypot(x.x(), x.y()) == Approx(kTip - kRadius));
  CHECK(worm_of(s.walls[Squeeze::kWorm]).end_z() - x.z() < kRadius);  // near the thread's end
}

TEST_CASE("mu = 0.1, slow cover: the ball is squeezed out along the helix, bounded", "[stability]") {
  single_thread();
  const double beta_deg = GENERATE(0.0, 45.0);
  Squeeze s = squeeze(beta_deg * pi / 180.0, 0.1, 0.05);
  const Vec3 x0 = s.particles.position[0];
  Simulation sim(s.config, s.particles, s.walls);
  const Outcome o = run_bounded(sim, 4000, inside_press(kTip, 0.0, 0.140));  // the cover travels 9 mm
  const Vec3 x = sim.particles().position[0];
  STABILITY_INFO("beta " << beta_deg << " deg: " << o.describe() << "; ball moved " << (x - x0).norm() * 1e3
               << " mm, cover at z = " << cover_height(sim) << " m");
  CHECK_FALSE(o.tripped);
  CHECK(o.finite);
  CHECK(o.escaped.empty());
  CHECK(o.worst_overlap < 0.1);
  CHECK(o.final_residual < 0.01);
  CHECK_FALSE(inside_thread(sim.walls()[Squeeze::kWorm], x));
  CHECK(cover_height(sim) < x0.z() + kRadius - 0.005);  // the cover went far past where the ball was
  CHECK(x.z() < x0.z() - 0.002);                        // and the ball went down the helix ahead of it
}

TEST_CASE("a stretched ball is stopped by the overlap guard at the configured limit, naming ball and wall",
          "[stability]") {
  single_thread();
  const double beta_deg = GENERATE(0.0, 45.0);
  struct Case {
    const char* what;
    double friction, speed, max_energy_residual;
    std::uint64_t max_steps;
  };
  for (const Case c : {Case{"mu = 0.3 locks the wedge, cover at 0.05 m/s", 0.3, 0.05, 0.05, 3000},
                       Case{"mu = 0.1, cover at 2 m/s: no time to get out", 0.1, 2.0, 0.5, 200}}) {
    DYNAMIC_SECTION("beta " << beta_deg << " deg, " << c.what) {
      Squeeze s = squeeze(beta_deg * pi / 180.0, c.friction, c.speed, c.max_energy_residual);
      Simulation sim(s.config, s.particles, s.walls);
      const Outcome o = run_bounded(sim, c.max_steps, inside_press(kTip, 0.0, 0.140));
      STABILITY_INFO(o.describe());
      REQUIRE(o.tripped);
      CHECK(contains(o.guard, "step " + std::to_string(o.steps) + " "));
      CHECK(contains(o.guard, " of the smaller radius between particle 0 at ("));
      CHECK((contains(o.guard, "and wall 'worm'") || contains(o.guard, "and wall 'outlet_cover'")));
      CHECK(contains(o.guard, "exceeds guards.max_overlap_fraction = 0.3"));
      const double reported = reported_overlap(o.guard);  // printed with 3 digits
      CHECK(reported >= kLimit);
      CHECK(reported < kLimit + 0.05);  // caught within a step or so of crossing the limit
      CHECK(sim.max_overlap_fraction() > kLimit);
      CHECK(contains(o.guard, "dt_crit = "));
      CHECK(o.finite);
      CHECK(o.escaped.empty());
      CHECK_FALSE(inside_thread(sim.walls()[Squeeze::kWorm], sim.particles().position[0]));
    }
  }
}

TEST_CASE("the default energy-residual guard does not trip on the cover's first touch of the resting ball",
          "[stability]") {
  // Regression check of the guard's energy floor: before it, the touch's onset error (~1e-9 J against a
  // scale of ~4e-9 J) stopped this run at step 89.
  single_thread();
  const double friction = GENERATE(0.1, 0.3);
  Squeeze s = squeeze(45.0 * pi / 180.0, friction, 0.05);
  REQUIRE(s.config.guards.max_energy_residual == 0.05);
  Simulation sim(s.config, s.particles, s.walls);
  const Outcome o = run_bounded(sim, 1000);  // the cover touches at step ~89
  STABILITY_INFO("mu " << friction << ": " << o.describe());
  CHECK_FALSE(contains(o.guard, "energy residual"));
  CHECK(o.steps > 900);
  CHECK(o.worst_residual > 0.05);  // the ledger's own relative residual does see the onset at step ~89
  CHECK(o.final_residual < 0.01);
}

TEST_CASE("contract: the default residual guard lets a cover arriving at 2 m/s touch a resting ball",
          "[stability]") {
  // Before the onset allowance: stopped at step 3 by the energy-residual guard (onset error -1.35e-6 J
  // against a scale of 6.5e-6 J; floor 1.2e-6 J). With the limit lifted the run's final residual is 6e-4.
  single_thread();
  Squeeze s = squeeze(45.0 * pi / 180.0, 0.1, 2.0);
  Simulation sim(s.config, s.particles, s.walls);
  const Outcome o = run_bounded(sim, 200);
  STABILITY_INFO(o.describe());
  CHECK_FALSE(contains(o.guard, "energy residual"));
  CHECK(o.steps > 20);             // well past the touch (step 3); the overlap guard stops it at ~26
  CHECK(o.worst_residual > 0.05);  // the ledger does see the onset
  CHECK(o.final_residual < 0.01);
}
