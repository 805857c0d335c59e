/// Verlet neighbour list against the brute-force O(N^2) pair set, and the id-keyed contact history
/// it carries across rebuilds and cell re-sorting (ARCHITECTURE.md §2).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <map>
#include <numeric>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>
#include <omp.h>

#include "core/neighbour_list.hpp"
#include "core/particle_store.hpp"

using namespace pressdem;

namespace {

using IdPair = std::pair<std::uint32_t, std::uint32_t>;  // (lower id, higher id)

/// Every pair with |xi - xj| < ri + rj + skin, by ids; the same comparison as the list's.
std::set<IdPair> brute_force_pairs(const ParticleStore& p, double skin) {
  std::set<IdPair> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double range = p.radius[i] + p.radius[j] + skin;
      if ((p.position[j] - p.position[i]).squaredNorm() < range * range)
        out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return out;
}

/// Checks the CSR structure (rows sorted, partners above the row, reverse lists exact) and returns
/// the pair set by ids.
std::set<IdPair> checked_list_pairs(const NeighbourList& nl, const ParticleStore& p) {
  const std::size_t n = p.size();
  REQUIRE(nl.row_offset.size() == n + 1);
  REQUIRE(nl.row_offset.front() == 0);
  REQUIRE(nl.row_offset.back() == nl.partner.size());
  REQUIRE(nl.shear.size() == nl.partner.size());
  REQUIRE(nl.reverse_offset.size() == n + 1);
  REQUIRE(nl.reverse_slot.size() == nl.partner.size());
  // The entry of each reverse slot (UINT32_MAX: none), from the list's entry -> slot map.
  std::vector<std::uint32_t> reverse_entry(nl.partner.size(), UINT32_MAX);
  for (std::uint32_t e = 0; e < nl.partner.size(); ++e) {
    REQUIRE(nl.reverse_slot[e] < nl.partner.size());
    reverse_entry[nl.reverse_slot[e]] = e;
  }
  std::set<IdPair> out;
  std::vector<int> seen_in_reverse(nl.partner.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
      const std::uint32_t j = nl.partner[e];
      REQUIRE(j > i);
      REQUIRE(j < n);
      if (e > nl.row_offset[i]) REQUIRE(nl.partner[e - 1] < j);  // sorted, no duplicates
      const bool fresh = out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])}).second;
      REQUIRE(fresh);
    }
  }
  for (std::size_t j = 0; j < n; ++j)
    for (std::uint32_t k = nl.reverse_offset[j]; k < nl.reverse_offset[j + 1]; ++k) {
      const std::uint32_t e = reverse_entry[k];
      REQUIRE(e < nl.partner.size());
      REQUIRE(nl.partner[e] == j);
      REQUIRE(nl.reverse_slot[e] == k);
      ++seen_in_reverse[e];
    }
  for (int c : seen_in_reverse) REQUIRE(c == 1);
  return out;
}

/// Uniform random centres in a cube, radii mixed between 0.5 and 1.5 r0.
ParticleStore random_particles(std::mt19937_64& rng, std::size_t n, double box, double r0) {
  std::uniform_real_distribution<double> u(0.0, box), ur(0.5 * r0, 1.5 * r0);
  ParticleStore p;
  for (std::size_t k = 0; k < n; ++k) p.add(Vec3(u(rng), u(rng), u(rng)), Vec3::Zero(), ur(rng), 500.0);
  return p;
}

/// Dense Gaussian blobs (overlapping particles) plus a sparse background spread over a domain a hundred
/// times wider, plus a few large balls: stresses the cell-size cap and the mixed-radius range.
ParticleStore clustered_particles(std::mt19937_64& rng, double r0) {
  ParticleStore p;
  std::uniform_real_distribution<double> wide(-100.0 * r0, 100.0 * r0), ur(0.3 * r0, 1.0 * r0);
  std::normal_distribution<double> blob(0.0, 2.0 * r0);
  for (int b = 0; b < 5; ++b) {
    const Vec3 centre(wide(rng), wide(rng), wide(rng));
    for (int k = 0; k < 300; ++k)
      p.add(centre + Vec3(blob(rng), blob(rng), blob(rng)), Vec3::Zero(), ur(rng), 500.0);
  }
  for (int k = 0; k < 300; ++k) p.add(Vec3(wide(rng), wide(rng), wide(rng)), Vec3::Zero(), ur(rng), 500.0);
  for (int k = 0; k < 5; ++k) p.add(Vec3(wide(rng), wide(rng), wide(rng)), Vec3::Zero(), 4.0 * r0, 500.0);
  // a large ball sitting inside the first blob
  p.add(p.position[0], Vec3::Zero(), 3.0 * r0, 500.0);
  return p;
}

