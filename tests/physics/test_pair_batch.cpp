/// PairBatch (the vectorised pair kernel of the step loop) against the contact law evaluated one
/// contact at a time with Eigen vectors, on random contacts: sticking, sliding, with and without
/// history, viscous and not. A brute-force cross-check of the SIMD path.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "batch_test_laws.hpp"

#include "physics/extra_history_lanes.hpp"
#include "physics/pair_batch.hpp"
#include "physics/wall_batch.hpp"

using namespace pressdem;

namespace {

struct Contact {
  Vec3 xi, xj, vi, vj, wi, wj, shear;
  double ri, rj, mi, mj;
};

/// equal_radii: every ball 3.5 mm (the batch then finds its largest overlap fraction without a
/// division per lane), else radii within 30 % of that.
Contact random_contact(std::mt19937_64& rng, bool equal_radii) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) -> Vec3 { return Vec3(u(rng), u(rng), u(rng)) * scale; };
  Contact c;
  c.ri = 0.0035 * (1.0 + 0.3 * u(rng));
  c.rj = 0.0035 * (1.0 + 0.3 * u(rng));
  if (equal_radii) c.ri = c.rj = 0.0035;
  c.mi = 500.0 * 4.0 / 3.0 * M_PI * c.ri * c.ri * c.ri;
  c.mj = 500.0 * 4.0 / 3.0 * M_PI * c.rj * c.rj * c.rj;
  c.xi = vec(0.01);
  const Vec3 dir = vec(1.0).normalized();
  c.xj = c.xi - dir * (c.ri + c.rj) * (1.0 - 0.05 * (0.5 + 0.5 * u(rng)));  // overlap up to 5 % of the reach
  c.vi = vec(0.3);
  c.vj = vec(0.3);
  c.wi = vec(50.0);
  c.wj = vec(50.0);
  // Tangential history: none, small (sticking) or large (sliding), not exactly in the tangent plane.
  const double pick = u(rng);
  c.shear = pick < -0.3 ? Vec3(Vec3::Zero()) : vec(pick < 0.3 ? 1e-6 : 1e-4);
  return c;
}

/// The same contact evaluated with Eigen, as the step loop did before batching.
struct Reference {
  ContactResult res;
  Vec3 shear, torque_i, torque_j;
  double fraction;
};

Reference reference(const LinearContactLaw& law, const Contact& c, double dt) {
  const Vec3 d = c.xi - c.xj;
  const double dist = d.norm();
  const Vec3 n = d / dist;
  const double overlap = c.ri + c.rj - dist;
  const double ai = c.ri - 0.5 * overlap, aj = c.rj - 0.5 * overlap;
  const Vec3 vrel = c.vi - c.vj - (ai * c.wi + aj * c.wj).cross(n);
  Reference r;
  r.shear = c.shear;
  r.res = law.evaluate({n, overlap, vrel, c.mi * c.mj / (c.mi + c.mj)}, r.shear, dt);
  r.torque_i = (-ai * n).cross(r.res.force);
  r.torque_j = (-aj * n).cross(r.res.force);
  r.fraction = overlap / std::min(c.ri, c.rj);
  return r;
}

/// Agreement asked for, relative to each quantity's scale. The two codes place fused multiply-adds
/// differently, and the overlap r_i + r_j - |x_i - x_j| loses digits: its rounding error is about
/// 1e-16 of the reach, so the force of a contact at 1e-4 relative overlap is good to about 1e-12.
/// A wrong formula is off by order one.
constexpr double kTol = 1e-10;

/// |a - b| relative to `scale`.
double off(double a, double b, double scale) { return std::abs(a - b) / scale; }

