#pragma once
/// One section of a square-thread worm: the solid between two helicoid faces, as an analytic wall.
///
/// Body frame: axis z through the origin (see rigid_motion.hpp).  With c = pitch / (2 pi) (m/rad) and
/// hand h = +1 (right-handed) or -1 (left-handed), the FRONT face (the conveying side, facing +z) is
///   X(rho, theta) = (rho cos theta, rho sin theta, z_start + h c (theta - start_angle)),
///   rho in [root_radius, tip_radius], for the body angles theta where z_start <= z <= z_end.
/// The face rises with body angle for h = +1.  It ends where it reaches z_end, at body angle
///   theta_end = start_angle + h (z_end - z_start) / c.
/// The BACK face is the front face turned about the axis by the thickness angle beta, which puts it
/// c*beta below the front face (90 deg = a quarter pitch of axial thickness).  The solid lies between
/// the two faces.  With end_face = true it is closed at theta_end by the END face, the planar rectangle
/// in the half-plane at theta_end between the back and the front face, rho in [root_radius, tip_radius].
/// At z_start the solid is simply clipped (no face there; in the scenes that end lies inside a cover).
/// With end_face = false the solid is instead clipped by the plane z = z_end (the back face runs up to
/// that plane); Worm uses this for every section but the last.
///
/// Exposed surface: the front, back and end faces only.  The tip land (rho = tip_radius) lies on the
/// casing and the root land (rho = root_radius) on the shaft, so they are not part of this wall; the
/// signed distance of a point inside the solid is minus its distance to the nearest exposed face.
///
/// Conveying: in world coordinates the front face at a fixed world angle moves axially at -h c omega,
/// omega = RigidMotion::angular_velocity.  A right-handed worm (h = +1) pushes material toward +z when
/// omega < 0 (clockwise seen from +z); a left-handed one (h = -1) when omega > 0.
///
/// Feature ids (SurfacePoint::feature): 0 front face, 1 back face, 2 end face (with the end edges
/// shared with the front and back faces).  beta = 0 is a zero-thickness helicoid: unsigned distance,
/// 0 = the side facing +z (front side), 1 = the side facing -z, 2 = the end edge.
///
/// All lengths in m, angles in rad.  Queries allocate nothing and hold no state.
#include "geometry/helicoid_distance.hpp"
#include "geometry/surface_point.hpp"

namespace pressdem {

/// Parameters of a ThreadSolid (SI units).
struct ThreadSpec {
  double root_radius = 0.015;     ///< r_root: radius of the thread root (m), > 0
  double tip_radius = 0.030;      ///< R_tip: radius of the thread tip (m) (= casing radius), > root_radius
  double pitch = 0.050;           ///< P: axial advance of the front face per turn (m), > 0
  double thickness_angle = 0.0;   ///< beta: angular thickness (rad) in [0, 2 pi); axial thickness c*beta
  int hand = 1;                   ///< +1 right-handed (front face rises with body angle), -1 left-handed
  double start_angle = 0.0;       ///< body angle (rad) at which the front face is at z_start
  double z_start = 0.0;           ///< lower clip plane (m)
  double z_end = 0.3;             ///< height where the front face ends (m), > z_start
  bool end_face = true;           ///< true: closed by the end face at theta_end; false: clipped at z_end
};

/// Coordinates of a query point in the thread's canonical frame: the body frame turned so that the
/// thread's end lies at angle 0, mirrored for h = -1 so that the thread is right-handed, and shifted
/// so that the front face reaches height 0 at the end.  There the front face is (rho cos t, rho sin t, c t),
/// t in [t_start, 0], the back face (rho cos t, rho sin t, c (t - beta)), and the end face lies at
/// angle 0, y = 0, with its free side y > 0.
struct ThreadLocal {
  double x = 0.0, y = 0.0, zeta = 0.0;  ///< canonical coordinates (m)
  double r = 0.0;                       ///< distance from the axis (m)
  double cos_phi = 1.0, sin_phi = 0.0;  ///< direction of the point about the axis
  double phi = 0.0;                     ///< canonical angle of the point (rad) in (-pi, pi]
  double tau = 0.0;                     ///< zeta / c: face parameter at the point's height (rad)
};

/// A candidate closest point on one face, in canonical coordinates.
struct FaceHit {
  /// Which end of the face's parameter range the point sits on.
  enum Clip { kNone = 0, kEnd = 1, kTopClip = 2, kBottomClip = 3 };
  double d2 = 1e300;          ///< squared distance (m^2); 1e300 when there is no candidate
  Vec3 q = Vec3::Zero();      ///< the point (canonical, m)
  Vec3 n = Vec3::UnitZ();     ///< face normal toward the face's free side (canonical)
  int face = 0;               ///< 0 front, 1 back, 2 end
  bool edge = false;          ///< on an edge or corner of its face (contact normal from p - q)
  int clip = kNone;           ///< for helicoid faces: at the thread's end, the z_end clip or the z_start clip
  int end_edge = 0;           ///< for the end face: +1 on the edge shared with the front face, -1 back, 0 none
  bool valid() const noexcept { return d2 < 1e299; }
};

/// A square-thread worm section as a wall (see the file comment for geometry and conventions).
struct ThreadSolid {
  ThreadSpec spec;
  double c = 0.0;            ///< pitch / (2 pi) (m/rad)
  double theta_end = 0.0;    ///< body angle where the front face reaches z_end (rad)
  double t_start = 0.0;      ///< canonical parameter of the front face at z_start (rad, <= 0)
  double cos_end = 1.0, sin_end = 0.0;

