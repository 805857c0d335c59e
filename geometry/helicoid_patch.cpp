#include "geometry/helicoid_patch.hpp"

#include <algorithm>
#include <cmath>

namespace pressdem {

double helicoid_area_primitive(double rho, double c) noexcept {
  const double s = std::sqrt(rho * rho + c * c);
  return 0.5 * rho * s + 0.5 * c * c * std::log(rho + s);
}

double helicoid_patch_area(double dtheta, double rho0, double rho1, double c) noexcept {
  return dtheta * (helicoid_area_primitive(rho1, c) - helicoid_area_primitive(rho0, c));
}

double helicoid_sector_area(int sector, double sector_angle, double face_angle, double rho0, double rho1,
                            double c) noexcept {
  const double a0 = sector * sector_angle;
  const double a1 = std::min(a0 + sector_angle, face_angle);
  if (!(a1 > a0)) return 0.0;
  return helicoid_patch_area(a1 - a0, rho0, rho1, c);
}

void helicoid_sector_areas(double sector_angle, double face_angle, double rho0, double rho1, double c, double* out,
                           int count) noexcept {
  for (int k = 0; k < count; ++k) out[k] = helicoid_sector_area(k, sector_angle, face_angle, rho0, rho1, c);
}

}  // namespace pressdem