void check_batch(const LinearContactLaw& law, std::uint64_t seed, bool equal_radii) {
  std::mt19937_64 rng(seed);
  const double dt = 2e-5;
  PairBatch batch;
  std::vector<Contact> contacts;
  for (int k = 0; k < 53; ++k) {  // not a multiple of the vector width: the remainder loop is used too
    const Contact c = random_contact(rng, equal_radii);
    contacts.push_back(c);
    const int lane = batch.count++;
    const Vec3 d = c.xi - c.xj, v = c.vi - c.vj;
    batch.dx[lane] = d.x(), batch.dy[lane] = d.y(), batch.dz[lane] = d.z();
    batch.ri[lane] = c.ri, batch.rj[lane] = c.rj;
    batch.vx[lane] = v.x(), batch.vy[lane] = v.y(), batch.vz[lane] = v.z();
    batch.wix[lane] = c.wi.x(), batch.wiy[lane] = c.wi.y(), batch.wiz[lane] = c.wi.z();
    batch.wjx[lane] = c.wj.x(), batch.wjy[lane] = c.wj.y(), batch.wjz[lane] = c.wj.z();
    batch.meff[lane] = c.mi * c.mj / (c.mi + c.mj);
    batch.sx[lane] = c.shear.x(), batch.sy[lane] = c.shear.y(), batch.sz[lane] = c.shear.z();
  }
  if (law.viscous_ratio > 0.0) batch.evaluate<true>(law, dt);
  else batch.evaluate<false>(law, dt);

  int sliding = 0;
  double stored = 0, slip = 0, largest = 0, energy_scale = 0;
  for (int k = 0; k < batch.count; ++k) {
    const Reference r = reference(law, contacts[k], dt);
    sliding += r.res.sliding;
    stored += r.res.stored_energy;
    slip += r.res.slip_energy;
    energy_scale += std::abs(r.res.stored_energy) + std::abs(r.res.slip_energy);
    largest = std::max(largest, r.fraction);
    // Scales: the contact's force magnitude, its torque magnitude, its shear and energies.
    const double f = r.res.force.norm(), t = std::max(r.torque_i.norm(), r.torque_j.norm());
    const double s = std::max(r.shear.norm(), 1e-30);
    const double e = std::max({r.res.stored_energy, std::abs(r.res.slip_energy), 1e-30});
    INFO("lane " << k << (r.res.sliding ? " (sliding)" : " (sticking)"));
    CHECK(off(batch.fx[k], r.res.force.x(), f) < kTol);
    CHECK(off(batch.fy[k], r.res.force.y(), f) < kTol);
    CHECK(off(batch.fz[k], r.res.force.z(), f) < kTol);
    CHECK(off(batch.tix[k], r.torque_i.x(), t) < kTol);
    CHECK(off(batch.tiy[k], r.torque_i.y(), t) < kTol);
    CHECK(off(batch.tiz[k], r.torque_i.z(), t) < kTol);
    CHECK(off(batch.tjx[k], r.torque_j.x(), t) < kTol);
    CHECK(off(batch.tjy[k], r.torque_j.y(), t) < kTol);
    CHECK(off(batch.tjz[k], r.torque_j.z(), t) < kTol);
    CHECK(off(batch.sx[k], r.shear.x(), s) < kTol);
    CHECK(off(batch.sy[k], r.shear.y(), s) < kTol);
    CHECK(off(batch.sz[k], r.shear.z(), s) < kTol);
    CHECK(off(batch.normal_force[k], r.res.normal_force, f) < kTol);
    CHECK(off(batch.stored[k], r.res.stored_energy, e) < kTol);
    CHECK(off(batch.slip[k], r.res.slip_energy, e) < kTol);
    CHECK(batch.overlap_fraction(k) == Approx(r.fraction).epsilon(kTol));
    if (law.viscous_ratio > 0.0) {
      CHECK(off(batch.dfx[k], r.res.dashpot_force.x(), f) < kTol);
      CHECK(off(batch.dfy[k], r.res.dashpot_force.y(), f) < kTol);
      CHECK(off(batch.dfz[k], r.res.dashpot_force.z(), f) < kTol);
    }
  }
  // The batch's own sums and largest overlap (the pair loop books these, not the lanes): the
  // scalar law's, to round-off of the sum (any summation order).
  CHECK(std::abs(batch.stored_sum - stored) < kTol * energy_scale);
  CHECK(std::abs(batch.slip_sum - slip) < kTol * energy_scale);
  CHECK(batch.largest_overlap_fraction == Approx(largest).epsilon(kTol));
  double lane_largest = 0;  // the largest of the lanes' own fractions, to the bit
  for (int k = 0; k < batch.count; ++k) lane_largest = std::max(lane_largest, batch.overlap_fraction(k));
  CHECK(batch.largest_overlap_fraction == lane_largest);
  // The random set holds both regimes, so both branches of the law were compared.
  CHECK(sliding > 5);
  CHECK(sliding < batch.count - 5);
}

}  // namespace

