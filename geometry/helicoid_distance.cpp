#include "geometry/helicoid_distance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pressdem::helicoid {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int kMaxIterations = 100;
}  // namespace

WellProfile::WellProfile(double r, double r_root, double r_tip, double c) noexcept : WellCurve(r, r_root, r_tip, c) {
  // Breakpoints of h on [0, pi] (see the header): tip clamped on [0, uR], unclamped on [uR, uc]
  // (convex while cos 2u > -c^2/r^2), root clamped on [uc, pi] (convex while cos u > -c^2/(r r_root)).
  uc_ = r > r_root ? std::acos(r_root / r) : 0.0;
  const double u_tip = r > r_tip ? std::acos(r_tip / r) : 0.0;
  const double uq = r2_ > c2_ ? 0.5 * std::acos(-c2_ / r2_) : 0.5 * kPi;
  a1_ = std::clamp(uq, u_tip, uc_);
  up_ = r * r_root > c2_ ? std::acos(-c2_ / (r * r_root)) : kPi;
  merged_ = a1_ >= uc_;
}

void WellCurve::candidate_sc(double s, double u, double su, double cu, int end, Minimum& best) const noexcept {
  const double w = r_ * cu;
  const double du = u - s;
  double rho, d2;
  bool clamped;
  if (w >= r_root_ && w <= r_tip_) {
    rho = w;
    clamped = false;
    d2 = r2_ * su * su + c2_ * du * du;
  } else {
    rho = w < r_root_ ? r_root_ : r_tip_;
    clamped = true;
    const double dx = r_ - rho * cu, dy = rho * su;
    d2 = dx * dx + dy * dy + c2_ * du * du;
  }
  if (!(d2 < best.d2)) return;
  best.u = u;
  best.sin_u = su;
  best.cos_u = cu;
  best.rho = rho;
  best.rho_clamped = clamped;
  best.d2 = d2;
  best.end = end;
}

void WellCurve::eval_sc(double u, double su, double cu, double s, Eval& e) const noexcept {
  const double w = r_ * cu;
  const double du = u - s;
  double h, hpp, rho;
  if (w < r_root_ || w > r_tip_) {
    rho = w < r_root_ ? r_root_ : r_tip_;
    const double dx = r_ - rho * cu, dy = rho * su;
    h = dx * dx + dy * dy;
    hpp = 2.0 * r_ * rho * cu;
  } else {
    rho = w;
    h = r2_ * su * su;
    hpp = 2.0 * r_ * (rho * cu - r_ * su * su);
  }
  e.d = h + c2_ * du * du;
  e.d1 = 2.0 * r_ * rho * su + 2.0 * c2_ * du;
  e.d2 = hpp + 2.0 * c2_;
}

double WellCurve::derivative(double u, double s) const noexcept {
  const double su = std::sin(u), cu = std::cos(u);
  const double rho = std::clamp(r_ * cu, r_root_, r_tip_);
  return 2.0 * r_ * rho * su + 2.0 * c2_ * (u - s);
}

bool WellCurve::beyond_best(double s, const Minimum& best) const noexcept {
  // h(u) >= r^2 sin^2 u >= r^2 min(1, (2u/pi)^2) (distance to the line of the radial segment), so
  // D >= min(a b / (a + b) s^2, r^2) with a = 4 r^2 / pi^2, b = c^2.
  const double a = r2_ * (4.0 / (kPi * kPi));
  const double bound = std::min(a * c2_ / (a + c2_) * s * s, r2_);
  return bound >= best.d2;
}

double WellCurve::linearised_root(double s) const noexcept {
  const double rho0 = std::clamp(r_, r_root_, r_tip_);
  return c2_ * s / (r_ * rho0 + c2_);
}

double WellProfile::profile_h(double u) const noexcept {
  const double su = std::sin(u), cu = std::cos(u);
  const double w = r_ * cu;
  if (w >= r_root_ && w <= r_tip_) return r2_ * su * su;
  const double rho = w < r_root_ ? r_root_ : r_tip_;
  const double dx = r_ - rho * cu, dy = rho * su;
  return dx * dx + dy * dy;
}

double WellCurve::distance2(double u, double s, double& rho) const noexcept {
  const double su = std::sin(u), cu = std::cos(u);
  const double w = r_ * cu;
  const double du = u - s;
  if (w >= r_root_ && w <= r_tip_) {
    rho = w;
    return r2_ * su * su + c2_ * du * du;
  }
  rho = w < r_root_ ? r_root_ : r_tip_;
  const double dx = r_ - rho * cu, dy = rho * su;
  return dx * dx + dy * dy + c2_ * du * du;
}

