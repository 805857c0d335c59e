#pragma once
/// Basic vector type of the engine: SI units throughout (m, m/s, N, ...).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace pressdem {

using Vec3 = Eigen::Vector3d;

}  // namespace pressdem
