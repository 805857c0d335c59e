/// Energy ledger of the main scene (ARCHITECTURE.md §4): over one revolution of the worm (2 s at
/// pi rad/s) the ledger closes within 1 % of the cumulative shaft work, and halving the time step
/// (time.dt_fraction 0.7 -> 0.35) shrinks the residual (compared after 0.5 s, see the test).
///
/// The residual (physics/energy_ledger.hpp) is the energy created from nothing: mechanical energy
/// change + slip + damping - gravity work - wall work. The shaft work (worm + shaft walls, WallLoad.work)
/// is what drives the press, so it is the yardstick (requirement: |residual| / shaft work < 1 %). Sources of
/// a residual are the modelling errors of an explicit step: contact onset within a step, the Coulomb cap
/// and the rotation of the tangential spring, the trapezoidal wall work of a moving wall; all shrink
/// with dt, which the second check asserts.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "okb1_main_run.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

struct LedgerSample {
  double time, residual, shaft_work, wall_work, slip, damping;
};

struct LedgerRun {
  std::vector<LedgerSample> samples;
  double seconds = 0.0;
  std::size_t particles = 0;
  std::uint64_t steps = 0;
  double dt = 0.0;
};

LedgerRun run_ledger(const std::string& dt_fraction, double duration, double sample_every) {
  const Scene scene = okb1_main({{"dt_fraction:", dt_fraction}, {"duration:", std::to_string(duration)}});
  const auto start = std::chrono::steady_clock::now();
  MainRun run(scene);
  LedgerRun r;
  r.particles = scene.particles.size();
  r.steps = scene.steps;
  r.dt = scene.config.dt;
  const std::uint64_t per_sample = static_cast<std::uint64_t>(std::llround(sample_every / scene.config.dt));
  for (std::uint64_t done = 0; done < scene.steps;) {
    const std::uint64_t n = std::min(per_sample, scene.steps - done);
    run.run(n);
    done += n;
    const EnergyLedger& l = run.sim().ledger();
    r.samples.push_back({run.sim().time(), l.residual(), run.shaft_work(), l.wall_work, l.slip, l.damping});
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string table(const LedgerRun& r) {
  std::ostringstream s;
  s << std::setprecision(6) << "  " << r.particles << " balls, dt " << r.dt << " s, " << r.steps << " steps, "
    << r.seconds << " s wall\n";
  for (const LedgerSample& x : r.samples)
    s << "  t " << x.time << " s: residual " << x.residual << " J, shaft work " << x.shaft_work
      << " J, |residual|/shaft work " << std::abs(x.residual) / x.shaft_work << ", all walls " << x.wall_work
      << " J, slip " << x.slip << " J, damping " << x.damping << " J\n";
  return s.str();
}

}  // namespace

TEST_CASE("okb1_main: the energy ledger closes within 1 % of the shaft work over a revolution, and halving dt "
          "shrinks the residual",
          "[validation][ledger]") {
  omp_set_num_threads(1);
  // One revolution (2 s at pi rad/s) at the scene's dt_fraction 0.7 (about 25 s on one core); the dt
  // comparison over the first 0.5 s (halving dt doubles the cost, and a whole revolution at 0.35 would
  // add 50 s to the suite): the dt_fraction 0.35 run is compared with the 0.7 run's sample at 0.5 s.
  const double revolution = 2.0, compared = 0.5;
  const LedgerRun coarse = run_ledger("0.7", revolution, 0.25);
  const LedgerRun fine = run_ledger("0.35", compared, 0.25);
  const LedgerSample& c = coarse.samples.back();
  const LedgerSample& c_half = coarse.samples.at(1);
  const LedgerSample& f = fine.samples.back();
  std::printf("okb1_main energy ledger\n dt_fraction 0.7:\n%s dt_fraction 0.35:\n%s", table(coarse).c_str(),
              table(fine).c_str());
  INFO("dt_fraction 0.7:\n" << table(coarse) << "dt_fraction 0.35:\n" << table(fine));
  REQUIRE(c.shaft_work > 0.0);
  REQUIRE(std::abs(c.time - revolution) < 1e-3);
  REQUIRE(std::abs(c_half.time - compared) < 1e-3);
  REQUIRE(std::abs(f.time - compared) < 1e-3);
  // Expected 0 (an exact ledger); tolerance 1 % of the shaft work after one revolution (the
  // validation requirement for ARCHITECTURE.md §4's ledger). Measured (this build): 1.7e-4.
  CHECK(std::abs(c.residual) / c.shaft_work < 0.01);
  // Convergence: the residual is a time-discretisation error, so it shrinks with dt: measured 5.1e-5 J
  // at dt_fraction 0.7 and 1.5e-5 J at 0.35 after 0.5 s.
  CHECK(std::abs(f.residual) / f.shaft_work < 0.01);
  CHECK(std::abs(f.residual) < std::abs(c_half.residual));
}
