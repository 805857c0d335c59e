#pragma once
/// Sectors of the worm's front helicoid face (reference paper, section 3.2): each 360 deg of the
/// last `turns` turns split into six 60 deg sectors, numbered from the thread's end point as 0.
#include <vector>

#include "geometry/wall.hpp"

namespace pressdem {

inline constexpr int kSectorsPerTurn = 6;

/// Exact areas (m^2) of the 6 * turns sectors of the worm wall's front face.
std::vector<double> helicoid_sector_areas(const Wall& worm_wall, int turns);

/// Sector of a front-face point at turn angle `turn_angle` (rad back from the worm's end,
/// SurfacePoint::turn_angle), or -1 outside the measured turns.
int helicoid_sector(double turn_angle, int turns);

}  // namespace pressdem
