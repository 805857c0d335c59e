#pragma once
/// The small settling bed of the time-step tests: a 4 x 4 x 4 lattice of the reference balls in an
/// open plane box (floor z = 0 and four side walls, gravity along -z, local damping 0.14), built in
/// code and as the same scene text for io/scene.hpp. The lattice is loose (spacing 2.2 R) and each
/// ball gets a small lateral velocity that differs from ball to ball, so that the bed shuffles while
/// it settles and every contact mode (ball-ball and ball-wall, normal and tangential with rotation)
/// is excited.
#include <cstdio>
#include <string>

#include "stability_support.hpp"

namespace pressdem::stability {

inline constexpr int kBedCount = 4;                     ///< balls per lattice edge
inline constexpr double kBedSpacing = 2.2 * kRadius;    ///< m
inline constexpr double kBedHalfWidth = 0.016;          ///< m, box [-w, w]^2 (the lattice spans 30.8 mm)
inline const double kBedOrigin = -1.5 * kBedSpacing;    ///< m, x and y of the first lattice ball
inline const double kBedHeight = kRadius + 0.001;       ///< m, z of the lowest layer

/// Deterministic lateral velocity of ball k (m/s), a few cm/s, different for every ball.
inline Vec3 bed_velocity(int k) {
  const double a = 2.399963 * k;  // golden angle: directions spread without a pattern
  return 0.03 * Vec3(std::cos(a), std::sin(a), 0.0);
}

inline std::vector<Wall> bed_walls() {
  const double w = kBedHalfWidth;
  return {plane_wall("floor", Vec3::Zero(), Vec3::UnitZ()), plane_wall("x_low", Vec3(-w, 0, 0), Vec3::UnitX()),
          plane_wall("x_high", Vec3(w, 0, 0), -Vec3::UnitX()), plane_wall("y_low", Vec3(0, -w, 0), Vec3::UnitY()),
          plane_wall("y_high", Vec3(0, w, 0), -Vec3::UnitY())};
}

inline ParticleStore bed_particles() {
  ParticleStore p;
  int k = 0;
  for (int iz = 0; iz < kBedCount; ++iz)
    for (int iy = 0; iy < kBedCount; ++iy)
      for (int ix = 0; ix < kBedCount; ++ix, ++k)
        p.add(Vec3(kBedOrigin + ix * kBedSpacing, kBedOrigin + iy * kBedSpacing, kBedHeight + iz * kBedSpacing),
              bed_velocity(k), kRadius, kDensity);
  return p;
}

inline SimulationConfig bed_config() {
  SimulationConfig c = reference_config();
  c.gravity = Vec3(0.0, 0.0, -9.81);
  return c;
}

/// The box the centres must stay in (m).
inline std::function<std::string(const Simulation&)> inside_bed() {
  const double w = kBedHalfWidth;
  return inside_box(Vec3(-w, -w, 0.0), Vec3(w, w, 0.2));
}

/// The bed as a scene file; `material` and `time` are the YAML maps' contents (flow style).
/// The scene reader has no per-ball velocities for a lattice, so the text lists every ball.
inline std::string bed_scene_text(const std::string& material, const std::string& time) {
  std::string s = "name: stability_bed\nmaterial: {" + material +
                  "}\n"
                  "damping: {model: local, coefficient: 0.14}\n"
                  "gravity: [0, 0, -9.81]\n"
                  "walls:\n";
  char buf[1024];
  const double w = kBedHalfWidth;
  std::snprintf(buf, sizeof buf,
                "  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}\n"
                "  - {name: x_low, type: plane, point: [%.17g, 0, 0], normal: [1, 0, 0]}\n"
                "  - {name: x_high, type: plane, point: [%.17g, 0, 0], normal: [-1, 0, 0]}\n"
                "  - {name: y_low, type: plane, point: [0, %.17g, 0], normal: [0, 1, 0]}\n"
                "  - {name: y_high, type: plane, point: [0, %.17g, 0], normal: [0, -1, 0]}\n",
                -w, w, -w, w);
  s += buf;
  s += "particles:\n";
  const ParticleStore p = bed_particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(buf, sizeof buf, "  - ball: {position: [%.17g, %.17g, %.17g], radius: %.17g, velocity: [%.17g, %.17g, 0]}\n",
                  p.position[i].x(), p.position[i].y(), p.position[i].z(), kRadius, p.velocity[i].x(),
                  p.velocity[i].y());
    s += buf;
  }
  s += "time: {" + time + "}\n";
  s += "output: {plots: false}\n";
  return s;
}

}  // namespace pressdem::stability