void random_moves(std::mt19937_64& rng, ParticleStore& p, double step) {
  std::uniform_real_distribution<double> u(-step, step);
  for (Vec3& x : p.position) x += Vec3(u(rng), u(rng), u(rng));
}

/// Antisymmetric test history of the pair (a, b): shear of a relative to b. Distinct for every pair.
Vec3 tagged_shear(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
  const Vec3 s(1e-6 * (lo + 1), 1e-7 * (hi + 1), 1e-8 * ((lo * 31u + hi) % 97u + 1));
  return a < b ? s : Vec3(-s);
}

void tag_all_shears(NeighbourList& nl, const ParticleStore& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e)
      nl.shear[e] = tagged_shear(p.id[i], p.id[nl.partner[e]]);
}

/// Row owner of every pair at tagging time: true when the lower id owned the row.
using OwnerMap = std::map<IdPair, bool>;

OwnerMap owners(const NeighbourList& nl, const ParticleStore& p) {
  OwnerMap out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
      const std::uint32_t a = p.id[i], b = p.id[nl.partner[e]];
      out[{std::min(a, b), std::max(a, b)}] = a < b;
    }
  return out;
}

/// After a rebuild: every pair that existed at tagging time has its tagged shear seen from its current
/// row owner (exact copy, or exact negation when the owner changed); new pairs start from zero.
/// Returns how many entries changed owner.
std::size_t check_carried_shears(const NeighbourList& nl, const ParticleStore& p, const OwnerMap& tagged) {
  std::size_t flipped = 0, carried = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = nl.row_offset[i]; e < nl.row_offset[i + 1]; ++e) {
      const std::uint32_t a = p.id[i], b = p.id[nl.partner[e]];
      const auto it = tagged.find({std::min(a, b), std::max(a, b)});
      if (it != tagged.end()) {
        ++carried;
        REQUIRE(nl.shear[e] == tagged_shear(a, b));
        if (it->second != (a < b)) ++flipped;
      } else {
        REQUIRE(nl.shear[e] == Vec3::Zero());
      }
    }
  if (!tagged.empty()) CHECK(carried > 0);
  return flipped;
}

void check_configuration(ParticleStore p, double skin, std::uint64_t seed, double move) {
  std::mt19937_64 rng(seed);
  NeighbourList nl(skin);
  REQUIRE(nl.needs_rebuild(p.position));
  nl.build(p);
  REQUIRE(checked_list_pairs(nl, p) == brute_force_pairs(p, skin));
  // with zero skin the list is valid for the built positions only: every step rebuilds
  REQUIRE(nl.needs_rebuild(p.position) == (skin <= 0.0));

  for (int round = 0; round < 3; ++round) {
    // Tag the history, move, rebuild: pairs kept keep their history, by id.
    tag_all_shears(nl, p);
    const OwnerMap tagged = owners(nl, p);
    random_moves(rng, p, move);
    nl.build(p);
    REQUIRE(checked_list_pairs(nl, p) == brute_force_pairs(p, skin));
    check_carried_shears(nl, p, tagged);

    // Re-sort by cell: storage slots change, so row owners change and shears must flip sign.
    tag_all_shears(nl, p);
    const std::set<IdPair> tagged_before_sort = checked_list_pairs(nl, p);
    const OwnerMap tagged_owners = owners(nl, p);
    const std::vector<Vec3> position_by_id = [&] {
      std::vector<Vec3> x(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) x[p.id[i]] = p.position[i];
      return x;
    }();
    const LargeArray<std::uint32_t> order = nl.cell_order(p);
    REQUIRE(order.size() == p.size());
    REQUIRE(std::set<std::uint32_t>(order.begin(), order.end()).size() == p.size());  // a permutation
    p.permute(order);
    for (std::size_t i = 0; i < p.size(); ++i) {
      REQUIRE(p.index_of_id[p.id[i]] == i);
      REQUIRE(p.position[i] == position_by_id[p.id[i]]);
    }
    nl.build(p);
    REQUIRE(checked_list_pairs(nl, p) == tagged_before_sort);  // nothing moved: same pairs
    REQUIRE(tagged_before_sort == brute_force_pairs(p, skin));
    const std::size_t flipped = check_carried_shears(nl, p, tagged_owners);
    if (p.size() > 100) CHECK(flipped > 0);  // the re-sort really exercised the sign flip
  }
}

}  // namespace

