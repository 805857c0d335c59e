/// WallBatch (the vectorised ball-wall kernel of the step loop) against the contact law evaluated one
/// contact at a time, on random contacts: sticking, sliding, with and without history, viscous and
/// not. A brute-force cross-check of the SIMD path.
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "batch_test_laws.hpp"

#include "physics/wall_batch.hpp"

using namespace pressdem;

namespace {

/// Agreement asked for, relative to each quantity's scale: the two codes place fused multiply-adds
/// differently (round-off, about 1e-16 of the overlap's digits); a wrong formula is off by order one.
constexpr double kTol = 1e-10;

struct Contact {
  Vec3 normal, velocity, shear;
  double overlap, mass;
};

void check_batch(const LinearContactLaw& law, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dt = 2e-5;
  WallBatch batch;
  std::vector<Contact> contacts;
  for (int k = 0; k < 53; ++k) {  // not a multiple of the vector width: the remainder loop is used too
    Contact c;
    c.normal = Vec3(u(rng), u(rng), u(rng)).normalized();
    c.velocity = 0.3 * Vec3(u(rng), u(rng), u(rng));
    const double pick = u(rng);  // no history, small (sticking) or large (sliding)
    c.shear = pick < -0.3 ? Vec3(Vec3::Zero()) : Vec3(u(rng), u(rng), u(rng)) * (pick < 0.3 ? 1e-6 : 1e-4);
    c.overlap = 1e-4 * (1.0 + u(rng));
    c.mass = 1e-4 * (1.5 + u(rng));
    contacts.push_back(c);
    batch.append(7, 2, 1, 0, c.normal, c.overlap, c.velocity, c.mass, c.shear, 0.0035, Vec3::Zero(), Vec3::Zero(), 0.0);
  }
  if (law.viscous_ratio > 0.0) batch.evaluate<true>(law, dt);
  else batch.evaluate<false>(law, dt);
  int sliding = 0;
  for (int k = 0; k < batch.count; ++k) {
    const Contact& c = contacts[k];
    Vec3 shear = c.shear;
    const ContactResult r = law.evaluate({c.normal, c.overlap, c.velocity, c.mass}, shear, dt);
    sliding += r.sliding;
    const double f = r.force.norm(), s = std::max(shear.norm(), 1e-30);
    const double e = std::max({r.stored_energy, std::abs(r.slip_energy), 1e-30});
    INFO("lane " << k << (r.sliding ? " (sliding)" : " (sticking)"));
    CHECK(std::abs(batch.fx[k] - r.force.x()) <= kTol * f);
    CHECK(std::abs(batch.fy[k] - r.force.y()) <= kTol * f);
    CHECK(std::abs(batch.fz[k] - r.force.z()) <= kTol * f);
    CHECK(std::abs(batch.sx[k] - shear.x()) <= kTol * s);
    CHECK(std::abs(batch.sy[k] - shear.y()) <= kTol * s);
    CHECK(std::abs(batch.sz[k] - shear.z()) <= kTol * s);
    CHECK(std::abs(batch.normal_force[k] - r.normal_force) <= kTol * f);
    CHECK(std::abs(batch.stored[k] - r.stored_energy) <= kTol * e);
    CHECK(std::abs(batch.slip[k] - r.slip_energy) <= kTol * e);
    if (law.viscous_ratio > 0.0) {
      CHECK(std::abs(batch.dfx[k] - r.dashpot_force.x()) <= kTol * f);
      CHECK(std::abs(batch.dfy[k] - r.dashpot_force.y()) <= kTol * f);
      CHECK(std::abs(batch.dfz[k] - r.dashpot_force.z()) <= kTol * f);
    }
    // The bookkeeping lanes are handed back untouched.
    CHECK(batch.ball[k] == 7);
    CHECK(batch.wall[k] == 2);
    CHECK(batch.slot[k] == 1);
  }
  // The random set holds both regimes, so both branches of the law were compared.
  CHECK(sliding > 5);
  CHECK(sliding < batch.count - 5);
}

}  // namespace

TEST_CASE("the batched wall kernel equals the contact law contact by contact", "[unit][contact]") {
  const int variant = GENERATE(0, 1, 2);  // elastic-frictional, viscous, viscous with pulling
  CAPTURE(variant);
  check_batch(test::batch_test_laws()[variant], 21 + variant);
}
