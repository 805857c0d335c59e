/// Stability test 1: the time step around the critical one on a small settling bed (bed_scene.hpp:
/// 4 x 4 x 4 reference balls falling into an open plane box, gravity on, local damping 0.14).
///
/// dt_crit (core/time_step.hpp) is the limit of the stiffest single-contact mode, here the ball-ball
/// tangential spring coupled to rotation (m_eff = m/7): 2 / sqrt(7 ks / m) = 1.60e-4 s. Findings that
/// these tests pin down (see also the [!mayfail] cases, which state the contract the engine does not
/// meet yet; they report but do not fail the suite):
///  - at 0.9 dt_crit the reference bed (mu = 0.1) stays bounded, but the ledger residual is ~9 % of the
///    energy scale (contact-onset error, O((omega dt)^2) of each impact's energy), so the default
///    energy-residual guard (5 %) stops it at the first floor impacts, exactly as it stops 1.1 dt_crit;
///  - at 1.1 dt_crit the reference bed does not diverge: the unstable mode is a sticking tangential
///    spring and mu = 0.1 caps it; only the energy-residual guard tells 1.1 apart;
///  - a sticking bed (mu = 10) diverges already at 0.7-0.9 dt_crit: a ball with several sticking
///    contacts has rotational modes stiffer than the pair mode (4 contacts about an axis: omega^2 =
///    20 ks / m against 7 ks / m, limit 0.59 dt_crit); the guards stop it before anything is non-finite.
#include <catch2/catch.hpp>

#include <iomanip>

#include "bed_scene.hpp"
#include "core/time_step.hpp"
#include "io/scene.hpp"
#include "io/yaml_map.hpp"

using namespace pressdem;
using namespace pressdem::stability;

