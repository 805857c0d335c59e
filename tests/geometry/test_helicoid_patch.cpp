// Helicoid patch areas (ARCHITECTURE.md §8) against numerical integration of |dX/drho x dX/dt| over the patch.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "core/vec3.hpp"
#include "geometry/helicoid_patch.hpp"

using namespace pressdem;

namespace {
constexpr double kPi = std::numbers::pi;

// |X_rho x X_t| of X(rho, t) = (rho cos t, rho sin t, c t), from the partial derivatives.
double area_density(double rho, double t, double c) {
  const Vec3 x_rho(std::cos(t), std::sin(t), 0.0);
  const Vec3 x_t(-rho * std::sin(t), rho * std::cos(t), c);
  return x_rho.cross(x_t).norm();
}

// Adaptive Simpson in rho (tolerance far below the 1e-9 relative test bound).
double simpson(double a, double b, double t, double c, double fa, double fm, double fb, double whole, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = area_density(lm, t, c), frm = area_density(rm, t, c);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm), right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) < 1e-15 * std::abs(whole)) return left + right;
  return simpson(a, m, t, c, fa, flm, fm, left, depth - 1) + simpson(m, b, t, c, fm, frm, fb, right, depth - 1);
}

double numeric_area(double t0, double t1, double rho0, double rho1, double c) {
  // Midpoint rule in t (the density does not depend on t, any rule is exact up to rounding) times
  // adaptive Simpson in rho.
  const int nt = 16;
  double sum = 0.0;
  for (int i = 0; i < nt; ++i) {
    const double t = t0 + (t1 - t0) * (i + 0.5) / nt;
    const double fa = area_density(rho0, t, c), fb = area_density(rho1, t, c);
    const double fm = area_density(0.5 * (rho0 + rho1), t, c);
    const double whole = (rho1 - rho0) / 6.0 * (fa + 4.0 * fm + fb);
    sum += simpson(rho0, rho1, t, c, fa, fm, fb, whole, 40) * (t1 - t0) / nt;
  }
  return sum;
}
}  // namespace

TEST_CASE("helicoid_patch_area matches numerical integration", "[geometry][helicoid_patch]") {
  for (double pitch : {0.050, 0.040, 0.030, 0.002}) {
    const double c = pitch / (2.0 * kPi);
    for (double dtheta : {kPi / 3.0, 1.0, 2.0 * kPi}) {
      for (auto [r0, r1] : {std::pair{0.015, 0.030}, std::pair{0.016, 0.0175}, std::pair{0.001, 0.03}}) {
        const double exact = helicoid_patch_area(dtheta, r0, r1, c);
        const double num = numeric_area(0.3, 0.3 + dtheta, r0, r1, c);
        INFO("pitch " << pitch << " dtheta " << dtheta << " rho " << r0 << ".." << r1);
        REQUIRE(std::abs(exact - num) < 1e-9 * num);
      }
    }
  }
  // Flat limit c -> 0: an annulus sector, dtheta/2 (r1^2 - r0^2).
  REQUIRE(helicoid_patch_area(1.0, 0.015, 0.03, 1e-12) == Approx(0.5 * (0.03 * 0.03 - 0.015 * 0.015)).epsilon(1e-12));
}

TEST_CASE("helicoid sector areas count back from the end and stop at the face start", "[geometry][helicoid_patch]") {
  const double c = 0.05 / (2.0 * kPi), w = kPi / 3.0;
  const double face = 6.5 * w;  // six and a half sectors of front face
  double areas[8];
  helicoid_sector_areas(w, face, 0.015, 0.03, c, areas, 8);
  const double full = helicoid_patch_area(w, 0.015, 0.03, c);
  for (int k = 0; k < 6; ++k) REQUIRE(areas[k] == Approx(full).epsilon(1e-14));
  REQUIRE(areas[6] == Approx(0.5 * full).epsilon(1e-12));
  REQUIRE(areas[7] == 0.0);
  REQUIRE(helicoid_sector_area(2, w, face, 0.015, 0.03, c) == areas[2]);
}
