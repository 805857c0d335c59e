/// Filling the press (reference paper, section 2.3): the circle- and helix-driven structured fill of
/// the reference scene and random sequential insertion into a plain annulus. Every ball must clear
/// every wall and every other ball; checked by brute force over all pairs and walls, independent of
/// the fill's own hash grid.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <variant>

#include <catch2/catch.hpp>

#include "io/scene.hpp"
#include "physics/fill.hpp"

using namespace pressdem;
using std::numbers::pi;

namespace {

constexpr double kBallRadius = 0.0035;  ///< m, Table 1 (7 mm diameter)

struct OverlapReport {
  double worst_pair_clearance = 1e300;  ///< min over pairs of |xi - xj| - ri - rj (m)
  double worst_wall_clearance = 1e300;  ///< min over balls and walls of signed distance - r (m)
};

/// All n(n-1)/2 pairs and every (ball, wall): no spatial structure to share a bug with the fill.
OverlapReport brute_force(const ParticleStore& p, const std::vector<Wall>& walls) {
  OverlapReport r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j)
      r.worst_pair_clearance =
          std::min(r.worst_pair_clearance, (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j]);
    for (const Wall& w : walls)
      r.worst_wall_clearance = std::min(r.worst_wall_clearance, w.signed_distance(p.position[i]) - p.radius[i]);
  }
  return r;
}

double ball_volume(const ParticleStore& p) {
  double v = 0.0;
  for (double r : p.radius) v += 4.0 / 3.0 * pi * r * r * r;
  return v;
}

}  // namespace

TEST_CASE("structured fill of the reference scene: no overlaps, no ball in the thread", "[physics][press][fill]") {
  const Scene scene = read_scene("configs/okb1_fill.yaml");
  const ParticleStore& p = scene.particles;
  const Worm* worm = nullptr;
  for (const Wall& w : scene.walls)
    if (const Worm* s = std::get_if<Worm>(&w.shape)) worm = s;
  REQUIRE(worm != nullptr);

  // The same fill through the API, to get its report; it must place exactly the scene's balls.
  StructuredFill fill;
  fill.region = {0.015, 0.030, 0.0, 0.350};
  fill.radius = kBallRadius;
  fill.helix_z_min = 0.0;
  fill.helix_z_max = 0.300;
  fill.pitch = 0.050;
  ParticleStore again;
  const FillReport rep = fill_structured(fill, scene.walls, 500.0, again);
  REQUIRE(again.size() == p.size());
  REQUIRE(rep.placed == p.size());

  // Free volume, analytic: the annulus A (z_max - z_min) minus the thread. At a fixed body angle the
  // square thread occupies one axial segment of length c beta per turn, the top one ending at the
  // front face's end; integrating over angle gives the thread volume
  //   A (beta H - c beta^2 / 2) / (2 pi),  H = worm length, c = pitch / 2 pi
  // (the c beta^2/2 term: the last quarter turn below the end face is shorter).
  const double area = pi * (0.030 * 0.030 - 0.015 * 0.015);
  const double c = 0.050 / (2 * pi), beta = pi / 2, H = 0.300;
  const double thread_volume = area * (beta * H - 0.5 * c * beta * beta) / (2 * pi);
  const double analytic_free = area * 0.350 - thread_volume;
  const double solid_fraction = ball_volume(p) / analytic_free;
  std::printf("press_fill: structured fill of okb1_fill: %zu balls, solid fraction %.4f of the analytic free "
              "volume %.5e m^3 (fill report: free volume %.5e m^3 Monte Carlo, solid fraction %.4f)\n",
              p.size(), solid_fraction, analytic_free, rep.free_volume, rep.solid_fraction);
  for (const std::string& line : scene.fill_reports) std::printf("press_fill: scene report: %s\n", line.c_str());
  // Monte Carlo with 200000 samples: 1 sigma = sqrt(p (1 - p) / N) ~ 0.1 % of the region volume.
  CHECK(rep.free_volume == Approx(analytic_free).epsilon(0.01));
  CHECK(rep.solid_fraction == Approx(solid_fraction).epsilon(0.01));
  CHECK(p.size() > 500);

  const OverlapReport o = brute_force(p, scene.walls);
  INFO("worst pair clearance " << o.worst_pair_clearance << " m, worst wall clearance " << o.worst_wall_clearance
                               << " m");
  // The fill keeps a clearance gap (2 % of the radius by default) to walls and balls.
  CHECK(o.worst_pair_clearance >= 0.0);
  CHECK(o.worst_wall_clearance >= 0.0);

  // The helix-driven fill "avoids generating the balls into the spatial extent of the thread"
  // (paper, section 2.3): no centre inside the thread solid, every ball clear of it by its radius.
  std::size_t inside = 0, too_close = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (worm->contains(p.position[i])) ++inside;
    if (worm->signed_distance(p.position[i]) < p.radius[i]) ++too_close;
  }
  CHECK(inside == 0);
  CHECK(too_close == 0);
}

TEST_CASE("random fill of a plain annulus reaches its count with no overlaps", "[physics][press][fill]") {
  std::vector<Wall> walls(4);
  walls[0].name = "casing";
  walls[0].shape = Casing{0.030, 0.0, 0.350};
  walls[1].name = "shaft";
  walls[1].shape = Shaft{0.015, 0.0, 0.350};
  walls[2].name = "inlet";
  walls[2].shape = AnnularDisc{0.0, 0.015, 0.030, +1};
  walls[3].name = "outlet";
  walls[3].shape = AnnularDisc{0.350, 0.015, 0.030, -1};

  RandomFill fill;
  fill.region = {0.015, 0.030, 0.0, 0.350};
  fill.radius = kBallRadius;
  fill.count = 1200;  // solid fraction 0.29, below the ~0.38 jamming limit of random sequential insertion
  fill.seed = 7;
  ParticleStore p;
  const FillReport rep = fill_random(fill, walls, 500.0, p);
  // The annulus has no wall inside it: its free volume is the region volume, A L.
  const double free = pi * (0.030 * 0.030 - 0.015 * 0.015) * 0.350;
  const double solid_fraction = ball_volume(p) / free;
  std::printf("press_fill: random fill of the annulus: %zu balls (asked %llu), solid fraction %.4f "
              "(fill report %.4f)\n",
              p.size(), static_cast<unsigned long long>(fill.count), solid_fraction, rep.solid_fraction);
  REQUIRE(p.size() == fill.count);
  CHECK(rep.placed == fill.count);
  CHECK(rep.free_volume == Approx(free).epsilon(1e-12));
  CHECK(rep.solid_fraction == Approx(solid_fraction).epsilon(1e-9));

  const OverlapReport o = brute_force(p, walls);
  INFO("worst pair clearance " << o.worst_pair_clearance << " m, worst wall clearance " << o.worst_wall_clearance
                               << " m");
  CHECK(o.worst_pair_clearance >= 0.0);
  CHECK(o.worst_wall_clearance >= 0.0);
  // Every ball inside the region.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.position[i].x(), p.position[i].y());
    REQUIRE(rho - kBallRadius >= 0.015 - 1e-12);
    REQUIRE(rho + kBallRadius <= 0.030 + 1e-12);
    REQUIRE(p.position[i].z() - kBallRadius >= -1e-12);
    REQUIRE(p.position[i].z() + kBallRadius <= 0.350 + 1e-12);
  }
}
