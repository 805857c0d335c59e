/// Stability test 1: the time step around the critical one on a small settling bed (bed_scene.hpp:
/// 4 x 4 x 4 reference balls falling into an open plane box, gravity on, local damping 0.14).
///
/// Two limits (core/time_step.hpp). The one-contact limit is that of the stiffest single-contact
/// mode, here the ball-ball tangential spring coupled to rotation (m_eff = m/7): 2 / sqrt(7 ks / m) =
/// 1.60e-4 s. A ball with several sticking contacts has stiffer modes (4 contacts about an axis:
/// omega^2 = 20 ks / m, 0.59 of the limit), so the scene's dt_crit is the packed-bed bound, the
/// one-contact limit / sqrt(12) = 4.62e-5 s for equal balls. The contracts: below dt_crit every bed
/// here is stable, with the default guards and an energy residual under 1 %. What the tests pin down
/// beyond dt_crit:
///  - at 0.9 of the one-contact limit the reference bed (mu = 0.1) stays bounded, but chatters, and the
///    ledger residual is ~9 % of the energy scale (contact-onset error), so the default residual guard
///    (5 %) stops it at the first floor impacts, as it stops 1.1 of the limit;
///  - at 1.1 of the one-contact limit the reference bed does not diverge: mu = 0.1 caps the unstable
///    sticking tangential spring; only the residual guard tells 1.1 apart;
///  - a sticking bed (mu = 10) diverges from 0.65 of the one-contact limit (2.25 dt_crit) on; the
///    guards stop it before anything is non-finite.
#include <catch2/catch.hpp>

#include <iomanip>

#include "bed_scene.hpp"
#include "core/time_step.hpp"
#include "io/scene.hpp"
#include "io/yaml_map.hpp"

using namespace pressdem;
using namespace pressdem::stability;