TEST_CASE("neighbour list equals the brute-force pair set, with history carried by id", "[unit][neighbour]") {
  const double r0 = 0.0035;
  const int threads = GENERATE(1, 2);
  omp_set_num_threads(threads);
  INFO("threads = " << threads);

  SECTION("uniform random, mixed radii") {
    std::mt19937_64 rng(11);
    check_configuration(random_particles(rng, 2000, 30.0 * r0, r0), 0.2 * r0, 101, 0.3 * r0);
  }
  SECTION("dense blobs in a sparse background") {
    std::mt19937_64 rng(12);
    check_configuration(clustered_particles(rng, r0), 0.1 * r0, 102, 0.5 * r0);
  }
  SECTION("flat layer (zero extent along z), zero skin") {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(0.0, 20.0 * r0);
    ParticleStore p;
    for (int k = 0; k < 400; ++k) p.add(Vec3(u(rng), u(rng), 0.0), Vec3::Zero(), r0 * (k % 3 == 0 ? 1.5 : 1.0), 500.0);
    check_configuration(p, 0.0, 103, 0.2 * r0);
  }
  SECTION("tiny stores") {
    for (std::size_t n : {0u, 1u, 2u}) {
      ParticleStore p;
      for (std::size_t k = 0; k < n; ++k) p.add(Vec3(1.5 * r0 * k, 0, 0), Vec3::Zero(), r0, 500.0);
      NeighbourList nl(0.1 * r0);
      nl.build(p);
      REQUIRE(checked_list_pairs(nl, p) == brute_force_pairs(p, 0.1 * r0));
      REQUIRE(nl.pair_count() == (n == 2 ? 1u : 0u));
    }
  }
}

TEST_CASE("permute moves every field and the wall history together, keyed by id", "[unit][neighbour]") {
  std::mt19937_64 rng(41);
  ParticleStore p = random_particles(rng, 300, 20.0 * 0.0035, 0.0035);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(u(rng), u(rng), u(rng));
    p.omega[i] = Vec3(u(rng), u(rng), u(rng));
    p.force[i] = Vec3(u(rng), u(rng), u(rng));
    p.torque[i] = Vec3(u(rng), u(rng), u(rng));
    p.wall_history[i][i % kWallSlots] = WallHistorySlot{static_cast<std::int32_t>(i % 40), Vec3(1e-6 * i, 0, 0)};
  }
  const ParticleStore before = p;
  NeighbourList nl(0.0007);
  const LargeArray<std::uint32_t> order = nl.cell_order(p);
  p.permute(order);
  std::size_t moved = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const std::uint32_t old = p.id[k];  // ids were 0..n-1 in the original order
    moved += old != k;
    REQUIRE(order[k] == old);
    REQUIRE(p.index_of_id[old] == k);
    REQUIRE(p.position[k] == before.position[old]);
    REQUIRE(p.velocity[k] == before.velocity[old]);
    REQUIRE(p.omega[k] == before.omega[old]);
    REQUIRE(p.force[k] == before.force[old]);
    REQUIRE(p.torque[k] == before.torque[old]);
    REQUIRE(p.radius[k] == before.radius[old]);
    REQUIRE(p.mass[k] == before.mass[old]);
    REQUIRE(p.inv_mass[k] == before.inv_mass[old]);
    REQUIRE(p.inv_inertia[k] == before.inv_inertia[old]);
    for (int s = 0; s < kWallSlots; ++s) {
      REQUIRE(p.wall_history[k][s].key == before.wall_history[old][s].key);
      REQUIRE(p.wall_history[k][s].shear == before.wall_history[old][s].shear);
    }
  }
  CHECK(moved > p.size() / 2);
  // cell order really sorts by cell (of one radius)
  CellGrid grid;
  grid.build(p.position, *std::max_element(p.radius.begin(), p.radius.end()));
  for (std::size_t k = 1; k < p.size(); ++k) REQUIRE(grid.particle_cell[k - 1] <= grid.particle_cell[k]);
}

