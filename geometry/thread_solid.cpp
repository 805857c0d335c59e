#include "geometry/thread_solid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pressdem {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// Turns per radian: the turn (well) of an angle is taken as a product, not a division, which would
/// cost more than the rest of a well's arithmetic; the two differ only within an ulp of a whole or
/// half turn, where either turn holds the same closest point.
constexpr double kTurnsPerRadian = 1.0 / kTwoPi;

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("ThreadSpec.") + field + ": " + what);
}
}  // namespace

ThreadSolid::ThreadSolid(const ThreadSpec& s) : spec(s) {
  require(std::isfinite(s.root_radius) && s.root_radius > 0.0, "root_radius", "must be > 0");
  require(std::isfinite(s.tip_radius) && s.tip_radius > s.root_radius, "tip_radius", "must be > root_radius");
  require(std::isfinite(s.pitch) && s.pitch > 0.0, "pitch", "must be > 0");
  require(std::isfinite(s.thickness_angle) && s.thickness_angle >= 0.0 && s.thickness_angle < kTwoPi,
          "thickness_angle", "must be in [0, 2 pi)");
  require(s.hand == 1 || s.hand == -1, "hand", "must be +1 or -1");
  require(std::isfinite(s.start_angle), "start_angle", "must be finite");
  require(std::isfinite(s.z_start) && std::isfinite(s.z_end) && s.z_end > s.z_start, "z_end", "must be > z_start");
  c = s.pitch / kTwoPi;
  t_start = -(s.z_end - s.z_start) / c;
  theta_end = s.start_angle + s.hand * (s.z_end - s.z_start) / c;
  cos_end = std::cos(theta_end);
  sin_end = std::sin(theta_end);
}

ThreadLocal ThreadSolid::local(const Vec3& p) const noexcept {
  ThreadLocal L;
  L.x = cos_end * p.x() + sin_end * p.y();
  L.y = spec.hand * (-sin_end * p.x() + cos_end * p.y());
  L.zeta = p.z() - spec.z_end;
  L.r = std::sqrt(L.x * L.x + L.y * L.y);
  if (L.r > 0.0) {
    L.cos_phi = L.x / L.r;
    L.sin_phi = L.y / L.r;
    L.phi = std::atan2(L.y, L.x);
  }
  L.tau = L.zeta / c;
  return L;
}

bool ThreadSolid::in_band(const ThreadLocal& L) const noexcept {
  const double beta = spec.thickness_angle;
  if (beta == 0.0) return false;
  if (L.zeta < c * t_start) return false;
  if (!spec.end_face && L.zeta > 0.0) return false;
  // Smallest front-face parameter at or above the point's height on the point's angle.
  const double w = L.phi + kTwoPi * std::ceil((L.tau - L.phi) * kTurnsPerRadian);
  if (w - L.tau > beta) return false;
  return !spec.end_face || w <= 0.0;
}

bool ThreadSolid::contains(const ThreadLocal& L) const noexcept {
  return L.r >= spec.root_radius && L.r <= spec.tip_radius && in_band(L);
}

helicoid::WellProfile ThreadSolid::profile(const ThreadLocal& L) const noexcept {
  return helicoid::WellProfile(L.r, spec.root_radius, spec.tip_radius, c);
}

template <class Profile>
bool ThreadSolid::face_min_with(const Profile& wp, const ThreadLocal& L, int face, double delta, double lo, double hi,
                                int clip_lo, int clip_hi, double limit2, FaceHit& hit) const noexcept {
  hit = FaceHit{};
  hit.face = face;
  if (!(lo <= hi)) return true;
  const double tf = L.tau + delta;
  const long k0 = std::lround((lo - L.phi) * kTurnsPerRadian), k1 = std::lround((hi - L.phi) * kTurnsPerRadian);
  helicoid::Minimum best;
  best.d2 = limit2;
  double best_w = 0.0;
  bool at_lo = false, at_hi = false, found = false;
  for (long k = k0; k <= k1; ++k) {
    const double w = L.phi + kTwoPi * static_cast<double>(k);
    double ul = lo - w, uh = hi - w;
    const bool ul_is_lo = ul >= -kPi, uh_is_hi = uh <= kPi;
    if (!ul_is_lo) ul = -kPi;
    if (!uh_is_hi) uh = kPi;
    if (ul > uh) continue;
    const double before = best.d2;
    if (!wp.minimize(tf - w, ul, uh, best)) return false;
    if (best.d2 < before) {
      found = true;
      best_w = w;
      at_lo = best.end == -1 && ul_is_lo;
      at_hi = best.end == 1 && uh_is_hi;
    }
  }
  if (!found) return true;
  const double t = best_w + best.u;
  const double ct = L.cos_phi * best.cos_u - L.sin_phi * best.sin_u;
  const double st = L.sin_phi * best.cos_u + L.cos_phi * best.sin_u;
  hit.d2 = best.d2;
  hit.q = Vec3(best.rho * ct, best.rho * st, c * (t - delta));
  const double inv = 1.0 / std::sqrt(c * c + best.rho * best.rho);
  hit.n = Vec3(c * st * inv, -c * ct * inv, best.rho * inv);
  if (face != 0) hit.n = -hit.n;
  hit.clip = at_lo ? clip_lo : (at_hi ? clip_hi : FaceHit::kNone);
  hit.edge = best.rho_clamped || hit.clip != FaceHit::kNone;
  return true;
}

