/// A settling bed of 1000 reference balls: the energy ledger closes, and the trajectory does not depend
/// on the number of OpenMP threads (ARCHITECTURE.md §5: one race-free strategy, fixed-order reductions).
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <random>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

/// n x n x layers simple-cubic lattice at spacing 6.99 mm (1e-5 m initial overlaps) in a box of six
/// plane walls (7 n mm wide, at least 0.2 m high), gravity on, local damping 0.14, friction 0.1,
/// dt = 1e-5 s: with n = layers = 10, configs/bed.yaml at a twentieth of its size. x_major: stored
/// with x as the slowest index (the re-sort's raster is z-major).
Simulation bed(int resort_every_steps, bool x_major = false, int n = 10, int layers = 10) {
  SimulationConfig config = settling_bed_config(0.1, resort_every_steps);
  config.guards.max_energy_residual = 0.05;
  const double spacing = 0.00699, box = 0.007 * n;
  ParticleStore p;
  for (int a = 0; a < (x_major ? n : layers); ++a)
    for (int iy = 0; iy < n; ++iy)
      for (int b = 0; b < (x_major ? layers : n); ++b) {
        const int ix = x_major ? a : b, iz = x_major ? b : a;
        p.add(Vec3(0.003495, 0.003495, 0.003495) + spacing * Vec3(ix, iy, iz), Vec3::Zero(), kRadius, kDensity);
      }
  return Simulation(config, p, box_walls(box, box, std::max(0.2, 0.0084 * layers)));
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

TEST_CASE("1, 2 and 3 threads give the same trajectory of a bed of 15 blocks", "[physics][bed][threads]") {
  // 12 x 12 x 50 = 7200 balls: 15 blocks (14 of 512) and 16 pair regions of 450, so that the threads hand
  // wall blocks, pair regions and finished blocks to each other within a step (3 threads on two cores
  // also wait for each other's regions: Simulation::compute_forces_and_finish).
  auto trajectory = [](int threads) {
    omp_set_num_threads(threads);
    Simulation sim = bed(100, false, 12, 50);
    sim.run(300);
    return std::pair{positions_by_id(sim), sim.ledger()};
  };
  const auto [x1, l1] = trajectory(1);
  for (int threads : {2, 3}) {
    const auto [x, l] = trajectory(threads);
    REQUIRE(x.size() == x1.size());
    std::size_t identical = 0;
    for (std::size_t k = 0; k < x1.size(); ++k) identical += x1[k] == x[k];
    INFO(threads << " threads: bit-identical positions " << identical << " of " << x1.size());
    CHECK(identical == x1.size());
    CHECK(l.residual() == l1.residual());
    CHECK(l.slip == l1.slip);
    CHECK(l.kinetic() == l1.kinetic());
  }
}

TEST_CASE("re-sorting the particles does not change the bed trajectory beyond round-off", "[physics][bed]") {
  // Re-sorting permutes storage and carries the tangential history by id, and cuts the pair regions
  // anew; only the summation order of the contact forces changes. Its round-off grows to 1.6e-9 of the
  // radius in these 1000 steps; a mis-signed history (every shear negated at each re-sort) moves the
  // balls by 5.7e-3 of the radius (both measured on this bed).
  omp_set_num_threads(1);
  std::size_t moved_slots = 0;
  auto trajectory = [&](int resort_every_steps) {
    Simulation sim = bed(resort_every_steps, true);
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
  CHECK(worst < 1e-8);
}

TEST_CASE("the step books every pair force and torque as a brute-force sum over all pairs does",
          "[physics][bed][pairs]") {
  // Pairs are booked in three ways (the row's share in registers, the partner's share straight onto a
  // partner in the same storage region, a record for the gather when the partner lies in another
  // region); summed over all pairs by brute force with the contact law, every ball must get the same
  // force and torque. A jittered lattice with random velocities and spins (viscous dashpots on, so the
  // dashpot records are booked as well), no walls; after initialise() the shear histories are zero.
  // Tolerance 1e-12 of the largest force (torque): the sums differ only in their order.
  SimulationConfig config = base_config(0.3);
  config.gravity = Vec3(0.0, 0.0, -9.81);
  config.damping = DampingModel::viscous;
  config.particle_contact.viscous_ratio = 0.3;
  config.skin = 0.001;
  const int n = 10;
  const double spacing = 0.0069;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-1.5e-4, 1.5e-4), speed(-0.2, 0.2), spin(-30.0, 30.0);
  ParticleStore p;
  for (int iz = 0; iz < n; ++iz)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix)
        p.add(spacing * Vec3(ix, iy, iz) + Vec3(jitter(rng), jitter(rng), jitter(rng)),
              Vec3(speed(rng), speed(rng), speed(rng)), kRadius * (1.0 + 0.05 * jitter(rng) / 1.5e-4), kDensity,
              Vec3(spin(rng), spin(rng), spin(rng)));

  // Forces and torques by brute force for a step of dt from zero shear histories.
  std::size_t contacts = 0, far_apart = 0;
  auto brute_force = [&](double dt, std::vector<Vec3>& force, std::vector<Vec3>& torque) {
    force.assign(p.size(), Vec3::Zero());
    torque.assign(p.size(), Vec3::Zero());
    contacts = far_apart = 0;
    for (std::size_t i = 0; i < p.size(); ++i) force[i] = p.mass[i] * config.gravity;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const Vec3 d = p.position[i] - p.position[j];
        const double dist = d.norm(), overlap = p.radius[i] + p.radius[j] - dist;
        if (overlap <= 0.0) continue;
        ++contacts;
        far_apart += j - i > p.size() / 16;  // in another pair region whatever the region bounds
        const Vec3 nrm = d / dist;
        const double ai = p.radius[i] - 0.5 * overlap, aj = p.radius[j] - 0.5 * overlap;
        const Vec3 v = p.velocity[i] - p.velocity[j] - (ai * p.omega[i] + aj * p.omega[j]).cross(nrm);
        Vec3 shear = Vec3::Zero();
        const ContactResult r = LinearContactLaw{config.particle_contact}.evaluate(
            {nrm, overlap, v, p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j])}, shear, dt);
        force[i] += r.force;
        force[j] -= r.force;
        torque[i] += (-ai * nrm).cross(r.force);
        torque[j] += (-aj * nrm).cross(r.force);
      }
  };
  std::vector<Vec3> force0, torque0, force1, torque1;
  brute_force(config.dt, force1, torque1);
  brute_force(0.0, force0, torque0);
  REQUIRE(contacts > 1500);
  REQUIRE(far_apart > 300);

  auto compare = [&](const Simulation& sim, const std::vector<Vec3>& force, const std::vector<Vec3>& torque,
                     const char* what) {
    double largest_force = 0.0, largest_torque = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      largest_force = std::max(largest_force, force[i].norm());
      largest_torque = std::max(largest_torque, torque[i].norm());
    }
    const ParticleStore& q = sim.particles();
    double worst_force = 0.0, worst_torque = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      worst_force = std::max(worst_force, (q.force[i] - force[q.id[i]]).norm());
      worst_torque = std::max(worst_torque, (q.torque[i] - torque[q.id[i]]).norm());
    }
    INFO(what << ", " << omp_get_max_threads() << " thread(s): " << contacts << " contacts (" << far_apart
              << " between balls over n/16 slots apart); worst force difference " << worst_force << " N of "
              << largest_force << " N, worst torque difference " << worst_torque << " N m of " << largest_torque
              << " N m");
    CHECK(worst_force <= 1e-12 * largest_force);
    CHECK(worst_torque <= 1e-12 * largest_torque);
  };
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation sim(config, p, {});
    // The first evaluation with dt = 0 (no shear increment), the second with the step's dt from the
    // same zero histories: both against the brute force.
    sim.initialise();
    compare(sim, force0, torque0, "first evaluation (dt = 0)");
    sim.initialise();
    compare(sim, force1, torque1, "second evaluation (the step's dt)");
  }
}