TEST_CASE("cell order of a shuffled lattice is the lattice's own z, y, x order", "[unit][neighbour]") {
  // Touching balls on a simple-cubic lattice (spacing 0.999 diameters, as the bench's bed), stored
  // in a random order; the re-sort must give back rows along x, then y, then z.
  const double r = 0.0035, spacing = 0.999 * 2.0 * r;
  const int nx = 7, ny = 5, nz = 4;
  std::vector<Vec3> sites;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) sites.emplace_back(spacing * i, spacing * j, spacing * k);
  std::vector<std::size_t> shuffled(sites.size());
  std::iota(shuffled.begin(), shuffled.end(), std::size_t{0});
  std::mt19937_64 rng(7);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  ParticleStore p;
  for (std::size_t s : shuffled) p.add(sites[s], Vec3::Zero(), r, 500.0);
  NeighbourList nl(0.2 * r);
  p.permute(nl.cell_order(p));
  for (std::size_t k = 0; k < sites.size(); ++k) REQUIRE(p.position[k] == sites[k]);
}

TEST_CASE("1 and 2 threads build identical lists", "[unit][neighbour]") {
  std::mt19937_64 rng(21);
  const ParticleStore p = clustered_particles(rng, 0.0035);
  omp_set_num_threads(1);
  NeighbourList one(0.0004);
  one.build(p);
  omp_set_num_threads(2);
  NeighbourList two(0.0004);
  two.build(p);
  REQUIRE(one.row_offset == two.row_offset);
  REQUIRE(one.partner == two.partner);
  REQUIRE(one.reverse_offset == two.reverse_offset);
  REQUIRE(one.reverse_slot == two.reverse_slot);
}

TEST_CASE("needs_rebuild trips exactly at half the skin", "[unit][neighbour]") {
  // Verlet-list criterion: the list stays valid while no particle moved more than skin/2
  // (two particles approaching each other close the skin together).
  const double r0 = 0.0035, skin = 0.0007;
  std::mt19937_64 rng(31);
  ParticleStore p = random_particles(rng, 500, 20.0 * r0, r0);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    NeighbourList nl(skin);
    REQUIRE(nl.needs_rebuild(p.position));  // never built
    nl.build(p);
    REQUIRE_FALSE(nl.needs_rebuild(p.position));

    LargeArray<Vec3> x = p.position;
    // every particle moves 0.49 skin in a random direction: still valid
    std::normal_distribution<double> g(0.0, 1.0);
    for (Vec3& xi : x) xi += 0.49 * skin * Vec3(g(rng), g(rng), g(rng)).normalized();
    REQUIRE_FALSE(nl.needs_rebuild(x));
    // one particle goes just above skin/2
    x[137] = p.position[137] + 0.51 * skin * Vec3(1, 1, 0).normalized();
    REQUIRE(nl.needs_rebuild(x));
    // walls that moved take their share of the skin: 0.3 skin of particle motion + 0.25 skin of wall motion
    LargeArray<Vec3> y = p.position;
    y[5] += Vec3(0.3 * skin, 0, 0);
    REQUIRE_FALSE(nl.needs_rebuild(y, 0.15 * skin));
    REQUIRE(nl.needs_rebuild(y, 0.25 * skin));
    // a changed particle count always asks for a rebuild
    y.push_back(Vec3::Zero());
    REQUIRE(nl.needs_rebuild(y));
  }
}