namespace {

constexpr std::uint64_t kSteps = 12000;  ///< 1.7 s at 0.9 of the one-contact limit: the bed has settled
constexpr double kSettled = 1.7;         ///< s, the duration of the contract runs

double bed_dt_crit() { return Simulation(bed_config(), bed_particles(), bed_walls()).critical_dt(); }
double bed_single_contact_dt() { return scene_single_contact_dt(bed_config(), bed_particles(), bed_walls().size()); }

/// The bed at dt (s), set directly (no scene refusal involved).
Simulation bed_at(double dt, double friction = 0.1, double max_energy_residual = 0.05) {
  SimulationConfig c = bed_config();
  c.particle_contact.friction = c.wall_contact.friction = friction;
  c.guards.max_energy_residual = max_energy_residual;
  c.dt = dt;
  return Simulation(c, bed_particles(), bed_walls());
}
/// The bed at a fraction of the one-contact limit.
Simulation bed(double single_contact_fraction, double friction = 0.1, double max_energy_residual = 0.05) {
  return bed_at(single_contact_fraction * bed_single_contact_dt(), friction, max_energy_residual);
}
std::uint64_t settled_steps(const Simulation& sim) { return static_cast<std::uint64_t>(kSettled / sim.config().dt); }

double max_speed(const Simulation& sim) {
  double v = 0.0;
  for (const Vec3& u : sim.particles().velocity) v = std::max(v, u.norm());
  return v;
}

std::string fmt(double x) {
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

const std::string kMaterial = "density: 500, normal_stiffness: 2000, shear_stiffness: 2000, friction: 0.1";

}  // namespace

TEST_CASE("the bed's dt_crit is the one-contact limit 2 / sqrt(7 ks / m) over sqrt(12)", "[stability]") {
  single_thread();
  CHECK(bed_single_contact_dt() == Approx(2.0 / std::sqrt(7.0 * kStiffness / kMass)).epsilon(1e-12));
  CHECK(bed_single_contact_dt() == Approx(1.6018e-4).epsilon(1e-4));
  // 12 equal balls can touch one at once (the kissing number); partners of radius 1 around a ball of
  // radius 2 take caps of half-angle asin(1/3): 2 / (1 - sqrt(8/9)) = 34.97.
  CHECK(max_touching_partners(kRadius, kRadius) == 12);
  CHECK(max_touching_partners(1.0, 2.0) == 34);
  CHECK(bed_dt_crit() == Approx(2.0 / std::sqrt(84.0 * kStiffness / kMass)).epsilon(1e-12));
  CHECK(bed_dt_crit() == Approx(bed_single_contact_dt() / std::sqrt(12.0)).epsilon(1e-12));
  const Scene s = parse_scene(bed_scene_text(kMaterial, "steps: 10"), "bed.yaml");
  CHECK(s.particles.size() == 64);
  CHECK(s.dt_critical == Approx(bed_dt_crit()).epsilon(1e-15));
  CHECK(s.dt_single_contact == Approx(bed_single_contact_dt()).epsilon(1e-15));
  CHECK(s.config.dt == Approx(0.7 * bed_dt_crit()).epsilon(1e-15));  // time.dt_fraction default 0.7
}

TEST_CASE("0.9 of the one-contact limit: the settling bed stays bounded", "[stability]") {
  single_thread();
  // The energy-residual limit is lifted to 0.25 so that only a real instability could stop the run:
  // at this step the contact-onset error alone is ~9 % of the energy scale.
  Simulation sim = bed(0.9, 0.1, 0.25);
  const Outcome o = run_bounded(sim, kSteps, inside_bed());
  const EnergyLedger& l = sim.ledger();
  STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s, kinetic " << l.kinetic()
                    << " J, gravity work " << l.gravity_work << " J");
  CHECK_FALSE(o.tripped);
  CHECK(o.steps == kSteps);
  CHECK(o.finite);
  CHECK(o.escaped.empty());
  CHECK(o.worst_overlap < 0.05);                  // settled bed: static overlaps ~0.01 R
  // Bounded, but not at rest: a chatter of ~1 cm/s and a few rad/s persists (above dt_crit, the
  // packed-bed modes); the balls hit the floor at 0.13 m/s.
  CHECK(max_speed(sim) < 0.1);
  CHECK(std::abs(l.kinetic()) < 1e-2 * l.gravity_work);
  CHECK(o.worst_residual < 0.15);                 // measured 0.093: onset error, bounded, not growing
}

TEST_CASE("0.5 of the one-contact limit: the settling bed comes to rest", "[stability]") {
  single_thread();
  Simulation sim = bed(0.5, 0.1, 0.25);
  const Outcome o = run_bounded(sim, kSteps, inside_bed());
  STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
  CHECK_FALSE(o.tripped);
  CHECK(o.finite);
  CHECK(o.escaped.empty());
  CHECK(max_speed(sim) < 1e-6);
  CHECK(o.worst_residual < 0.05);  // measured 0.023
}

TEST_CASE("contract: below dt_crit, with the default guards, the bed runs 1.7 s with residual < 1 %",
          "[stability]") {
  // Measured worst residuals (1.7 s): 0.0023 at 0.5 dt_crit, 0.0051 at 0.7 (the default step), 0.0074 at
  // 0.9, 0.0121 at 0.99 (a bounded chatter, see below). Above dt_crit, at 0.9 of the one-contact limit, the
  // onset error alone is 0.09 and the default guard stops the bed.
  single_thread();
  const double fraction = GENERATE(0.5, 0.7, 0.9, 0.99);
  Simulation sim = bed_at(fraction * bed_dt_crit());
  const Outcome o = run_bounded(sim, settled_steps(sim), inside_bed());
  STABILITY_INFO(fraction << " dt_crit: " << o.describe());
  CHECK_FALSE(o.tripped);
  CHECK(o.steps == settled_steps(sim));
  CHECK(o.worst_residual < (fraction < 0.95 ? 0.01 : 0.02));
}

