/// A settling bed of 1000 reference balls: the energy ledger closes, and the trajectory does not depend
/// on the number of OpenMP threads (DESIGN.md section 3: one race-free strategy, fixed-order reductions).
#include <cmath>
#include <iomanip>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

Wall plane(const char* name, const Vec3& point, const Vec3& normal) {
  Wall w;
  w.name = name;
  w.shape = Plane{point, normal};
  return w;
}

/// 10 x 10 x 10 simple-cubic lattice at spacing 6.99 mm (1e-5 m initial overlaps) in a 70 mm box of
/// six plane walls, gravity on, local damping 0.14, friction 0.1, dt = 1e-5 s: configs/bed.yaml at a
/// twentieth of its size.
Simulation bed(int resort_every_steps) {
  SimulationConfig config = base_config(0.1);
  config.gravity = Vec3(0.0, 0.0, -9.81);
  config.damping = DampingModel::local;
  config.local_damping = 0.14;
  config.dt = 1e-5;
  config.skin = 0.001;
  config.resort_every_steps = resort_every_steps;
  config.guards.max_energy_residual = 0.05;
  const int n = 10;
  const double spacing = 0.00699, box = 0.007 * n;
  ParticleStore p;
  for (int iz = 0; iz < n; ++iz)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix)
        p.add(Vec3(0.003495, 0.003495, 0.003495) + spacing * Vec3(ix, iy, iz), Vec3::Zero(), kRadius, kDensity);
  std::vector<Wall> walls{plane("x_low", Vec3::Zero(), Vec3::UnitX()),
                          plane("x_high", Vec3(box, 0, 0), -Vec3::UnitX()),
                          plane("y_low", Vec3::Zero(), Vec3::UnitY()),
                          plane("y_high", Vec3(0, box, 0), -Vec3::UnitY()),
                          plane("floor", Vec3::Zero(), Vec3::UnitZ()),
                          plane("lid", Vec3(0, 0, 0.2), -Vec3::UnitZ())};
  return Simulation(config, p, walls);
}

std::vector<Vec3> positions_by_id(const Simulation& s) {
  const ParticleStore& p = s.particles();
  std::vector<Vec3> x(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) x[p.id[i]] = p.position[i];
  return x;
}

}  // namespace

TEST_CASE("settling bed of 1000 balls: the energy ledger closes within 1 % of its scale", "[physics][bed]") {
  omp_set_num_threads(2);
  Simulation sim = bed(1000);
  sim.initialise();
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    sim.step();
    worst = std::max(worst, sim.ledger().relative_residual());
  }
  const EnergyLedger& l = sim.ledger();
  INFO(std::setprecision(8) << "worst |residual| / scale " << worst << "; final: kinetic " << l.kinetic() << " J, spring " << l.spring
                                   << " J, gravity work " << l.gravity_work << " J, slip " << l.slip
                                   << " J, damping " << l.damping << " J, residual " << l.residual() << " J, scale "
                                   << l.scale << " J; pairs " << sim.neighbours().pair_count());
  // the 1e-5 m initial overlaps store 2.7e-4 J: the bed first springs apart (gravity work < 0) and the
  // damping and friction take most of it within these 0.02 s
  CHECK(l.damping + l.slip > 0.5 * l.initial_mechanical);
  CHECK(l.slip > 0.0);
  CHECK(worst < 0.01);
}

TEST_CASE("1 and 2 threads give the same bed trajectory", "[physics][bed][threads]") {
  // Re-sorting every 100 steps so that the permutation and the history carried across it are exercised.
  auto trajectory = [](int threads) {
    omp_set_num_threads(threads);
    Simulation sim = bed(100);
    sim.run(1000);
    return std::pair{positions_by_id(sim), sim.ledger()};
  };
  const auto [x1, l1] = trajectory(1);
  const auto [x2, l2] = trajectory(2);
  REQUIRE(x1.size() == x2.size());
  double worst = 0.0;
  std::size_t identical = 0;
  for (std::size_t k = 0; k < x1.size(); ++k) {
    worst = std::max(worst, (x1[k] - x2[k]).norm() / x1[k].norm());
    identical += x1[k] == x2[k];
  }
  INFO(std::setprecision(8) << "worst relative position difference " << worst << ", bit-identical positions " << identical << " of "
                                             << x1.size() << "; ledger residual " << l1.residual() << " vs "
                                             << l2.residual() << " J");
  CHECK(worst < 1e-12);
  CHECK(identical == x1.size());  // the design promises bit-identical results across thread counts
  CHECK(l1.residual() == l2.residual());
  CHECK(l1.slip == l2.slip);
}

TEST_CASE("re-sorting the particles does not change the bed trajectory beyond round-off", "[physics][bed]") {
  // Re-sorting permutes storage and carries the tangential history by id; only the summation order of
  // the contact forces changes. A lost or mis-signed history would change the friction forces at once.
  omp_set_num_threads(1);
  std::size_t moved_slots = 0;
  auto trajectory = [&](int resort_every_steps) {
    Simulation sim = bed(resort_every_steps);
    sim.run(1000);
    for (std::size_t i = 0; i < sim.particles().size(); ++i) moved_slots += sim.particles().id[i] != i;
    return positions_by_id(sim);
  };
  const std::vector<Vec3> sorted = trajectory(100), unsorted = trajectory(0);
  REQUIRE(moved_slots > 100);  // the re-sort really permuted the store
  double worst = 0.0;
  for (std::size_t k = 0; k < sorted.size(); ++k)
    worst = std::max(worst, (sorted[k] - unsorted[k]).norm() / kRadius);
  INFO(std::setprecision(8) << "worst position difference " << worst << " of the radius");
  CHECK(worst < 1e-9);
}