FaceHit ThreadSolid::face_min(const helicoid::WellProfile& wp, const ThreadLocal& L, int face, double delta, double lo,
                              double hi, int clip_lo, int clip_hi, double limit2) const noexcept {
  FaceHit hit;
  face_min_with(wp, L, face, delta, lo, hi, clip_lo, clip_hi, limit2, hit);
  return hit;
}

FaceHit ThreadSolid::face_window(const helicoid::WellProfile& wp, const ThreadLocal& L, int face, double delta,
                                 double a, double b, int clip_a, int clip_b, double limit2) const noexcept {
  // The global minimiser t satisfies |t - tf| <= |w - tf| for every feasible well centre w (the
  // horizontal part of D is smallest at a well centre), so a window of at most one turn suffices.
  const double tf = L.tau + delta;
  const double tc = std::clamp(tf, a, b);
  const double w0 = L.phi + kTwoPi * std::floor((tc - L.phi) * kTurnsPerRadian);
  const double w1 = w0 + kTwoPi;
  double bound = 1e300;
  if (w0 >= a && w0 <= b) bound = std::abs(tf - w0);
  if (w1 >= a && w1 <= b) bound = std::min(bound, std::abs(w1 - tf));
  double lo = a, hi = b;
  if (bound < 1e300) {
    lo = std::max(a, tf - bound);
    hi = std::min(b, tf + bound);
  }
  return face_min(wp, L, face, delta, lo, hi, lo == a ? clip_a : FaceHit::kNone, hi == b ? clip_b : FaceHit::kNone,
                  limit2);
}

FaceHit ThreadSolid::front_global(const ThreadLocal& L, const helicoid::WellProfile& wp,
                                  double limit2) const noexcept {
  return face_window(wp, L, 0, 0.0, t_start, 0.0, FaceHit::kBottomClip, upper_clip(), limit2);
}

FaceHit ThreadSolid::back_global(const ThreadLocal& L, const helicoid::WellProfile& wp,
                                 double limit2) const noexcept {
  return face_window(wp, L, 1, spec.thickness_angle, back_lower(), back_upper(), FaceHit::kBottomClip,
                     upper_clip(), limit2);
}

template <class Profile>
bool ThreadSolid::front_below_with(const ThreadLocal& L, const Profile& wp, double limit2, FaceHit& hit) const noexcept {
  const double w = L.phi + kTwoPi * std::floor((L.tau - L.phi) * kTurnsPerRadian + 1e-12);
  const double lo = std::max(w - kPi, t_start);
  const double hi = std::min(std::min(L.tau, w + kPi), 0.0);
  if (!face_min_with(wp, L, 0, 0.0, lo, hi, lo == t_start ? FaceHit::kBottomClip : FaceHit::kNone,
                     hi == 0.0 ? upper_clip() : FaceHit::kNone, limit2, hit))
    return false;
  if (L.tau >= 0.0 && hi < 0.0) {
    // A point above the end height but short of the face's continuation at its own angle sees the
    // face's end edge, which then lies in the next well where D decreases all the way up to t = 0.
    FaceHit end;
    if (!face_min_with(wp, L, 0, 0.0, 0.0, 0.0, upper_clip(), upper_clip(), std::min(limit2, hit.d2), end)) return false;
    if (end.valid()) hit = end;
  }
  return true;
}

FaceHit ThreadSolid::front_below(const ThreadLocal& L, const helicoid::WellProfile& wp,
                                 double limit2) const noexcept {
  FaceHit hit;
  front_below_with(L, wp, limit2, hit);
  return hit;
}

FaceHit ThreadSolid::front_above(const ThreadLocal& L, const helicoid::WellProfile& wp,
                                 double limit2) const noexcept {
  const double w = L.phi + kTwoPi * std::ceil((L.tau - L.phi) * kTurnsPerRadian - 1e-12);
  const double lo = std::max(std::max(L.tau, w - kPi), t_start);
  const double hi = std::min(w + kPi, 0.0);
  return face_min(wp, L, 0, 0.0, lo, hi, lo == t_start ? FaceHit::kBottomClip : FaceHit::kNone,
                  hi == 0.0 ? upper_clip() : FaceHit::kNone, limit2);
}