TEST_CASE("1.1 of the one-contact limit: the guard stops the bed and says so", "[stability]") {
  single_thread();
  Simulation sim = bed(1.1);
  const Outcome o = run_bounded(sim, kSteps, inside_bed());
  STABILITY_INFO(o.describe());
  REQUIRE(o.tripped);
  // Which guard: the energy-residual one, at the first floor impacts (step ~106, residual ~0.11).
  CHECK(contains(o.guard, "energy residual"));
  CHECK(contains(o.guard, "above guards.max_energy_residual = 0.05"));
  CHECK(contains(o.guard, "step " + std::to_string(o.steps) + " "));
  CHECK(contains(o.guard, "dt = " ));
  CHECK(contains(o.guard, "dt_crit = "));
  CHECK(contains(o.guard, "suggested dt <= "));
  CHECK(o.steps < 300);
  CHECK(o.finite);
  CHECK(o.escaped.empty());
}

TEST_CASE("1.1 of the one-contact limit, mu = 0.1: without the residual guard nothing diverges (the Coulomb cap)",
          "[stability]") {
  // Characterises why only the ledger notices: the only mode above its limit at 1.1 of it is the
  // sticking ball-ball tangential spring with rotation, and mu Fn caps it at a few 1e-8 m.
  single_thread();
  Simulation sim = bed(1.1, 0.1, 1e9);
  const Outcome o = run_bounded(sim, kSteps, inside_bed());
  STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
  CHECK_FALSE(o.tripped);
  CHECK(o.finite);
  CHECK(o.escaped.empty());
  CHECK(o.worst_overlap < 0.05);
  // Above the limit the capped mode is chaotic: the final largest speed was 0.004 and 0.055 m/s in two
  // builds that differ only in rounding. A diverging mode grows step over step far beyond 0.2 m/s
  // (the speed of a fall from the bed's top, 28 mm, is 0.74 m/s).
  CHECK(max_speed(sim) < 0.2);
}

TEST_CASE("a sticking bed (mu = 10) diverges below the one-contact limit and the guards stop it without NaN", "[stability]") {
  single_thread();
  SECTION("0.5 of the one-contact limit: bounded") {
    Simulation sim = bed(0.5, 10.0, 1e9);
    const Outcome o = run_bounded(sim, 6000, inside_bed());
    STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
    CHECK_FALSE(o.tripped);
    CHECK(o.finite);
    CHECK(o.escaped.empty());
    CHECK(o.worst_overlap < 0.05);
    CHECK(o.worst_residual < 0.05);
  }
  for (const double fraction : {0.9, 1.1}) {
    for (const double residual_limit : {0.05, 1e9}) {
      DYNAMIC_SECTION(fraction << " of the one-contact limit, guards.max_energy_residual = " << residual_limit << ": stopped") {
        Simulation sim = bed(fraction, 10.0, residual_limit);
        const Outcome o = run_bounded(sim, kSteps, inside_bed());
        STABILITY_INFO(o.describe());
        REQUIRE(o.tripped);
        CHECK(contains(o.guard, "dt_crit = "));
        CHECK(contains(o.guard, "suggested dt <= "));
        CHECK_FALSE(contains(o.guard, "non-finite"));
        CHECK(o.finite);
        CHECK(o.steps < 2000);
      }
    }
  }
}