void WellCurve::fill(double u, double s, Minimum& m, int end) const noexcept {
  const double su = std::sin(u), cu = std::cos(u);
  const double w = r_ * cu;
  const double du = u - s;
  m.u = u;
  m.sin_u = su;
  m.cos_u = cu;
  m.end = end;
  if (w >= r_root_ && w <= r_tip_) {
    m.rho = w;
    m.rho_clamped = false;
    m.d2 = r2_ * su * su + c2_ * du * du;
  } else {
    m.rho = w < r_root_ ? r_root_ : r_tip_;
    m.rho_clamped = true;
    const double dx = r_ - m.rho * cu, dy = m.rho * su;
    m.d2 = dx * dx + dy * dy + c2_ * du * du;
  }
}

bool WellProfile::in_concave_zone(double u) const noexcept {
  const double a = std::abs(u);
  if (a > up_) return true;
  return !merged_ && a > a1_ && a < uc_;
}

void WellCurve::point_candidate(double s, double u, int end, Minimum& best) const noexcept {
  if (c2_ * (u - s) * (u - s) >= best.d2) return;
  double rho;
  const double d2 = distance2(u, s, rho);
  if (d2 < best.d2) fill(u, s, best, end);
}

void WellProfile::convex_piece(double s, double pl, double ph, double ul, double uh, Minimum& best) const noexcept {
  const double lo0 = std::max(pl, ul), hi0 = std::min(ph, uh);
  if (lo0 > hi0) return;
  // Lower bound: h is even and nondecreasing in |u|; the quadratic is bounded by its distance to s.
  const double unear = (lo0 <= 0.0 && hi0 >= 0.0) ? 0.0 : (hi0 < 0.0 ? hi0 : lo0);
  const double gap = s < lo0 ? lo0 - s : (s > hi0 ? s - hi0 : 0.0);
  double h_near;
  if (unear == 0.0) {
    const double dx = r_ - std::clamp(r_, r_root_, r_tip_);
    h_near = dx * dx;
  } else if (std::abs(unear) == uc_) {
    h_near = r2_ - r_root_ * r_root_;  // r cos(uc) = r_root, unclamped: r^2 sin^2
  } else {
    h_near = profile_h(unear);
  }
  if (h_near + c2_ * gap * gap >= best.d2) return;
  const int end_lo = lo0 == ul ? -1 : 0, end_hi = hi0 == uh ? 1 : 0;
  if (lo0 == hi0) {
    point_candidate(s, lo0, end_lo, best);
    return;
  }
  // D is convex here, D' increases.
  double u;
  if (lo0 <= 0.0 && hi0 >= 0.0) {
    u = linearised_root(s);
  } else {
    u = std::clamp(s, lo0, hi0);
  }
  newton(s, lo0, hi0, false, false, end_lo, end_hi, u, best);
}

bool WellCurve::newton(double s, double lo0, double hi0, bool lo_open, bool hi_open, int end_lo, int end_hi, double u,
                       Minimum& best) const noexcept {
  // Each test against an open end is decided by its bound (lo0 lies above the true end, hi0 below
  // it) where the bound decides it as the end would; a bisection needs the end's value.
  double lo = lo0, hi = hi0;
  bool lo_known = false, hi_known = false;
  if (!(u > lo && u < hi)) {
    if (lo_open || hi_open) return false;
    u = 0.5 * (lo + hi);
  }
  Eval e{};
  double su = 0.0, cu = 1.0, u_eval = u;
  for (int it = 0; it < kMaxIterations; ++it) {
    su = std::sin(u);
    cu = std::cos(u);
    u_eval = u;
    eval_sc(u, su, cu, s, e);
    if (e.d1 < 0.0) {
      lo = u;
      lo_known = true;
      lo_open = false;
    } else if (e.d1 > 0.0) {
      hi = u;
      hi_known = true;
      hi_open = false;
    } else {
      break;
    }
    if (!(e.d2 > 0.0) && (e.d1 < 0.0 ? hi_open : lo_open)) return false;
    double next = e.d2 > 0.0 ? u - e.d1 / e.d2 : (e.d1 < 0.0 ? hi : lo);
    if (next >= hi && !hi_known) {
      if (hi_open) return false;
      if (derivative(hi0, s) <= 0.0) {
        point_candidate(s, hi0, end_hi, best);
        return true;
      }
      hi_known = true;
    } else if (next <= lo && !lo_known) {
      if (lo_open) return false;
      if (derivative(lo0, s) >= 0.0) {
        point_candidate(s, lo0, end_lo, best);
        return true;
      }
      lo_known = true;
    }
    const bool inside = next > lo && next < hi;  // a Newton step, else a bisection
    if (!inside) {
      if (lo_open || hi_open) return false;
      next = 0.5 * (lo + hi);
    }
    const double step = next - u;
    u = next;
    if (inside && std::abs(step) < 1e-8) break;
    if (hi - lo < 1e-15) {
      if (lo_open || hi_open) return false;
      break;
    }
  }
  // Final point: the sine and cosine of the last evaluation turned by the last step (a Newton step
  // below 1e-8 rad: the rotation is exact to O(step^3)); recomputed after any longer move.
  const double step = u - u_eval;
  if (std::abs(step) < 1e-8) {
    const double cs = 1.0 - 0.5 * step * step;
    candidate_sc(s, u, su * cs + cu * step, cu * cs - su * step, 0, best);
  } else {
    candidate_sc(s, u, std::sin(u), std::cos(u), 0, best);
  }
  return true;
}