template <class Profile>
bool ThreadSolid::back_above_with(const ThreadLocal& L, const Profile& wp, double limit2, FaceHit& hit) const noexcept {
  const double beta = spec.thickness_angle;
  const double tb = L.tau + beta;
  const double w = L.phi + kTwoPi * std::ceil((tb - L.phi) * kTurnsPerRadian - 1e-12);
  const double a = back_lower(), b = back_upper();
  const double lo = std::max(std::max(tb, w - kPi), a);
  const double hi = std::min(w + kPi, b);
  return face_min_with(wp, L, 1, beta, lo, hi, lo == a ? FaceHit::kBottomClip : FaceHit::kNone,
                       hi == b ? upper_clip() : FaceHit::kNone, limit2, hit);
}

FaceHit ThreadSolid::back_above(const ThreadLocal& L, const helicoid::WellProfile& wp,
                                double limit2) const noexcept {
  FaceHit hit;
  back_above_with(L, wp, limit2, hit);
  return hit;
}

FaceHit ThreadSolid::back_below(const ThreadLocal& L, const helicoid::WellProfile& wp,
                                double limit2) const noexcept {
  const double beta = spec.thickness_angle;
  const double tb = L.tau + beta;
  const double w = L.phi + kTwoPi * std::floor((tb - L.phi) * kTurnsPerRadian + 1e-12);
  const double a = back_lower(), b = back_upper();
  const double lo = std::max(w - kPi, a);
  const double hi = std::min(std::min(tb, w + kPi), b);
  FaceHit hit = face_min(wp, L, 1, beta, lo, hi, lo == a ? FaceHit::kBottomClip : FaceHit::kNone,
                         hi == b ? upper_clip() : FaceHit::kNone, limit2);
  if (tb >= b && hi < b) {
    // As in front_below: the face's upper end edge lies in the next well, below the point's height.
    const FaceHit end = face_min(wp, L, 1, beta, b, b, upper_clip(), upper_clip(), std::min(limit2, hit.d2));
    if (end.valid()) hit = end;
  }
  return hit;
}

FaceHit ThreadSolid::clip_edge(const ThreadLocal& L, const helicoid::WellProfile& wp, int face, bool top,
                               double limit2) const noexcept {
  const double delta = face == 0 ? 0.0 : spec.thickness_angle;
  const double t = top ? (face == 0 ? 0.0 : back_upper()) : (face == 0 ? t_start : back_lower());
  const int clip = top ? upper_clip() : FaceHit::kBottomClip;
  // The edge point is a local minimum on the face only if the distance does not fall into the face.
  const double w = L.phi + kTwoPi * std::round((t - L.phi) * kTurnsPerRadian);
  const double slope = wp.slope(t - w, L.tau + delta - w);
  if (top ? slope > 0.0 : slope < 0.0) return FaceHit{};
  return face_min(wp, L, face, delta, t, t, clip, clip, limit2);
}

bool ThreadSolid::channel_candidates(const ThreadLocal& L, double limit2, FaceHit& front, FaceHit& back) const noexcept {
  if (in_band(L)) return false;
  const helicoid::ChannelWell wp(L.r, spec.root_radius, spec.tip_radius, c);
  return front_below_with(L, wp, limit2, front) && back_above_with(L, wp, limit2, back);
}

void ThreadSolid::face_candidates(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2,
                                  FaceHit& front, FaceHit& back) const noexcept {
  if (in_band(L)) {
    front = front_above(L, wp, limit2);
    back = back_below(L, wp, limit2);
  } else {
    front = front_below(L, wp, limit2);
    back = back_above(L, wp, limit2);
  }
}

FaceHit ThreadSolid::end_hit(const ThreadLocal& L) const noexcept {
  FaceHit hit;
  hit.face = 2;
  if (!spec.end_face) return hit;
  const double beta = spec.thickness_angle;
  // Edge tests use the same comparisons as front_below / back_above, so shared edges agree exactly.
  const bool top = L.tau >= 0.0;
  const bool bottom = !top && L.tau + beta <= 0.0;
  const double zq = top ? 0.0 : (bottom ? -c * beta : L.zeta);
  const double rq = std::clamp(L.x, spec.root_radius, spec.tip_radius);
  hit.q = Vec3(rq, 0.0, zq);
  hit.n = Vec3::UnitY();
  hit.end_edge = top ? 1 : (bottom ? -1 : 0);
  hit.edge = top || bottom || rq != L.x;
  const double dx = L.x - rq, dz = L.zeta - zq;
  hit.d2 = dx * dx + L.y * L.y + dz * dz;
  return hit;
}

