#include "physics/helicoid_sectors.hpp"

#include <cmath>
#include <numbers>

namespace pressdem {

namespace {
constexpr double kSectorAngle = 2.0 * std::numbers::pi / kSectorsPerTurn;
}

std::vector<double> helicoid_sector_areas(const Wall& worm_wall, int turns) {
  const Worm& worm = std::get<Worm>(worm_wall.shape);
  std::vector<double> areas;
  for (int k = 0; k < kSectorsPerTurn * turns; ++k)
    areas.push_back(worm.front_patch_area(k * kSectorAngle, (k + 1) * kSectorAngle));
  return areas;
}

int helicoid_sector(double turn_angle, int turns) {
  if (!(turn_angle >= 0.0)) return -1;
  const int sector = static_cast<int>(std::floor(turn_angle / kSectorAngle));
  return sector >= 0 && sector < kSectorsPerTurn * turns ? sector : -1;
}

}  // namespace pressdem
