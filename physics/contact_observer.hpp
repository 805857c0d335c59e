#pragma once
/// Hook through which measurements see individual contacts; the force loops call it only when a
/// scene asks for a measurement, so an unmeasured run pays nothing.
#include <cstdint>

#include "core/vec3.hpp"

namespace pressdem {

struct PairContactEvent {
  std::uint32_t i = 0, j = 0;   ///< storage slots of the two particles
  Vec3 point;                   ///< contact point (m), world frame
  double normal_force = 0.0;    ///< N, compressive > 0
  double slip_energy = 0.0;     ///< J dissipated by slip in this step
};

/// The touching pairs of one batch of the pair loop (physics/pair_batch.hpp), in list order: pair k
/// is balls i[k] and j[k], its contact point position[i[k]] - arm_i[k] n_k.
struct PairContactBatch {
  int count = 0;
  const std::uint32_t *i = nullptr, *j = nullptr;      ///< storage slots
  const Vec3* position = nullptr;                      ///< of every ball (m)
  const double *arm_i = nullptr;                       ///< lever arm of ball i (m)
  const double *nx = nullptr, *ny = nullptr, *nz = nullptr;  ///< unit normal from j towards i
  const double *normal_force = nullptr;                ///< N, compressive > 0
  const double *slip_energy = nullptr;                 ///< J dissipated by slip in this step

  PairContactEvent event(int k) const noexcept {
    return {i[k], j[k], position[i[k]] - arm_i[k] * Vec3(nx[k], ny[k], nz[k]), normal_force[k], slip_energy[k]};
  }
};

struct WallContactEvent {
  std::uint32_t particle = 0;   ///< storage slot
  int wall = 0;                 ///< index into the scene's walls
  int feature = 0;              ///< face of the wall
  Vec3 point;                   ///< contact point on the wall surface (m), world frame
  Vec3 normal;                  ///< unit, from the wall into the particle
  double normal_force = 0.0;    ///< N, compressive > 0
  double slip_energy = 0.0;     ///< J dissipated by slip in this step
  double turn_angle = 0.0;      ///< a worm's front face: SurfacePoint::turn_angle (rad); 0 elsewhere
};

class ContactObserver {
 public:
  virtual ~ContactObserver() = default;
  /// Called once per step before the force loops with the number of report lanes. Every event
  /// comes with its lane (0 .. lanes-1), a fixed function of where the contact lies in the particle
  /// storage, not of the thread: one thread at a time reports on a lane, so per-lane buffers need
  /// no locks, and summing them in lane order gives the same result for every thread count.
  virtual void begin_step(int lanes) = 0;
  virtual void on_pair(int lane, const PairContactEvent& e) = 0;
  /// The pairs of one batch, in list order; the force loop calls this once per batch. By default
  /// on_pair for each; an observer overrides it to take a batch without a call per pair.
  virtual void on_pairs(int lane, const PairContactBatch& batch) {
    for (int k = 0; k < batch.count; ++k) on_pair(lane, batch.event(k));
  }
  virtual void on_wall(int lane, const WallContactEvent& e) = 0;
  /// Called after the force loops of the step; dt in s.
  virtual void end_step(double dt) = 0;
};

}  // namespace pressdem
