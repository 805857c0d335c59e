/// Helicoid sectors of the worm's front face (reference paper, section 3.2; ARCHITECTURE.md §8):
/// numbering of synthetic contact points placed on the face at known angles back from the thread's
/// end, and the sector areas against the closed-form helicoid patch area.
#include <cmath>
#include <iomanip>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "geometry/wall.hpp"
#include "physics/helicoid_sectors.hpp"

using namespace pressdem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSector = kPi / 3.0;  // 60 deg

/// The OKB-1 worm of configs/okb1_main.yaml (ARCHITECTURE.md §4): one section from z = 0 to 0.3 m,
/// pitch 50 mm, 90 deg thread, root 15 mm, tip 30 mm, left-handed; six turns of front face.
WormSpec okb1_worm(double length = 0.300) {
  WormSpec spec;
  spec.z_start = 0.0;
  spec.tip_radius = 0.030;
  spec.start_angle = 0.0;
  WormSection s;
  s.length = length;
  s.pitch = 0.050;
  s.thickness_angle = kPi / 2.0;
  s.root_radius = 0.015;
  s.hand = -1;
  spec.sections.push_back(s);
  return spec;
}

Wall worm_wall(const WormSpec& spec, double pose_angle, double z_offset = 0.0) {
  Wall w;
  w.name = "worm";
  w.shape = Worm(spec);
  w.motion.angle = pose_angle;
  w.motion.offset = Vec3(0.0, 0.0, z_offset);
  return w;
}

/// World point on the front face at radius rho and angle `back` (rad) measured back along the thread
/// from its end. From thread_solid.hpp, the front face in the body frame is
///   (rho cos theta, rho sin theta, z_start + h c (theta - start_angle)),
/// ending at theta_end = start_angle + h (z_end - z_start) / c; going back by `back` along it lowers
/// z by c * back, i.e. theta = theta_end - h * back, z = z_end - c * back.
Vec3 front_face_point(const Wall& wall, const WormSpec& spec, double rho, double back) {
  const WormSection& s = spec.sections.front();
  const double c = s.pitch / (2.0 * kPi);
  const double z_end = spec.z_start + s.length;
  const double theta_end = spec.start_angle + s.hand * s.length / c;
  const double theta = theta_end - s.hand * back;
  return wall.motion.point_to_world(Vec3(rho * std::cos(theta), rho * std::sin(theta), z_end - c * back));
}

/// ARCHITECTURE.md §8: dtheta * [F(rho)] from r_root to R, F(rho) = rho/2 sqrt(rho^2 + c^2) + c^2/2 ln(rho +
/// sqrt(rho^2 + c^2)); written out here independently of geometry/helicoid_patch.cpp, in long double.
double design_sector_area(double dtheta, double r_root, double r_tip, double c) {
  auto F = [c](long double rho) {
    const long double s = std::sqrt(rho * rho + static_cast<long double>(c) * c);
    return rho / 2 * s + static_cast<long double>(c) * c / 2 * std::log(rho + s);
  };
  return static_cast<double>(dtheta * (F(r_tip) - F(r_root)));
}

/// The same area by 20-point Gauss-Legendre quadrature of the area element |X_rho x X_theta| =
/// sqrt(rho^2 + c^2) over rho: checks the closed form itself (the integrand is smooth, so the rule is
/// exact to round-off).
double quadrature_sector_area(double dtheta, double r_root, double r_tip, double c) {
  static const double x[10] = {0.0765265211334973, 0.2277858511416451, 0.3737060887154195, 0.5108670019508271,
                               0.6360536807265150, 0.7463319064601508, 0.8391169718222188, 0.9122344282513259,
                               0.9639719272779138, 0.9931285991850949};
  static const double w[10] = {0.1527533871307258, 0.1491729864726037, 0.1420961093183820, 0.1316886384491766,
                               0.1181945319615184, 0.1019301198172404, 0.0832767415767048, 0.0626720483341091,
                               0.0406014298003869, 0.0176140071391521};
  const double mid = 0.5 * (r_root + r_tip), half = 0.5 * (r_tip - r_root);
  double sum = 0.0;
  for (int k = 0; k < 10; ++k)
    for (double sgn : {-1.0, 1.0}) {
      const double rho = mid + sgn * half * x[k];
      sum += w[k] * std::sqrt(rho * rho + c * c);
    }
  return dtheta * half * sum;
}

}  // namespace

