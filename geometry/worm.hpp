#pragma once
/// A worm made of square-thread sections (the OKB-1 head has three), as one wall.
///
/// Sections follow each other along +z from z_start; section i is a ThreadSolid (thread_solid.hpp)
/// over [z_i, z_i + length_i] with its own pitch, thickness angle, root radius and hand, the common
/// tip radius (= casing radius).  A section's start angle defaults to the previous section's end angle,
/// which makes the front face continuous across the join.  Every section but the last is clipped by
/// the plane of its upper join (its back face runs up to that plane); the last carries the end face.
/// Where the thread cross-sections of two sections differ on a join plane (different thickness angle,
/// or a given start angle), the uncovered part is a planar step face (JoinStep).
///
/// Feature ids: 0 front face, 1 back face, 2 end face (as ThreadSolid), 3 join step.  query() emits
/// per feature the single closest point over the sections (the front faces of two sections meeting
/// at a join give one contact), a shared edge once.  All sections have the same hand convention as
/// ThreadSolid: for hand = +1 material is conveyed toward +z when the angular velocity is negative.
/// Either every section has thickness angle 0 (zero-thickness helicoid) or none has.
#include <optional>
#include <vector>

#include "geometry/join_step.hpp"
#include "geometry/thread_solid.hpp"

namespace pressdem {

/// One worm section (SI units).
struct WormSection {
  double length = 0.1;            ///< axial length (m), > 0
  double pitch = 0.05;            ///< pitch (m), > 0
  double thickness_angle = 0.0;   ///< thread thickness angle beta (rad) in [0, 2 pi)
  double root_radius = 0.015;     ///< root radius (m)
  int hand = 1;                   ///< +1 right-handed, -1 left-handed
  std::optional<double> start_angle;  ///< body angle of the front face at the section start (rad); default: continuous
};

/// Parameters of a Worm.
struct WormSpec {
  double z_start = 0.0;       ///< lower end of the first section (m)
  double tip_radius = 0.030;  ///< thread tip radius of every section (m)
  double start_angle = 0.0;   ///< front-face body angle at z_start (rad) unless sections[0] gives one
  std::vector<WormSection> sections;
};

/// The worm wall (body frame of the worm; see the file comment).
struct Worm {
 public:
  /// Builds the sections and join steps; throws std::invalid_argument on a bad spec.
  explicit Worm(const WormSpec& spec);

  /// Global closest surface point; distance < 0 inside the thread material.
  SurfacePoint closest(const Vec3& p) const noexcept;
  double signed_distance(const Vec3& p) const noexcept { return closest(p).distance; }
  /// Emits each distinct local closest point closer than reach (m), at most one per feature.
  template <class Emit>
  void query(const Vec3& p, double reach, Emit&& emit) const {
    SurfacePoint found[4];
    const int n = contacts(p, reach, found);
    for (int i = 0; i < n; ++i) emit(static_cast<const SurfacePoint&>(found[i]));
  }
  /// Non-template core of query(): writes up to 4 points to out, returns how many.
  int contacts(const Vec3& p, double reach, SurfacePoint* out) const noexcept;
  /// Whether p lies in the thread material of some section.
  bool contains(const Vec3& p) const noexcept;
  /// Largest distance of the surface from the axis (m).
  double max_radius() const noexcept { return tip_radius_; }

  const std::vector<ThreadSolid>& sections() const noexcept { return sections_; }
  const std::vector<JoinStep>& steps() const noexcept { return steps_; }
  /// Body angle (rad) where the front face ends (the end face lies there).
  double end_angle() const noexcept { return sections_.back().theta_end; }
  /// Height (m) where the front face ends.
  double end_z() const noexcept { return sections_.back().spec.z_end; }
  /// Angular length (rad) of the whole front face, summed over the sections.
  double front_angle_length() const noexcept;
  /// Angle (rad, >= 0) back along the front face from the worm's end to the turn position of a point
  /// on or near the front face (see ThreadSolid::thread_angle_from_end), across sections.
  double thread_angle_from_end(const Vec3& p) const noexcept;
  /// Exact area (m^2) of the front face between angles a0 <= a1 (rad) measured back from the end,
  /// rho from each section's root to the tip: sum of helicoid_patch_area over the sections crossed.
  double front_patch_area(double a0, double a1) const noexcept;

 private:
  struct Flags {
    int step[2][2] = {{-1, -1}, {-1, -1}};  ///< [front/back][top/bottom clip]: index of the step the edge borders, or -1
  };
  bool section_near(int i, double z, double margin) const noexcept;
  /// contains(p), telling the last section it looked at (known, -1: none) and p's canonical
  /// coordinates there.
  bool contains(const Vec3& p, int& known, ThreadLocal& known_local) const noexcept;
  SurfacePoint step_point(const JoinStep& s, const JoinStep::Hit& h, const Vec3& p, bool inside) const noexcept;
  /// Section i's surface point of a hit, its turn angle counted from the worm's end.
  SurfacePoint section_point(int i, const FaceHit& h, const ThreadLocal& L, bool inside) const noexcept;

  std::vector<ThreadSolid> sections_;
  std::vector<JoinStep> steps_;
  std::vector<Flags> flags_;
  std::vector<double> angle_after_;  ///< per section: the front face's angle (rad) in the sections after it
  double tip_radius_ = 0.0;
};

}  // namespace pressdem
