/// Stability test 2: stiffness 1e6 N/m (500 times Table 1) with the automatic time step
/// (time.dt_fraction left at its default, 0.7 of dt_crit): the settling bed of bed_scene.hpp read
/// from a scene file stays bounded and the ledger closes to 1 %.
///
/// dt_crit scales as 1 / sqrt(k): 4.62e-5 s * sqrt(2000 / 1e6) = 2.07e-6 s, so dt = 1.45e-6 s; the
/// bed's first layer reaches the floor after ~15 ms, about 10^4 steps, and the run covers the
/// impacts of the lower layers (the contacts last ~0.03 ms, 20 steps).
#include <catch2/catch.hpp>

#include "bed_scene.hpp"
#include "io/scene.hpp"

using namespace pressdem;
using namespace pressdem::stability;

TEST_CASE("kn = ks = 1e6 N/m with the automatic dt: the bed stays bounded, residual < 1 %", "[stability]") {
  single_thread();
  const Scene s = parse_scene(
      bed_scene_text("density: 500, normal_stiffness: 1.0e6, shear_stiffness: 1.0e6, friction: 0.1", "steps: 30000"),
      "stiff_bed.yaml");
  CHECK(s.dt_critical == Approx(2.0 / std::sqrt(12.0 * 7.0 * 1e6 / kMass)).epsilon(1e-12));
  CHECK(s.config.dt == Approx(0.7 * s.dt_critical).epsilon(1e-15));
  CHECK(s.config.particle_contact.kn == 1e6);
  CHECK(s.config.wall_contact.ks == 1e6);

  Simulation sim(s.config, s.particles, s.walls);
  const Outcome o = run_bounded(sim, s.steps, inside_bed());
  const EnergyLedger& l = sim.ledger();
  STABILITY_INFO(o.describe() << "; dt " << s.config.dt << " s, gravity work " << l.gravity_work << " J, damping "
                    << l.damping << " J, slip " << l.slip << " J");
  CHECK_FALSE(o.tripped);
  CHECK(o.steps == s.steps);
  CHECK(o.finite);
  CHECK(o.escaped.empty());
  CHECK(o.worst_overlap < 0.01);       // 500 times stiffer: overlaps of 1e-4 R at rest
  CHECK(l.damping > 0.0);              // contacts did happen: the bed was damped
  CHECK(o.worst_residual < 0.01);
  CHECK(o.final_residual < 0.01);
}
