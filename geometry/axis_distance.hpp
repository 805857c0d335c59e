#pragma once
/// The distance of a point from the body z axis, the two ways the walls of revolution take it.
#include <cmath>

#include "core/vec3.hpp"

namespace pressdem {

/// As the contact queries take it (query()): sqrt(x^2 + y^2) (m), within an ulp of std::hypot and
/// several times cheaper in the wall loop.
inline double axis_distance(const Vec3& p) noexcept { return std::sqrt(p.x() * p.x() + p.y() * p.y()); }

/// Correctly rounded, as closest() and signed_distance() take it: std::hypot(x, y) (m). The fill's
/// rings tangent to a wall rest on it (physics/fill.cpp compares the wall distance with r + gap
/// exactly), so its last bit decides which of their balls are placed.
inline double exact_axis_distance(const Vec3& p) noexcept { return std::hypot(p.x(), p.y()); }

}  // namespace pressdem