namespace {

constexpr std::uint64_t kSteps = 12000;  ///< 1.7 s at 0.9 dt_crit: the bed has settled

double bed_dt_crit() { return Simulation(bed_config(), bed_particles(), bed_walls()).critical_dt(); }

Simulation bed(double dt_fraction, double friction = 0.1, double max_energy_residual = 0.05) {
  SimulationConfig c = bed_config();
  c.particle_contact.friction = c.wall_contact.friction = friction;
  c.guards.max_energy_residual = max_energy_residual;
  c.dt = dt_fraction * bed_dt_crit();  // set directly: no scene refusal involved
  return Simulation(c, bed_particles(), bed_walls());
}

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

TEST_CASE("the bed's dt_crit is the ball-ball tangential-rotational limit 2 / sqrt(7 ks / m)", "[stability]") {
  single_thread();
  CHECK(bed_dt_crit() == Approx(2.0 / std::sqrt(7.0 * kStiffness / kMass)).epsilon(1e-12));
  CHECK(bed_dt_crit() == Approx(1.6018e-4).epsilon(1e-4));
  const Scene s = parse_scene(bed_scene_text(kMaterial, "steps: 10"), "bed.yaml");
  CHECK(s.particles.size() == 64);
  CHECK(s.dt_critical == Approx(bed_dt_crit()).epsilon(1e-15));
  CHECK(s.config.dt == Approx(0.2 * bed_dt_crit()).epsilon(1e-15));  // time.dt_fraction default 0.2
}

TEST_CASE("0.9 dt_crit (set in SimulationConfig): the settling bed stays bounded", "[stability]") {
  single_thread();
  // The energy-residual limit is lifted to 0.25 so that only a real instability could stop the run:
  // at this step the contact-onset error alone is ~9 % of the energy scale (the [!mayfail] case below).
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
  // Bounded, but not at rest: a chatter of ~1 cm/s and a few rad/s persists (the [!mayfail] case
  // on dt_crit below); the balls hit the floor at 0.13 m/s.
  CHECK(max_speed(sim) < 0.1);
  CHECK(std::abs(l.kinetic()) < 1e-2 * l.gravity_work);
  CHECK(o.worst_residual < 0.15);                 // measured 0.093: onset error, bounded, not growing
}

TEST_CASE("0.5 dt_crit: the settling bed comes to rest", "[stability]") {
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

TEST_CASE("contract: 0.9 dt_crit with the default guards runs to the end with residual < 1 %",
          "[stability][!mayfail]") {
  // Fails today: the energy-residual guard (0.05) stops the bed at step ~129, the first floor
  // impacts, on contact-onset error (residual -4.1e-6 J of a 7.2e-5 J scale); with the guard lifted
  // the worst residual is 0.093. At 0.2 dt_crit the same bed stays under 0.5 %. With the packed-bed
  // bound as dt_crit it holds (the design case below: 0.0074); that changes every scene's step.
  single_thread();
  Simulation sim = bed(0.9);
  const Outcome o = run_bounded(sim, kSteps, inside_bed());
  STABILITY_INFO(o.describe());
  CHECK_FALSE(o.tripped);
  CHECK(o.worst_residual < 0.01);
}

TEST_CASE("1.1 dt_crit (set in SimulationConfig): the guard stops the bed and says so", "[stability]") {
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

TEST_CASE("1.1 dt_crit with mu = 0.1: without the residual guard nothing diverges (the Coulomb cap)",
          "[stability]") {
  // Characterises why only the ledger notices: the only mode above its limit at 1.1 dt_crit is the
  // sticking ball-ball tangential spring with rotation, and mu Fn caps it at a few 1e-8 m.
  single_thread();
  Simulation sim = bed(1.1, 0.1, 1e9);
  const Outcome o = run_bounded(sim, kSteps, inside_bed());
  STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
  CHECK_FALSE(o.tripped);
  CHECK(o.finite);
  CHECK(o.escaped.empty());
  CHECK(o.worst_overlap < 0.05);
  // Above dt_crit the capped mode is chaotic: the final largest speed was 0.004 and 0.055 m/s in two
  // builds that differ only in rounding. A diverging mode grows step over step far beyond 0.2 m/s
  // (the speed of a fall from the bed's top, 28 mm, is 0.74 m/s).
  CHECK(max_speed(sim) < 0.2);
}

TEST_CASE("a sticking bed (mu = 10) diverges below dt_crit and the guards stop it without NaN", "[stability]") {
  single_thread();
  SECTION("0.5 dt_crit: bounded") {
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
      DYNAMIC_SECTION(fraction << " dt_crit, guards.max_energy_residual = " << residual_limit << ": stopped") {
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

TEST_CASE("contract: below dt_crit the bed is stable", "[stability][!mayfail]") {
  // Fails today: dt_crit is the single-contact limit; a ball with several sticking contacts has
  // stiffer rotational modes (4 contacts about an axis: omega^2 = 20 ks / m against the pair's
  // 7 ks / m, limit 0.59 dt_crit). Measured: the reference bed comes to rest at 0.5 dt_crit but keeps
  // chattering (up to 2 cm/s, 8 rad/s) from 0.6 dt_crit on; the sticking bed (mu = 10) diverges from
  // 0.7 dt_crit on. Both step sizes are accepted by the scene reader without force_dt. With the
  // packed-bed bound as dt_crit (0.289 of today's) it holds once the runs last 1.7 s, as 12000 steps
  // do at today's 0.9 dt_crit (the design case below).
  single_thread();
  SECTION("mu = 0.1 at 0.9 dt_crit comes to rest as at 0.5 dt_crit") {
    Simulation sim = bed(0.9, 0.1, 1e9);
    const Outcome o = run_bounded(sim, kSteps, inside_bed());
    STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
    CHECK(max_speed(sim) < 1e-6);
  }
  SECTION("mu = 10 at 0.9 dt_crit stays bounded") {
    Simulation sim = bed(0.9, 10.0, 1e9);
    const Outcome o = run_bounded(sim, 6000, inside_bed());
    STABILITY_INFO(o.describe());
    CHECK_FALSE(o.tripped);
    CHECK(o.worst_residual < 0.05);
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
  SECTION("1.1 dt_crit with force_dt: true is accepted, and the run is stopped as the direct one") {
    const Scene s = parse_scene(bed_scene_text(kMaterial, "dt: " + fmt(1.1 * dt_crit) + ", force_dt: true, steps: 12000"),
                                "bed.yaml");
    REQUIRE(s.config.dt == 1.1 * dt_crit);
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

TEST_CASE("design: the packed-bed limit (core/time_step.hpp) is dt_crit / sqrt(12) for equal balls", "[stability]") {
  // Not yet the scene's dt_crit (that would change every scene's dt_fraction step, the okb1 reference
  // included): the bound the two contracts above need, checked here on the same bed.
  const ContactModes both{true, true};
  CHECK(max_touching_partners(kRadius, kRadius) == 12);
  // Partners of radius 1 around a ball of radius 2: caps of half-angle asin(1/3), 2 / (1 - sqrt(8/9)) = 34.97.
  CHECK(max_touching_partners(1.0, 2.0) == 34);
  const double packed = packed_critical_time_step(kMass, kStiffness, kStiffness, both, 12);
  CHECK(packed == Approx(2.0 / std::sqrt(84.0 * kStiffness / kMass)).epsilon(1e-12));
  CHECK(packed == Approx(bed_dt_crit() / std::sqrt(12.0)).epsilon(1e-12));
}

TEST_CASE("design: at 0.9 of the packed-bed limit the bed meets both dt contracts", "[stability]") {
  // Measured on this bed for 1.7 s (guards lifted): mu = 0.1 comes to rest up to 0.50 dt_crit and keeps
  // chattering from 0.6 on; mu = 10 stays bounded up to 0.60 and diverges from 0.65 on. The packed-bed
  // bound, 0.289 dt_crit, holds them with a margin of about 2 (the bed's balls hold fewer than 12
  // contacts). The worst residual with the default guards over 12000 steps: 0.0051 at 0.69 of the
  // bound (today's default step, 0.2 dt_crit), 0.0074 at 0.9, 0.0088 at 1.0.
  single_thread();
  const double fraction = 0.9 / std::sqrt(12.0);  // of the bed's dt_crit
  SECTION("mu = 0.1 comes to rest within 1.7 s") {
    Simulation sim = bed(fraction, 0.1, 1e9);
    const Outcome o = run_bounded(sim, static_cast<std::uint64_t>(1.7 / sim.config().dt), inside_bed());
    STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
    CHECK_FALSE(o.tripped);
    CHECK(o.escaped.empty());
    CHECK(max_speed(sim) < 1e-6);
  }
  SECTION("mu = 10 stays bounded for 1.7 s") {
    Simulation sim = bed(fraction, 10.0, 1e9);
    const Outcome o = run_bounded(sim, static_cast<std::uint64_t>(1.7 / sim.config().dt), inside_bed());
    STABILITY_INFO(o.describe() << "; max speed at the end " << max_speed(sim) << " m/s");
    CHECK_FALSE(o.tripped);
    CHECK(o.worst_residual < 0.05);
    CHECK(max_speed(sim) < 1e-3);
  }
  SECTION("mu = 0.1 with the default guards: 12000 steps, residual < 1 %") {
    Simulation sim = bed(fraction);
    const Outcome o = run_bounded(sim, kSteps, inside_bed());
    STABILITY_INFO(o.describe());
    CHECK_FALSE(o.tripped);
    CHECK(o.worst_residual < 0.01);
  }
}