  /// Checks the spec (throws std::invalid_argument naming the bad field) and derives the constants.
  explicit ThreadSolid(const ThreadSpec& s);

  /// Global closest point of the exposed surface; distance < 0 inside the thread material.
  SurfacePoint closest(const Vec3& p) const noexcept;
  /// Signed distance (m): > 0 on the free side, < 0 inside the material (unsigned for beta = 0).
  double signed_distance(const Vec3& p) const noexcept { return closest(p).distance; }
  /// Calls emit(const SurfacePoint&) once for every distinct local closest point closer than reach (m),
  /// at most one per feature: for a free point the front face of the turn below and the back face of
  /// the turn above (for a point beside the thread, radius below the root or beyond the tip, the front
  /// face above and the back face below, reached around the root or tip edge), and the end face when
  /// the point sees it; an edge shared by two faces is emitted once.  A point inside the material gets
  /// only its global closest point (negative distance).  Below z_start (inside the first cover) faces
  /// seen through the clip are not reported.  Assumes reach below about half the axial gap between
  /// turns.  Distances of free points are >= 0; normals are unit, from the surface to the point's side.
  template <class Emit>
  void query(const Vec3& p, double reach, Emit&& emit) const {
    SurfacePoint found[3];
    const int n = contacts(p, reach, found);
    for (int i = 0; i < n; ++i) emit(static_cast<const SurfacePoint&>(found[i]));
  }
  /// Non-template core of query(): writes up to 3 points to out, returns how many.
  int contacts(const Vec3& p, double reach, SurfacePoint* out) const noexcept;
  /// Largest distance of the surface from the axis (m): the tip radius.
  double max_radius() const noexcept { return spec.tip_radius; }

  /// Angle (rad, >= 0) measured back along the thread from its end (theta_end) to the turn position of
  /// a point on or near the front face: the point's own angle about the axis, unwrapped onto the front
  /// face turn nearest to it in z.  Helicoid sector = floor(angle / (pi/3)), 0 next to the end.
  double thread_angle_from_end(const Vec3& p) const noexcept;
  /// Angular length of the front face (rad): (z_end - z_start) / c.
  double front_angle_length() const noexcept { return -t_start; }

