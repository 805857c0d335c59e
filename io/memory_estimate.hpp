#pragma once
/// The memory a scene needs, estimated before anything big is allocated, and the memory the
/// machine has: `check` prints the estimate, and the reader (fills included) and `sweep` refuse a
/// scene whose estimate exceeds what the machine has.
#include <cstddef>
#include <string>

namespace pressdem {

struct Scene;

/// Most balls a scene may hold: ball ids are 32-bit (core/particle_store.hpp).
inline constexpr double kMaxBalls = 4294967295.0;

struct MemoryEstimate {
  double balls = 0.0;           ///< ball count
  double bytes_per_ball = 0.0;  ///< store, wall histories and lists, neighbour entries, cell grid (bytes)
  double measurement_bytes = 0.0;  ///< per-thread buffers of the axial bins and helicoid sectors (bytes)
  double total() const noexcept { return balls * bytes_per_ball + measurement_bytes; }
};

/// Bytes a run holds per ball in a scene with `walls` walls.
double scene_bytes_per_ball(std::size_t walls);
/// The estimate of a whole scene (its balls are in scene.particles).
MemoryEstimate estimate_memory(const Scene& scene);
/// Bytes this machine can give: MemAvailable of /proc/meminfo, else the physical pages (sysconf).
double machine_memory_bytes();

/// Throws a SceneError "<where>: found <found>, expected a scene that fits in memory: it needs X GiB,
/// this machine has Y GiB" when `bytes` exceeds `available`, or when `balls` exceeds kMaxBalls.
/// `where` is "FILE:LINE: KEY" of the key that drives the need.
void require_memory(double bytes, double balls, double available, const std::string& where, const std::string& found);

}  // namespace pressdem
