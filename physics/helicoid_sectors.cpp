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

int helicoid_sector(const Wall& worm_wall, const Vec3& world_point, int turns) {
  const Worm& worm = std::get<Worm>(worm_wall.shape);
  const double angle = worm.thread_angle_from_end(worm_wall.motion.to_body(world_point));
  const int sector = static_cast<int>(std::floor(angle / kSectorAngle));
  return sector >= 0 && sector < kSectorsPerTurn * turns ? sector : -1;
}

}  // namespace pressdem