TEST_CASE("the batched pair kernel equals the contact law contact by contact", "[unit][contact]") {
  const int variant = GENERATE(0, 1, 2);  // elastic-frictional, viscous, viscous with pulling
  const bool equal_radii = GENERATE(false, true);
  CAPTURE(variant, equal_radii);
  check_batch(test::batch_test_laws()[variant], 11 + variant, equal_radii);
}

TEST_CASE("the batch completion gives the same lanes with and without its gathers", "[unit][contact]") {
  // 300 balls with random states and 1000 list entries; complete() with small_indices (the AVX-512
  // gathers and windows, or the AVX2 four-lane loads, where the build has them) against the
  // lane-by-lane completion. On AVX-512, random pairs in a random order take the gathers; a list in
  // row order (3.3 entries per row ball, the batches' entries consecutive) takes the row window and
  // the consecutive shear, up to the last balls, where the window would leave the arrays and the
  // gathers take over again.
  const bool in_row_order = GENERATE(false, true);
  CAPTURE(in_row_order);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  constexpr std::uint32_t kBalls = 300, kEntries = 1000;
  std::vector<double> v(3 * kBalls), w(3 * kBalls), m(kBalls), shear(3 * kEntries);
  for (double& value : v) value = u(rng);
  for (double& value : w) value = 50.0 * u(rng);
  for (double& value : shear) value = 1e-5 * u(rng);
  for (double& value : m) value = 0.1 * (1.5 + u(rng));
  std::vector<std::uint32_t> row(kEntries), partner(kEntries), entries(kEntries);
  std::uniform_int_distribution<std::uint32_t> ball(0, kBalls - 1), entry(0, kEntries - 1);
  for (std::uint32_t e = 0; e < kEntries; ++e) row[e] = in_row_order ? e * kBalls / kEntries : ball(rng), partner[e] = ball(rng);
  for (std::uint32_t k = 0; k < kEntries; ++k) entries[k] = in_row_order ? k : entry(rng);
  const std::uint32_t start = GENERATE(100u, kEntries - PairBatch::kSize);  // mid-list; up to the last balls
  CAPTURE(start);
  const PairBatch::Sources from{v.data(), w.data(), m.data(), shear.data(), true, kBalls};
  for (int lanes : {PairBatch::kSize, 61, 8, 3}) {
    PairBatch gathered, plain;
    for (PairBatch* batch : {&gathered, &plain}) {
      batch->count = lanes;
      for (int k = 0; k < lanes; ++k) {
        const std::uint32_t e = entries[start + k];
        batch->entry[k] = e, batch->row[k] = row[e], batch->partner[k] = partner[e];
      }
    }
    gathered.complete<true>(from);
    PairBatch::Sources scalar = from;
    scalar.small_indices = false;
    plain.complete<true>(scalar);
    INFO(lanes << " lanes");
    for (int k = 0; k < lanes; ++k) {
      const std::uint32_t e = entries[start + k], i = row[e], j = partner[e];
      CHECK(plain.vx[k] == v[3 * i] - v[3 * j]);
      CHECK(plain.wjy[k] == w[3 * j + 1]);
      CHECK(plain.meff[k] == m[i] * m[j] / (m[i] + m[j]));
      CHECK(plain.sz[k] == shear[3 * e + 2]);
      for (const auto member : {&PairBatch::vx, &PairBatch::vy, &PairBatch::vz, &PairBatch::wix, &PairBatch::wiy,
                                &PairBatch::wiz, &PairBatch::wjx, &PairBatch::wjy, &PairBatch::wjz, &PairBatch::meff,
                                &PairBatch::sx, &PairBatch::sy, &PairBatch::sz})
        CHECK((gathered.*member)[k] == (plain.*member)[k]);
    }
  }
}