  // Building blocks shared with Worm.
  ThreadLocal local(const Vec3& p) const noexcept;
  bool contains(const ThreadLocal& L) const noexcept;
  helicoid::WellProfile profile(const ThreadLocal& L) const noexcept;
  /// Global closest point of the front (back) face; none when it is not closer than sqrt(limit2) m.
  FaceHit front_global(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2 = 1e300) const noexcept;
  FaceHit back_global(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2 = 1e300) const noexcept;
  /// Whether the point lies in the thread's helical band: between a back and a front face turn at its
  /// own angle (within the clips), whatever its radius.  contains() = in_band() and radius in range.
  bool in_band(const ThreadLocal& L) const noexcept;
  /// Front face of the turn below the point (candidates at or beyond sqrt(limit2) m are dropped).
  FaceHit front_below(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2 = 1e300) const noexcept;
  /// Front face of the turn above the point (for points in the band).
  FaceHit front_above(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2 = 1e300) const noexcept;
  /// Back face of the turn above the point.
  FaceHit back_above(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2 = 1e300) const noexcept;
  /// Back face of the turn below the point (for points in the band).
  FaceHit back_below(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2 = 1e300) const noexcept;
  /// Closest point of a clip edge of the front (face 0) or back (face 1) face: the radial segment where
  /// the face meets the z_end plane (top) or the z_start plane (bottom); none beyond sqrt(limit2) m.
  FaceHit clip_edge(const ThreadLocal& L, const helicoid::WellProfile& wp, int face, bool top,
                    double limit2) const noexcept;
  /// The front and back candidates a free point sees: outside the band the front face below and the
  /// back face above; in the band (radius outside the thread: shaft or beyond the tip) the front face
  /// above and the back face below, reached around the root or tip edge.
  void face_candidates(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2, FaceHit& front,
                       FaceHit& back) const noexcept;
  /// face_candidates() without the distance profile's breakpoints (helicoid::ChannelWell) for a free
  /// point outside the band, where that search gives the same candidates bit for bit: most points
  /// that touch a face in the thread's channel. False where it cannot tell (front and back then
  /// undefined): the caller takes face_candidates().
  bool channel_candidates(const ThreadLocal& L, double limit2, FaceHit& front, FaceHit& back) const noexcept;
  /// Whether a free point sees the end face's closest point (not a shared-edge point): from the end
  /// face's free side, or around the root or tip edge.
  bool end_visible(const ThreadLocal& L) const noexcept {
    return L.y >= 0.0 || L.r < spec.root_radius || L.r > spec.tip_radius;
  }
  FaceHit end_hit(const ThreadLocal& L) const noexcept;
  /// Global closest of the section's faces (beta = 0: side relabelled), unsigned; none when it is not
  /// closer than sqrt(limit2) m.
  FaceHit nearest(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2 = 1e300) const noexcept;
  /// Body-frame surface point of a hit; inside selects the sign of distance and edge normals.
  SurfacePoint to_body(const FaceHit& h, const ThreadLocal& L, bool inside) const noexcept;
  /// Local query candidates of a free point (no reach test), the end-edge sharing resolved.
  int free_candidates(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2,
                      FaceHit* out) const noexcept;

 private:
  /// face_min() (and front_below(), back_above()) with the profile type Profile (helicoid::WellProfile
  /// or helicoid::ChannelWell): false where the profile could not minimise.
  template <class Profile>
  bool face_min_with(const Profile& wp, const ThreadLocal& L, int face, double delta, double lo, double hi,
                     int clip_lo, int clip_hi, double limit2, FaceHit& hit) const noexcept;
  template <class Profile>
  bool front_below_with(const ThreadLocal& L, const Profile& wp, double limit2, FaceHit& hit) const noexcept;
  template <class Profile>
  bool back_above_with(const ThreadLocal& L, const Profile& wp, double limit2, FaceHit& hit) const noexcept;
  FaceHit face_min(const helicoid::WellProfile& wp, const ThreadLocal& L, int face, double delta, double lo,
                   double hi, int clip_lo, int clip_hi, double limit2) const noexcept;
  FaceHit face_window(const helicoid::WellProfile& wp, const ThreadLocal& L, int face, double delta, double a,
                      double b, int clip_a, int clip_b, double limit2) const noexcept;
  double back_lower() const noexcept { return t_start + spec.thickness_angle; }
  double back_upper() const noexcept { return spec.end_face ? 0.0 : spec.thickness_angle; }
  int upper_clip() const noexcept { return spec.end_face ? FaceHit::kEnd : FaceHit::kTopClip; }
};

}  // namespace pressdem