FaceHit ThreadSolid::nearest(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2) const noexcept {
  FaceHit best = front_global(L, wp, limit2);
  if (spec.thickness_angle == 0.0) {
    if (best.clip == FaceHit::kEnd) {
      best.face = 2;
    } else if ((Vec3(L.x, L.y, L.zeta) - best.q).dot(best.n) < 0.0) {
      best.face = 1;
      best.n = -best.n;
    }
    return best;
  }
  const FaceHit back = back_global(L, wp, std::min(limit2, best.d2));
  if (back.d2 < best.d2) best = back;
  if (spec.end_face) {
    const FaceHit end = end_hit(L);
    if (end.d2 < best.d2 && end.d2 < limit2) best = end;
  }
  return best;
}

int ThreadSolid::free_candidates(const ThreadLocal& L, const helicoid::WellProfile& wp, double limit2,
                                 FaceHit* out) const noexcept {
  FaceHit front, back;
  face_candidates(L, wp, limit2, front, back);
  const bool front_end = front.valid() && front.clip == FaceHit::kEnd;
  const bool back_end = back.valid() && back.clip == FaceHit::kEnd;
  int n = 0;
  if (spec.thickness_angle == 0.0) {
    // One surface, two sides; its end edge is feature 2 and is reported once.
    if (front.valid()) {
      out[n] = front;
      if (front_end) out[n].face = 2;
      ++n;
    }
    if (back.valid() && !(back_end && front_end)) {
      out[n] = back;
      if (back_end) out[n].face = 2;
      ++n;
    }
    return n;
  }
  // A face point on the edge it shares with the end face is a local minimum of the whole surface only
  // when the end face's closest point is the same edge point; it is then reported once, as the end face.
  if (front.valid() && !front_end) out[n++] = front;
  if (back.valid() && !back_end) out[n++] = back;
  if (spec.end_face) {
    const FaceHit end = end_hit(L);
    const bool ok = (end.end_edge == 0 && end_visible(L)) || (end.end_edge == 1 && front_end) ||
                    (end.end_edge == -1 && back_end);
    if (ok && end.d2 < limit2) out[n++] = end;
  }
  return n;
}

SurfacePoint ThreadSolid::to_body(const FaceHit& h, const ThreadLocal& L, bool inside) const noexcept {
  const double sign = inside ? -1.0 : 1.0;
  const double dist = std::sqrt(h.d2);
  // On an edge the contact normal is the direction from the surface point to the query point; on a
  // face it is the analytic face normal, turned toward the query point's side when the point lies
  // behind the face (possible only beyond the z_start clip, which is not an exposed surface).
  Vec3 n = h.n;
  const Vec3 diff = Vec3(L.x, L.y, L.zeta) - h.q;
  if (h.edge) {
    const double len = diff.norm();
    if (len > 1e-14 * spec.tip_radius) n = (sign / len) * diff;
  } else if (sign * diff.dot(n) < 0.0) {
    n = -n;
  }
  const auto rotate = [&](const Vec3& v) {
    const double yr = spec.hand * v.y();
    return Vec3(cos_end * v.x() - sin_end * yr, sin_end * v.x() + cos_end * yr, v.z());
  };
  SurfacePoint sp;
  sp.point = rotate(h.q);
  sp.point.z() += spec.z_end;
  sp.normal = rotate(n);
  sp.distance = sign * dist;
  sp.feature = h.face;
  if (h.face == 0) sp.turn_angle = std::max(0.0, -h.q.z() / c);  // the front face lies at height c t, t <= 0
  return sp;
}

SurfacePoint ThreadSolid::closest(const Vec3& p) const noexcept {
  const ThreadLocal L = local(p);
  const bool inside = contains(L);
  const helicoid::WellProfile wp = profile(L);
  return to_body(nearest(L, wp), L, inside);
}

int ThreadSolid::contacts(const Vec3& p, double reach, SurfacePoint* out) const noexcept {
  const ThreadLocal L = local(p);
  const helicoid::WellProfile wp = profile(L);
  if (contains(L)) {
    out[0] = to_body(nearest(L, wp), L, true);
    return out[0].distance < reach ? 1 : 0;
  }
  if (!(reach > 0.0)) return 0;
  FaceHit hits[3];
  const int n = free_candidates(L, wp, reach * reach, hits);
  for (int i = 0; i < n; ++i) out[i] = to_body(hits[i], L, false);
  return n;
}

double ThreadSolid::thread_angle_from_end(const Vec3& p) const noexcept {
  const ThreadLocal L = local(p);
  const double w = L.phi + kTwoPi * std::round((L.tau - L.phi) * kTurnsPerRadian);
  return std::max(0.0, -w);
}

}  // namespace pressdem