TEST_CASE("a contact point on the front face lands in the sector of its angle back from the thread end",
          "[physics][measure][sectors]") {
  const WormSpec spec = okb1_worm();
  const int turns = 2;
  // Expected value: ARCHITECTURE.md §8 / helicoid_sectors.hpp, sector = floor(angle / 60 deg) for
  // angles within the last `turns` turns, -1 beyond; the angles below sit 1e-7 rad (0.4 um of arc at the
  // tip) on either side of the sector boundaries, in the middle of sectors, and past the measured turns.
  struct Probe {
    double back;  ///< rad back from the end
    int expected;
  };
  std::vector<Probe> probes;
  for (int k = 0; k < kSectorsPerTurn * turns; ++k) {
    probes.push_back({k * kSector + 1e-7, k});
    probes.push_back({(k + 0.5) * kSector, k});
    probes.push_back({(k + 1) * kSector - 1e-7, k});
  }
  probes.push_back({1e-9, 0});
  probes.push_back({turns * 2.0 * kPi + 1e-7, -1});  // first point past the measured turns
  probes.push_back({turns * 2.0 * kPi + 0.5, -1});
  probes.push_back({5.5 * 2.0 * kPi, -1});  // sixth (first) turn of the face, far from the end
  // The worm turns during a run: the same body points must map the same at other poses, and with the
  // wall translated along the axis.
  for (double pose : {0.0, 1.234, -2.9, 17.0 * kPi + 0.3}) {
    for (double z_offset : {0.0, 0.0123}) {
      const Wall wall = worm_wall(spec, pose, z_offset);
      for (double rho : {0.0150001, 0.0225, 0.0299999}) {
        for (const Probe& p : probes) {
          const Vec3 x = front_face_point(wall, spec, rho, p.back);
          // The point is on the face: the wall's own distance says so (1e-12 m).
          INFO(std::setprecision(10) << "pose " << pose << " rad, z offset " << z_offset << " m, rho " << rho
                                     << " m, angle back " << p.back << " rad: point (" << x.x() << ", " << x.y()
                                     << ", " << x.z() << "), distance " << wall.signed_distance(x) << " m");
          CHECK(std::abs(wall.signed_distance(x)) < 1e-12);
          // A ball centre 1 um off the face along its normal: the query's front-face point is x, with
          // its turn angle (to round-off of the rotations: 1e-9 rad).
          const FrozenPose pose = wall.motion.frozen();
          const Vec3 normal = pose.direction_to_world(std::get<Worm>(wall.shape).closest(pose.to_body(x)).normal);
          const Vec3 lifted = x + 1e-6 * normal;
          double turn = -1.0;
          wall.query(lifted, 1e-5, [&](const SurfacePoint& s) {
            if (s.feature == 0) turn = s.turn_angle;
          });
          CHECK(std::abs(turn - p.back) < 1e-9);
          CHECK(helicoid_sector(turn, turns) == p.expected);
        }
      }
    }
  }
}

TEST_CASE("sector areas of a single-section worm equal the closed-form helicoid patch area",
          "[physics][measure][sectors]") {
  for (double pitch : {0.050, 0.0317}) {
    WormSpec spec = okb1_worm();
    spec.sections.front().pitch = pitch;
    const Wall wall = worm_wall(spec, 0.7);
    const double c = pitch / (2.0 * kPi);
    for (int turns : {1, 2, 3}) {
      const std::vector<double> areas = helicoid_sector_areas(wall, turns);
      REQUIRE(areas.size() == static_cast<std::size_t>(kSectorsPerTurn * turns));
      const double expected = design_sector_area(kSector, 0.015, 0.030, c);
      const double quadrature = quadrature_sector_area(kSector, 0.015, 0.030, c);
      INFO(std::setprecision(16) << "pitch " << pitch << " m, turns " << turns << ": exact formula " << expected
                                 << " m^2, quadrature " << quadrature << " m^2, first sector " << areas.front()
                                 << " m^2");
      // The closed form against the integral of the area element (round-off only).
      CHECK(std::abs(quadrature / expected - 1.0) < 1e-12);
      // Expected: ARCHITECTURE.md §8 formula; tolerance 1e-12 relative (round-off of a few operations).
      for (double a : areas) CHECK(std::abs(a / expected - 1.0) < 1e-12);
    }
  }
  // Sanity of the magnitude: a flat annulus sector would be pi/3 * (R^2 - r^2) / 2 = 3.53e-4 m^2; the
  // helicoid's tilt makes it slightly larger.
  const Wall wall = worm_wall(okb1_worm(), 0.0);
  const double a = helicoid_sector_areas(wall, 1).front();
  const double flat = kSector * (0.030 * 0.030 - 0.015 * 0.015) / 2.0;
  CHECK(a > flat);
  CHECK(a < 1.1 * flat);
}

TEST_CASE("sectors past the start of a short front face have no area", "[physics][measure][sectors]") {
  // 1.5 turns of face (75 mm at 50 mm pitch) measured over 2 turns: sectors 0..8 are whole, 9..11 lie
  // before the face's start (helicoid_patch.hpp: "one beyond it has area 0").
  const Wall wall = worm_wall(okb1_worm(0.075), 0.0);
  const std::vector<double> areas = helicoid_sector_areas(wall, 2);
  REQUIRE(areas.size() == 12);
  const double whole = design_sector_area(kSector, 0.015, 0.030, 0.050 / (2.0 * kPi));
  for (int k = 0; k < 9; ++k) CHECK(std::abs(areas[k] / whole - 1.0) < 1e-12);
  for (int k = 9; k < 12; ++k) CHECK(areas[k] == 0.0);
}
