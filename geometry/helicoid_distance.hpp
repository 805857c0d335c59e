#pragma once
/// Exact squared distance from a point to a square-thread helicoid face, reduced to one dimension.
///
/// Frame of this header ("well frame"): the query point lies at radius r (m) on the +x axis,
/// at height c*s above the helicoid point of parameter u = 0.  The face is the ruled surface
///   X(rho, u) = (rho cos u, rho sin u, c u),   rho in [r_root, r_tip],
/// and the squared distance to its point of parameter u, minimised over rho for that u, is
///   D(u) = h(u) + c^2 (u - s)^2,   h(u) = |(r, 0) - rho*(u) (cos u, sin u)|^2,
///   rho*(u) = clamp(r cos u, r_root, r_tip)          (the exact best radius for fixed u).
/// h is even, 2 pi periodic and nondecreasing on [0, pi]; its curvature changes sign only at a few
/// analytic breakpoints, so [-pi, pi] splits into convex pieces (at most one local minimum each,
/// found by Newton with a bisection fallback) and concave pieces (minimum at an end).
/// Everything is allocation free; one WellProfile is built per query point and face geometry.

namespace pressdem::helicoid {

/// Minimum of D over an interval of u.
struct Minimum {
  double u = 0.0;             ///< parameter of the minimiser, relative to the well centre (rad)
  double cos_u = 1.0;         ///< cos(u)
  double sin_u = 0.0;         ///< sin(u)
  double rho = 0.0;           ///< radius of the closest face point (m)
  double d2 = 1e300;          ///< squared distance (m^2); 1e300 when nothing was found
  bool rho_clamped = false;   ///< rho sits on r_root or r_tip (a root or tip edge of the face)
  int end = 0;                ///< -1: u is the interval's lower bound, +1: its upper bound, 0: inside
};

/// D(u) of one query radius r against one face (r_root, r_tip, c), and the safeguarded Newton search
/// of one convex piece of it: what WellProfile and ChannelWell share.
class WellCurve {
 public:
  /// r: radius of the query point (m, >= 0); r_root < r_tip: radial extent of the face (m);
  /// c: pitch / (2 pi) (m/rad, > 0).
  WellCurve(double r, double r_root, double r_tip, double c) noexcept
      : r_(r), r2_(r * r), r_root_(r_root), r_tip_(r_tip), c2_(c * c) {}

  /// D(u) (m^2) and the best radius for that u (m).
  double distance2(double u, double s, double& rho) const noexcept;
  /// dD/du (m^2/rad).
  double slope(double u, double s) const noexcept { return derivative(u, s); }

  double radius() const noexcept { return r_; }

 protected:
  struct Eval {
    double d, d1, d2;
  };
  void eval_sc(double u, double su, double cu, double s, Eval& e) const noexcept;
  void candidate_sc(double s, double u, double su, double cu, int end, Minimum& best) const noexcept;
  double derivative(double u, double s) const noexcept;
  void fill(double u, double s, Minimum& m, int end) const noexcept;
  void point_candidate(double s, double u, int end, Minimum& best) const noexcept;
  /// Whether a lower bound of D over all u is not below best.d2 (s as in minimize): prunes a well far
  /// from the point before any trigonometry.
  bool beyond_best(double s, const Minimum& best) const noexcept;
  /// The root of D' linearised at u = 0 (rad): Newton's start on a piece around the well centre.
  double linearised_root(double s) const noexcept;
  /// Newton from u on the convex piece [lo0, hi0] (ends tagged end_lo, end_hi for Minimum::end),
  /// safeguarded by a bracket whose end signs are learnt lazily (an end is evaluated only when Newton
  /// wants to leave through it); lowers best to the piece's minimum. An open end (lo_open, hi_open)
  /// is known only to lie beyond its value (below lo0, above hi0): a step that would need the end
  /// itself gives up, and false says so, best untouched.
  bool newton(double s, double lo0, double hi0, bool lo_open, bool hi_open, int end_lo, int end_hi, double u,
              Minimum& best) const noexcept;

  double r_, r2_, r_root_, r_tip_, c2_;
};

/// The distance profile D(u) of one query radius r against one face (r_root, r_tip, c).
class WellProfile : public WellCurve {
 public:
  WellProfile(double r, double r_root, double r_tip, double c) noexcept;

  /// Lowers `best` to the minimum of D over u in [ul, uh] (a subset of [-pi, pi]) when that minimum
  /// is below best.d2; s is the point's height above the well centre divided by c (rad).
  /// Pieces whose lower bound is not below best.d2 are skipped, so pass the best value found so far.
  /// Always true (the form ChannelWell::minimize shares).
  bool minimize(double s, double ul, double uh, Minimum& best) const noexcept;

 private:
  double profile_h(double u) const noexcept;
  void convex_piece(double s, double pl, double ph, double ul, double uh, Minimum& best) const noexcept;
  bool in_concave_zone(double u) const noexcept;

  double a1_;  ///< convex central piece is [-a1, a1] (rad)
  double uc_;  ///< root clamping starts at |u| = uc (rad)
  double up_;  ///< root-clamped part is convex for |u| <= up (rad)
  bool merged_;  ///< no concave gap between the central piece and the root piece: [-up, up] convex
};

/// WellProfile::minimize without the breakpoints (no inverse cosines) where a ball touches a face
/// in the thread's channel: the query radius inside the face (r_root < r <= r_tip), the point's
/// height |s| below the central piece's half-width, and the window reaching from the point's height
/// past the central piece on the other side (or a window past every convex piece, a concave zone).
/// The central piece's ends are then known only to lie in [inner, outer] from the well centre, and
/// the search is WellProfile's own Newton, so that where minimize() answers it lowers best exactly as
/// WellProfile::minimize; elsewhere it answers false (tests/geometry/test_thread_solid.cpp compares
/// the two bit for bit).
class ChannelWell : public WellCurve {
 public:
  ChannelWell(double r, double r_root, double r_tip, double c) noexcept;

  /// As WellProfile::minimize, or false (best untouched) where that needs the breakpoints.
  bool minimize(double s, double ul, double uh, Minimum& best) const noexcept;

 private:
  double inner_ = 0.0;  ///< below the half-width of the central piece (rad); 0: no channel search
  double outer_ = 0.0;  ///< above the root-clamped part's end up (rad)
};

}  // namespace pressdem::helicoid
