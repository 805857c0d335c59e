#pragma once
/// The reference 7 mm ball of the oil-press study (Table 1 of the paper), shared by the physics and
/// stability tests: radius 3.5 mm, 500 kg/m^3, kn = ks = 2000 N/m.
#include <numbers>

namespace pressdem::test_support {

inline constexpr double kRadius = 0.0035;    ///< m
inline constexpr double kDensity = 500.0;    ///< kg/m^3
inline constexpr double kStiffness = 2000.0; ///< N/m, normal and shear
inline const double kMass = kDensity * 4.0 / 3.0 * std::numbers::pi * kRadius * kRadius * kRadius;  ///< 8.98e-5 kg
inline const double kInertia = 0.4 * kMass * kRadius * kRadius;  ///< solid sphere, kg m^2

}  // namespace pressdem::test_support