TEST_CASE("banded cell numbering is one-to-one and keeps a band's rows in raster order", "[unit][neighbour]") {
  // Positions at the centres of a 9 x 11 x 4 block of unit cells (the two corners fix the grid).
  const int nx = 9, ny = 11, nz = 4;
  std::vector<Vec3> centres;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) centres.emplace_back(i + 0.5, j + 0.5, k + 0.5);
  std::vector<Vec3> corners = centres;
  corners.emplace_back(0.0, 0.0, 0.0);
  corners.emplace_back(nx - 1e-9, ny - 1e-9, nz - 1e-9);
  CellGrid raster, banded;
  raster.build(corners, 1.0);
  banded.build(corners, 1.0, 4 * nx - 3);  // ceil((4 nx - 3) / nx) = 4 rows per band: bands of 4, 4, 3 rows
  REQUIRE((raster.nx == nx && raster.ny == ny && raster.nz == nz));
  REQUIRE((banded.nx == nx && banded.ny == ny && banded.nz == nz));
  CHECK(raster.band_rows == ny);
  CHECK(banded.band_rows == 4);
  std::vector<int> seen(static_cast<std::size_t>(nx) * ny * nz, 0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 c(i + 0.5, j + 0.5, k + 0.5);
        CHECK(raster.cell_of(c) == static_cast<std::uint32_t>((k * ny + j) * nx + i));
        const std::uint32_t b = banded.cell_of(c);
        REQUIRE(b < seen.size());
        ++seen[b];
        // Bands of 4, 4 and 3 rows, each a raster of its own rows.
        const int band = j / 4, rows = band < 2 ? 4 : 3;
        CHECK(b == static_cast<std::uint32_t>(band * 4 * nx * nz + (k * rows + (j - 4 * band)) * nx + i));
      }
  CHECK(std::count(seen.begin(), seen.end(), 1) == static_cast<long>(seen.size()));
}

TEST_CASE("cell order of a wide lattice goes band by band, each band in z, y, x order", "[unit][neighbour]") {
  // A lattice wider than kOrderBandCells cells per layer (cells of one radius, two per spacing).
  const double r = 0.0035, spacing = 0.999 * 2.0 * r;
  const int nx = 60, ny = 60, nz = 3;
  ParticleStore p;
  for (int k = nz - 1; k >= 0; --k)  // stored in reverse, so that the order has to be made
    for (int j = ny - 1; j >= 0; --j)
      for (int i = nx - 1; i >= 0; --i) p.add(Vec3(spacing * i, spacing * j, spacing * k), Vec3::Zero(), r, 500.0);
  NeighbourList nl(0.2 * r);
  p.permute(nl.cell_order(p));
  // The bands of a grid of the order's cells (one radius, enlarged by the cap on the cell count).
  CellGrid grid;
  grid.build(p.position, r, kOrderBandCells);
  REQUIRE(grid.band_rows < grid.ny);  // more than one band
  auto key = [&](const Vec3& x) {
    const int band = static_cast<int>(std::floor((x.y() - grid.lower.y()) / grid.cell_size)) / grid.band_rows;
    return std::make_tuple(band, std::lround(x.z() / spacing), std::lround(x.y() / spacing), std::lround(x.x() / spacing));
  };
  for (std::size_t k = 1; k < p.size(); ++k) REQUIRE(key(p.position[k - 1]) < key(p.position[k]));
  // A ball's neighbour one layer up lies one band's layer on, well short of a whole layer (nx ny).
  std::size_t farthest = 0;
  std::map<std::tuple<long, long, long>, std::size_t> slot;
  for (std::size_t k = 0; k < p.size(); ++k)
    slot[{std::lround(p.position[k].x() / spacing), std::lround(p.position[k].y() / spacing),
          std::lround(p.position[k].z() / spacing)}] = k;
  for (const auto& [site, k] : slot) {
    const auto [i, j, l] = site;
    if (l + 1 < nz) farthest = std::max(farthest, slot.at({i, j, l + 1}) - k);
  }
  CHECK(farthest < static_cast<std::size_t>(nx * ny) / 2);
}

TEST_CASE("common radius: the one radius of all balls at the build, else 0", "[unit][neighbour]") {
  // The pair filter reads no radius per entry when common_radius() > 0, so it must be exactly the
  // radius of every ball, and 0 as soon as one ball differs (by a single bit) or none is built.
  const double r0 = 0.0035;
  std::mt19937_64 rng(41);
  ParticleStore p = random_particles(rng, 200, 20.0 * r0, r0);
  NeighbourList nl(0.0005);
  CHECK(nl.common_radius() == 0.0);
  for (double& r : p.radius) r = r0;
  nl.build(p);
  CHECK(nl.common_radius() == r0);
  p.radius[123] = std::nextafter(r0, 1.0);
  nl.build(p);
  CHECK(nl.common_radius() == 0.0);
  p.radius[123] = r0;
  nl.build(p);
  CHECK(nl.common_radius() == r0);
  nl.build(ParticleStore{});
  CHECK(nl.common_radius() == 0.0);
}
