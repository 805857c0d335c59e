// Casing, Shaft and AnnularDisc against the brute-force reference (brute_force.hpp) on the
// reference geometry (ARCHITECTURE.md §4): casing radius 30 mm, shaft radius 15 mm, cover at z = 0.35.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "geometry/annular_disc.hpp"
#include "geometry/casing.hpp"
#include "geometry/shaft.hpp"
#include "thread_fixtures.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

// Lateral cylinder surface of radius r over [z0, z1], in 4 angular patches.
void add_cylinder(double r, double z0, double z1, int feature, std::vector<Patch>& out) {
  for (int k = 0; k < 4; ++k) {
    Patch P;
    P.feature = feature;
    P.u0 = -kPi + k * kPi / 2;
    P.u1 = P.u0 + kPi / 2;
    P.v0 = z0;
    P.v1 = z1;
    P.nu = 60;
    P.nv = 60;
    P.X = [=](double a, double z) { return Vec3(r * std::cos(a), r * std::sin(a), z); };
    out.push_back(P);
  }
}

// Annulus r0 <= rho <= r1 of the plane z, in 4 angular patches.
void add_annulus(double r0, double r1, double z, int feature, std::vector<Patch>& out) {
  for (int k = 0; k < 4; ++k) {
    Patch P;
    P.feature = feature;
    P.u0 = r0;
    P.u1 = r1;
    P.v0 = -kPi + k * kPi / 2;
    P.v1 = P.v0 + kPi / 2;
    P.nu = 30;
    P.nv = 60;
    P.X = [=](double rho, double a) { return Vec3(rho * std::cos(a), rho * std::sin(a), z); };
    out.push_back(P);
  }
}

template <class Wall, class Inside>
void check_against(const Wall& wall, const std::vector<Patch>& patches, Inside inside, const std::vector<Vec3>& pts) {
  for (const Vec3& p : pts) {
    const SurfacePoint sp = wall.closest(p);
    const BruteHit ref = brute_closest(patches, p);
    INFO("p " << p.transpose() << " mine " << sp.distance << " at " << sp.point.transpose() << " ref " << ref.d
              << " at " << ref.q.transpose());
    REQUIRE(std::abs(std::abs(sp.distance) - ref.d) < 1e-9);
    if (std::abs(sp.distance) > 1e-12) REQUIRE((sp.distance < 0.0) == inside(p));
    if (ref.second - ref.d > 1e-7) REQUIRE((sp.point - ref.q).norm() < 1e-9);
    REQUIRE(std::abs(sp.normal.norm() - 1.0) < 1e-12);
    if (std::abs(sp.distance) > 1e-9) REQUIRE((sp.normal - (p - sp.point) / sp.distance).norm() < 1e-9);
    REQUIRE(wall.signed_distance(p) == sp.distance);
    int n = 0;
    // query() takes the axis distance as sqrt(x^2 + y^2), closest() as std::hypot: an ulp of the
    // radius apart (geometry/axis_distance.hpp), and then each distance rounded once more.
    const double round_off = 2.0 * std::numeric_limits<double>::epsilon() * (p.norm() + std::abs(sp.distance));
    wall.query(p, 0.004, [&](const SurfacePoint& s) {
      ++n;
      REQUIRE(std::abs(s.distance - sp.distance) <= round_off);
      REQUIRE((s.point - sp.point).norm() <= 1e-15);
      REQUIRE((s.normal - sp.normal).norm() <= 1e-14);
    });
    REQUIRE(n == (sp.distance < 0.004 ? 1 : 0));
  }
}

std::vector<Vec3> points(Rng& rng, double r_max, double z0, double z1) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 300; ++i) pts.push_back(rng.cyl(rng.uni(0.0, r_max), rng.uni(-kPi, kPi), rng.uni(z0, z1)));
  return pts;
}

}  // namespace

TEST_CASE("Casing closest point matches brute force; normal toward the axis", "[geometry][walls]") {
  Rng rng;
  const Casing casing{kR, 0.0, 0.35};
  std::vector<Patch> patches;
  add_cylinder(kR, 0.0, 0.35, 0, patches);
  // Material: outside the radius, within the casing's length (definition in casing.hpp).
  auto inside = [](const Vec3& p) { return std::hypot(p.x(), p.y()) > kR && p.z() >= 0.0 && p.z() <= 0.35; };
  check_against(casing, patches, inside, points(rng, 0.04, -0.02, 0.37));
  const SurfacePoint s = casing.closest(Vec3(0.02, 0.0, 0.1));
  REQUIRE(s.distance == Approx(0.01));
  REQUIRE((s.normal - Vec3(-1, 0, 0)).norm() < 1e-15);
  REQUIRE(casing.max_radius() == kR);
}

TEST_CASE("Shaft closest point matches brute force, caps included", "[geometry][walls]") {
  Rng rng;
  const Shaft shaft{kRoot, 0.0, 0.35};
  std::vector<Patch> patches;
  add_cylinder(kRoot, 0.0, 0.35, 0, patches);
  add_annulus(0.0, kRoot, 0.0, 1, patches);
  add_annulus(0.0, kRoot, 0.35, 2, patches);
  auto inside = [](const Vec3& p) { return std::hypot(p.x(), p.y()) < kRoot && p.z() > 0.0 && p.z() < 0.35; };
  check_against(shaft, patches, inside, points(rng, 0.03, -0.02, 0.37));
  REQUIRE(shaft.closest(Vec3(0.0, 0.0, 0.36)).feature == 2);
  REQUIRE(shaft.closest(Vec3(0.0, 0.0, -0.01)).feature == 1);
  REQUIRE(shaft.closest(Vec3(0.02, 0.0, 0.1)).normal.x() == Approx(1.0));
}

TEST_CASE("AnnularDisc closest point matches brute force; one-sided sign", "[geometry][walls]") {
  Rng rng;
  for (int facing : {1, -1}) {
    const AnnularDisc disc{0.35, kRoot, kR, facing};
    std::vector<Patch> patches;
    add_annulus(kRoot, kR, 0.35, 0, patches);
    // Behind the disc (opposite its facing) with the projection on the annulus (annular_disc.hpp).
    auto inside = [&](const Vec3& p) {
      const double r = std::hypot(p.x(), p.y());
      return facing * (p.z() - 0.35) < 0.0 && r >= kRoot && r <= kR;
    };
    check_against(disc, patches, inside, points(rng, 0.04, 0.33, 0.37));
    const SurfacePoint s = disc.closest(Vec3(0.02, 0.0, 0.35 - 0.001 * facing));
    REQUIRE(s.distance == Approx(-0.001));
    REQUIRE((s.normal - facing * Vec3::UnitZ()).norm() < 1e-15);
  }
}