bool WellProfile::minimize(double s, double ul, double uh, Minimum& best) const noexcept {
  if (ul > uh) return true;
  if (beyond_best(s, best)) return true;
  if (merged_) {
    convex_piece(s, -up_, up_, ul, uh, best);
  } else {
    convex_piece(s, -a1_, a1_, ul, uh, best);
    if (s >= 0.0) {
      convex_piece(s, uc_, up_, ul, uh, best);
      convex_piece(s, -up_, -uc_, ul, uh, best);
    } else {
      convex_piece(s, -up_, -uc_, ul, uh, best);
      convex_piece(s, uc_, up_, ul, uh, best);
    }
  }
  // Ends of the interval that fall in a concave zone are the only other candidates there.
  if (in_concave_zone(ul)) point_candidate(s, ul, -1, best);
  if (uh != ul && in_concave_zone(uh)) point_candidate(s, uh, 1, best);
  return true;
}

ChannelWell::ChannelWell(double r, double r_root, double r_tip, double c) noexcept : WellCurve(r, r_root, r_tip, c) {
  // WellProfile's central piece is [-a1, a1] or [-up, up], a1 = min(uq, uc) (r <= r_tip), with
  // uq = acos(-c^2/r^2) / 2 >= pi/4, uc = acos(r_root/r) >= sqrt(2 (1 - r_root/r)) (cos y >= 1 - y^2/2)
  // and up = acos(-x) = pi/2 + asin(x) <= pi/2 (1 + x), x = c^2 / (r r_root) (asin is convex).
  // The margins cover the rounding of acos and of these bounds; near the root radius (where acos
  // is ill-conditioned) and where up nears pi the channel search stays off.
  const double rho = r_root / r, x = c2_ / (r * r_root);
  if (!(r > r_root && r <= r_tip && 1.0 - rho >= 1e-3 && x <= 0.99)) return;
  inner_ = (1.0 - 1e-6) * std::min(0.25 * kPi, std::sqrt(2.0 * (1.0 - rho)));
  outer_ = (1.0 + 1e-6) * 0.5 * kPi * (1.0 + x);
}

bool ChannelWell::minimize(double s, double ul, double uh, Minimum& best) const noexcept {
  // WellProfile::minimize step by step, where its outcome does not depend on the breakpoints.
  if (ul > uh) return true;
  if (beyond_best(s, best)) return true;
  if (!(inner_ > 0.0)) return false;
  if (ul >= outer_ || uh <= -outer_) {  // the window lies past every convex piece, in a concave zone
    point_candidate(s, ul, -1, best);
    if (uh != ul) point_candidate(s, uh, 1, best);
    return true;
  }
  // The root-clamped pieces start at h = r^2 - r_root^2 (pruned at that bound), and the window's far
  // end, in a concave zone, lies c |far - s| or more away: neither can lower best.
  if (!(std::abs(s) < inner_ && r2_ - r_root_ * r_root_ >= best.d2)) return false;
  double lo0, hi0, far;
  bool lo_open, hi_open;
  int end_lo, end_hi;
  if (ul <= -outer_ && uh >= 0.0 && uh < inner_) {  // from the point's height down past the piece
    lo0 = -inner_, hi0 = uh, far = ul, lo_open = true, hi_open = false, end_lo = 0, end_hi = 1;
  } else if (uh >= outer_ && ul <= 0.0 && ul > -inner_) {  // from the point's height up past the piece
    lo0 = ul, hi0 = inner_, far = uh, lo_open = false, hi_open = true, end_lo = -1, end_hi = 0;
  } else {
    return false;
  }
  if (c2_ * (far - s) * (far - s) < best.d2) return false;
  // convex_piece on the central piece: r lies on the face (h = 0 at u = 0), |s| < inner.
  const double gap = s < lo0 ? lo0 - s : (s > hi0 ? s - hi0 : 0.0);
  if (c2_ * gap * gap >= best.d2) return true;
  return newton(s, lo0, hi0, lo_open, hi_open, end_lo, end_hi, linearised_root(s), best);
}

}  // namespace pressdem::helicoid