template <int Width>
void check_extra_history_copy(const std::vector<std::uint32_t>& entries, int lanes) {
  std::mt19937_64 rng(Width);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> extra(Width * std::size_t{2600});  // entries below 40 x 64
  for (double& value : extra) value = u(rng);
  ExtraHistoryLanes<PairBatch::kSize> into;
  into.gather_from<Width>(extra.data(), entries.data(), lanes);
  std::vector<double> back(extra.size(), 0.0);
  into.scatter_to<Width>(back.data(), entries.data(), lanes);
  for (int k = 0; k < lanes; ++k)
    for (int c = 0; c < Width; ++c) {
      CHECK(into.history[c][k] == extra[Width * std::size_t{entries[k]} + c]);
      CHECK(back[Width * std::size_t{entries[k]} + c] == extra[Width * std::size_t{entries[k]} + c]);
    }
  // Nothing else written: the entries not in the batch stay zero.
  std::size_t written = 0;
  for (double value : back) written += value != 0.0;
  CHECK(written == std::size_t{Width} * static_cast<std::size_t>(lanes));
}

TEST_CASE("the extra history moves between entries and lanes alike by blocks and one by one", "[unit][contact]") {
  // ExtraHistoryLanes copies N lanes of consecutive entries by one interleaved load or store and
  // the others one by one: a batch of consecutive runs (long, short, a gap of one), random entries
  // and the tail, for each width a law can keep (1 .. kMaxExtraHistory).
  const bool consecutive_runs = GENERATE(false, true);
  CAPTURE(consecutive_runs);
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::uint32_t> entry(0, 39);
  std::vector<std::uint32_t> entries(PairBatch::kSize);
  std::uint32_t next = 40;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    if (consecutive_runs) next += (k == 20 || k == 37) ? 2 : 1;  // runs broken at lanes 20 and 37
    entries[k] = consecutive_runs ? next : static_cast<std::uint32_t>(40 * k + entry(rng));
  }
  for (int lanes : {PairBatch::kSize, 61, 8, 3}) {
    INFO(lanes << " lanes");
    check_extra_history_copy<1>(entries, lanes);
    check_extra_history_copy<2>(entries, lanes);
    check_extra_history_copy<3>(entries, lanes);
    check_extra_history_copy<4>(entries, lanes);
  }
}

TEST_CASE("per-thread batches side by side each start on a page of their own", "[unit][memory]") {
  // The step keeps one PairBatch and one WallBatch per thread in a std::vector; a batch that shares
  // its first page with the end of the previous one lets that thread's prefetches pull it over
  // (core/thread_scratch.hpp).
  constexpr std::uintptr_t kPage = 4096;  // bytes, the x86 page the prefetchers stay within
  auto page = [](const void* p) { return reinterpret_cast<std::uintptr_t>(p) / kPage; };
  const std::vector<PairBatch> pairs(3);
  const std::vector<WallBatch> walls(3);
  for (std::size_t t = 0; t < 3; ++t) {
    CHECK(reinterpret_cast<std::uintptr_t>(&pairs[t]) % kPage == 0);
    CHECK(reinterpret_cast<std::uintptr_t>(&walls[t]) % kPage == 0);
  }
  // No page holds the end of one thread's batch and the start of the next one's.
  for (std::size_t t = 0; t + 1 < 3; ++t) {
    CHECK(page(reinterpret_cast<const char*>(&pairs[t]) + sizeof(PairBatch) - 1) < page(&pairs[t + 1]));
    CHECK(page(reinterpret_cast<const char*>(&walls[t]) + sizeof(WallBatch) - 1) < page(&walls[t + 1]));
  }
}