TEST_CASE("contract: below dt_crit the bed is stable, also sticking (mu = 10)", "[stability]") {
  // Measured (1.7 s, guards lifted): mu = 0.1 comes to rest up to 0.50 of the one-contact limit (1.7
  // dt_crit) and keeps chattering from 0.6 on; mu = 10 stays bounded up to 0.60 (2.1 dt_crit) and
  // diverges from 0.65 on: dt_crit holds both with a margin of about 2 (the bed's balls hold fewer than
  // 12 contacts).
  single_thread();
  const double fraction = GENERATE(0.5, 0.9, 0.99);
  SECTION("mu = 0.1 comes to rest (up to 0.9 dt_crit) or stays bounded") {
    Simulation sim = bed_at(fraction * bed_dt_crit(), 0.1, 1e9);
    const Outcome o = run_bounded(sim, settled_steps(sim), inside_bed());
    STABILITY_INFO(fraction << " dt_crit: " << o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
    CHECK_FALSE(o.tripped);
    CHECK(o.escaped.empty());
    // At 0.99 dt_crit a chatter of 1.1e-4 m/s persists (the same after 3.4 s), bounded.
    CHECK(max_speed(sim) < (fraction < 0.95 ? 1e-6 : 1e-3));
  }
  SECTION("mu = 10 stays bounded and comes to rest") {
    Simulation sim = bed_at(fraction * bed_dt_crit(), 10.0, 1e9);
    const Outcome o = run_bounded(sim, settled_steps(sim), inside_bed());
    STABILITY_INFO(fraction << " dt_crit: " << o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
    CHECK_FALSE(o.tripped);
    CHECK(o.worst_residual < 0.05);
    CHECK(max_speed(sim) < 1e-3);
  }
}

TEST_CASE("scene file: time.dt above dt_crit is refused unless forced, and a forced run is stopped",
          "[stability]") {
  single_thread();
  const double dt_crit = bed_dt_crit();
  SECTION("1.1 dt_crit without force_dt: SceneError naming time.dt and dt_crit") {
    const std::string text = bed_scene_text(kMaterial, "dt: " + fmt(1.1 * dt_crit) + ", steps: 100");
    try {
      (void)parse_scene(text, "bed.yaml");
      FAIL("the scene was accepted");
    } catch (const SceneError& e) {
      const std::string m = e.what();
      STABILITY_INFO(m);
      CHECK(contains(m, "bed.yaml:"));
      CHECK(contains(m, "time.dt"));
      CHECK(contains(m, "dt_crit"));
      CHECK(contains(m, "force_dt"));
    }
  }
  SECTION("time.dt_fraction 1.1 without force_dt: SceneError naming time.dt_fraction") {
    const std::string text = bed_scene_text(kMaterial, "dt_fraction: 1.1, steps: 100");
    try {
      (void)parse_scene(text, "bed.yaml");
      FAIL("the scene was accepted");
    } catch (const SceneError& e) {
      STABILITY_INFO(e.what());
      CHECK(contains(e.what(), "time.dt_fraction"));
    }
  }
  SECTION("0.9 dt_crit is accepted and runs as the direct configuration") {
    const Scene s = parse_scene(bed_scene_text(kMaterial, "dt: " + fmt(0.9 * dt_crit) + ", steps: 100"), "bed.yaml");
    CHECK(s.config.dt == 0.9 * dt_crit);
    CHECK(s.steps == 100);
  }
  SECTION("1.1 of the one-contact limit with force_dt: true is accepted, and the run is stopped as the direct one") {
    const double dt = 1.1 * bed_single_contact_dt();
    const Scene s = parse_scene(bed_scene_text(kMaterial, "dt: " + fmt(dt) + ", force_dt: true, steps: 12000"), "bed.yaml");
    REQUIRE(s.config.dt == dt);
    Simulation from_scene(s.config, s.particles, s.walls);
    const Outcome a = run_bounded(from_scene, s.steps, inside_bed());
    Simulation direct = bed(1.1);
    const Outcome b = run_bounded(direct, s.steps, inside_bed());
    STABILITY_INFO("scene: " << a.describe() << "\ndirect: " << b.describe());
    REQUIRE(a.tripped);
    CHECK(contains(a.guard, "energy residual"));
    CHECK(a.steps == b.steps);
    CHECK(a.guard == b.guard);  // same scene, bit for bit
    CHECK(a.finite);
  }
}
