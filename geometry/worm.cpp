#include "geometry/worm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "geometry/helicoid_patch.hpp"

namespace pressdem {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap(double a) {
  double o = std::fmod(a, kTwoPi);
  if (o < 0.0) o += kTwoPi;
  return o;
}

/// An arc of the join plane with the face edge at each end.
struct TaggedArc {
  double lo, hi;  ///< angles relative to the minuend arc's start (rad)
  JoinStep::EdgeTag lo_tag, hi_tag;
};

/// Thread cross-section of a section on a join plane: CCW arc [start, start + width].
struct CrossSection {
  double start, width;
  JoinStep::EdgeTag start_tag, end_tag;
};

CrossSection cross_section(const ThreadSolid& s, int index, bool top) {
  // Front edge at the front face's angle on that plane; the solid extends hand * beta from it.
  const double front = top ? s.theta_end : s.spec.start_angle;
  const double beta = s.spec.thickness_angle;
  const int clip = top ? FaceHit::kTopClip : FaceHit::kBottomClip;
  const JoinStep::EdgeTag front_tag{0, index, clip}, back_tag{1, index, clip};
  if (s.spec.hand > 0) return {front, beta, front_tag, back_tag};
  return {front - beta, beta, back_tag, front_tag};
}

/// A \ B as arcs in A's frame, each end tagged with the face edge it lies on.
int arc_difference(const CrossSection& a, const CrossSection& b, TaggedArc* out) {
  int n = 1;
  out[0] = {0.0, a.width, a.start_tag, a.end_tag};
  const double o = wrap(b.start - a.start);
  TaggedArc cut[2];
  int ncut = 0;
  if (o + b.width <= kTwoPi) {
    cut[ncut++] = {o, o + b.width, b.start_tag, b.end_tag};
  } else {
    cut[ncut++] = {o, kTwoPi, b.start_tag, {}};
    cut[ncut++] = {0.0, o + b.width - kTwoPi, {}, b.end_tag};
  }
  for (int c = 0; c < ncut; ++c) {
    TaggedArc next[4];
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const TaggedArc& piece = out[i];
      if (cut[c].hi <= piece.lo || cut[c].lo >= piece.hi) {
        next[m++] = piece;
        continue;
      }
      if (cut[c].lo > piece.lo) next[m++] = {piece.lo, cut[c].lo, piece.lo_tag, cut[c].lo_tag};
      if (cut[c].hi < piece.hi) next[m++] = {cut[c].hi, piece.hi, cut[c].hi_tag, piece.hi_tag};
    }
    n = 0;
    for (int i = 0; i < m; ++i) {
      if (next[i].hi - next[i].lo > 1e-12) out[n++] = next[i];
    }
  }
  return n;
}
}  // namespace

Worm::Worm(const WormSpec& spec) : tip_radius_(spec.tip_radius) {
  if (spec.sections.empty()) throw std::invalid_argument("WormSpec.sections: at least one section is required");
  const bool zero = spec.sections.front().thickness_angle == 0.0;
  double z = spec.z_start;
  double angle = spec.start_angle;
  for (size_t i = 0; i < spec.sections.size(); ++i) {
    const WormSection& w = spec.sections[i];
    const std::string where = "WormSpec.sections[" + std::to_string(i) + "]";
    if (!(std::isfinite(w.length) && w.length > 0.0)) throw std::invalid_argument(where + ".length: must be > 0");
    if ((w.thickness_angle == 0.0) != zero)
      throw std::invalid_argument(where + ".thickness_angle: either all sections are zero-thickness or none");
    ThreadSpec t;
    t.root_radius = w.root_radius;
    t.tip_radius = spec.tip_radius;
    t.pitch = w.pitch;
    t.thickness_angle = w.thickness_angle;
    t.hand = w.hand;
    t.start_angle = w.start_angle.value_or(angle);
    t.z_start = z;
    t.z_end = z + w.length;
    t.end_face = i + 1 == spec.sections.size();
    try {
      sections_.emplace_back(t);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    z = t.z_end;
    angle = sections_.back().theta_end;
  }
  flags_.resize(sections_.size());
  angle_after_.assign(sections_.size(), 0.0);
  for (std::size_t i = sections_.size() - 1; i > 0; --i)
    angle_after_[i - 1] = angle_after_[i] + sections_[i].front_angle_length();
  for (size_t i = 0; i + 1 < sections_.size(); ++i) {
    const ThreadSolid& lower = sections_[i];
    const ThreadSolid& upper = sections_[i + 1];
    const CrossSection below = cross_section(lower, static_cast<int>(i), true);
    const CrossSection above = cross_section(upper, static_cast<int>(i + 1), false);
    for (int facing : {1, -1}) {
      const CrossSection& a = facing > 0 ? below : above;
      const CrossSection& b = facing > 0 ? above : below;
      TaggedArc arcs[4];
      const int n = arc_difference(a, b, arcs);
      for (int k = 0; k < n; ++k) {
        JoinStep s;
        s.z = lower.spec.z_end;
        s.facing = facing;
        s.r_in = std::max(lower.spec.root_radius, upper.spec.root_radius);
        s.r_out = spec.tip_radius;
        s.angle0 = a.start + arcs[k].lo;
        s.width = arcs[k].hi - arcs[k].lo;
        s.edge_lo = arcs[k].lo_tag;
        s.edge_hi = arcs[k].hi_tag;
        for (const JoinStep::EdgeTag& tag : {s.edge_lo, s.edge_hi}) {
          if (tag.kind >= 0)
            flags_[tag.section].step[tag.kind][tag.clip == FaceHit::kTopClip ? 0 : 1] = static_cast<int>(steps_.size());
        }
        steps_.push_back(s);
      }
    }
  }
}

bool Worm::section_near(int i, double z, double margin) const noexcept {
  const ThreadSpec& s = sections_[i].spec;
  return z >= s.z_start - margin && z <= s.z_end + margin;
}

bool Worm::contains(const Vec3& p) const noexcept {
  int known;
  ThreadLocal known_local;
  return contains(p, known, known_local);
}

bool Worm::contains(const Vec3& p, int& known, ThreadLocal& known_local) const noexcept {
  known = -1;
  for (int i = 0; i < static_cast<int>(sections_.size()); ++i) {
    if (!section_near(i, p.z(), 0.0)) continue;
    known = i;
    known_local = sections_[i].local(p);
    if (sections_[i].contains(known_local)) return true;
  }
  return false;
}

SurfacePoint Worm::step_point(const JoinStep& s, const JoinStep::Hit& h, const Vec3& p, bool inside) const noexcept {
  const double sign = inside ? -1.0 : 1.0;
  SurfacePoint sp;
  sp.point = h.q;
  sp.distance = sign * std::sqrt(h.d2);
  sp.feature = 3;
  const Vec3 diff = p - h.q;
  const double len = diff.norm();
  Vec3 n = s.facing * Vec3::UnitZ();
  if (h.on_boundary) {
    if (len > 1e-14 * tip_radius_) n = (sign / len) * diff;
  } else if (sign * diff.dot(n) < 0.0) {
    n = -n;
  }
  sp.normal = n;
  return sp;
}

SurfacePoint Worm::section_point(int i, const FaceHit& h, const ThreadLocal& L, bool inside) const noexcept {
  SurfacePoint sp = sections_[i].to_body(h, L, inside);
  if (sp.feature == 0) sp.turn_angle += angle_after_[i];
  return sp;
}

SurfacePoint Worm::closest(const Vec3& p) const noexcept {
  const bool inside = contains(p);
  // Sections nearest in z first; a section farther in z than the best distance cannot win.
  const int count = static_cast<int>(sections_.size());
  int home = 0;
  while (home + 1 < count && p.z() > sections_[home].spec.z_end) ++home;
  FaceHit best;
  int best_section = -1;
  ThreadLocal best_local;
  auto visit = [&](int i) {
    const ThreadSpec& s = sections_[i].spec;
    const double gap = std::max({0.0, s.z_start - p.z(), p.z() - s.z_end});
    if (gap * gap >= best.d2) return false;
    const ThreadLocal L = sections_[i].local(p);
    const FaceHit h = sections_[i].nearest(L, sections_[i].profile(L), best.d2);
    if (h.d2 < best.d2) {
      best = h;
      best_section = i;
      best_local = L;
    }
    return true;
  };
  visit(home);
  for (int i = home + 1; i < count && visit(i); ++i) {
  }
  for (int i = home - 1; i >= 0 && visit(i); --i) {
  }
  const JoinStep* best_step = nullptr;
  JoinStep::Hit step_hit;
  for (const JoinStep& s : steps_) {
    const double dz = p.z() - s.z;
    if (dz * dz >= std::min(best.d2, step_hit.d2)) continue;
    const JoinStep::Hit h = s.closest(p);
    if (h.d2 < step_hit.d2) {
      step_hit = h;
      best_step = &s;
    }
  }
  if (best_step && step_hit.d2 < best.d2) return step_point(*best_step, step_hit, p, inside);
  return section_point(best_section, best, best_local, inside);
}

int Worm::contacts(const Vec3& p, double reach, SurfacePoint* out) const noexcept {
  // The faces' loop below reuses the canonical coordinates the inside test computed (an arc tangent
  // and a square root per section).
  int known;
  ThreadLocal known_local;
  if (contains(p, known, known_local)) {
    out[0] = closest(p);
    return out[0].distance < reach ? 1 : 0;
  }
  const int count = static_cast<int>(sections_.size());
  if (!(reach > 0.0)) return 0;
  const double limit2 = reach * reach;
  const int last = count - 1;
  FaceHit cand[2];  // per kind: front, back
  int cand_section[2] = {-1, -1};
  ThreadLocal cand_local[2];
  cand[0].d2 = cand[1].d2 = limit2;
  ThreadLocal last_local;
  bool last_visited = false;
  for (int i = 0; i < count; ++i) {
    if (!section_near(i, p.z(), reach)) continue;
    const ThreadSolid& s = sections_[i];
    const ThreadLocal L = i == known ? known_local : s.local(p);
    FaceHit f, b;
    const double limit = std::max(cand[0].d2, cand[1].d2);
    const bool beyond = p.z() > s.spec.z_end || p.z() < s.spec.z_start;
    // Most points that touch a face lie in the channel, where the search without the profile's
    // breakpoints gives the same candidates (ThreadSolid::channel_candidates).
    if (beyond || !s.channel_candidates(L, limit, f, b)) {
      const helicoid::WellProfile wp = s.profile(L);
      s.face_candidates(L, wp, limit, f, b);
      if (beyond) {
        // Beyond the section's join plane a clip edge that borders a step is also seen, around the
        // convex edge between step and face (a continuous edge is the neighbour's face edge too).
        const bool top = p.z() > s.spec.z_end;
        const Flags& fl = flags_[i];
        if (fl.step[0][top ? 0 : 1] >= 0) {
          const FaceHit e = s.clip_edge(L, wp, 0, top, std::min(limit, f.d2));
          if (e.valid()) f = e;
        }
        if (fl.step[1][top ? 0 : 1] >= 0) {
          const FaceHit e = s.clip_edge(L, wp, 1, top, std::min(limit, b.d2));
          if (e.valid()) b = e;
        }
      }
    }
    if (f.valid() && f.d2 < cand[0].d2) {
      cand[0] = f;
      cand_section[0] = i;
      cand_local[0] = L;
    }
    if (b.valid() && b.d2 < cand[1].d2) {
      cand[1] = b;
      cand_section[1] = i;
      cand_local[1] = L;
    }
    if (i == last) {
      last_local = L;
      last_visited = true;
    }
  }
  const bool zero = sections_.front().spec.thickness_angle == 0.0;
  const bool front_end = cand_section[0] == last && cand[0].clip == FaceHit::kEnd;
  const bool back_end = cand_section[1] == last && cand[1].clip == FaceHit::kEnd;
  int n = 0;
  if (zero) {
    for (int k = 0; k < 2; ++k) {
      if (cand_section[k] < 0 || (k == 1 && front_end && back_end)) continue;
      FaceHit h = cand[k];
      if (cand[k].clip == FaceHit::kEnd) h.face = 2;
      out[n++] = section_point(cand_section[k], h, cand_local[k], false);
    }
    return n;
  }
  // Face candidates in the body frame (needed to compare them with step points).
  SurfacePoint face_point[2];
  for (int k = 0; k < 2; ++k) {
    if (cand_section[k] >= 0) face_point[k] = section_point(cand_section[k], cand[k], cand_local[k], false);
  }
  // Join steps: the nearest one whose point is a true local minimum (the edge rule of
  // ThreadSolid::free_candidates: a point on an edge shared by a step and a face counts once, when
  // both report that same point).
  const double same = 1e-12 * tip_radius_;
  const JoinStep* step = nullptr;
  JoinStep::Hit step_hit;
  step_hit.d2 = limit2;
  int merged_kind = -1;
  for (const JoinStep& s : steps_) {
    const double dz = p.z() - s.z;
    if (dz * dz >= step_hit.d2) continue;
    const JoinStep::Hit h = s.closest(p);
    if (h.d2 >= step_hit.d2) continue;
    bool ok;
    int kind = -1;
    if (h.edge == 0) {
      // From the step's free side, or around its root or tip arc edge.
      const double r = std::hypot(p.x(), p.y());
      ok = s.facing * dz >= 0.0 || r < s.r_in || r > s.r_out;
    } else {
      const JoinStep::EdgeTag& tag = h.edge < 0 ? s.edge_lo : s.edge_hi;
      kind = tag.kind;
      ok = kind >= 0 && cand_section[kind] == tag.section && cand[kind].clip == tag.clip &&
           (face_point[kind].point - h.q).norm() <= same;
    }
    if (ok) {
      step_hit = h;
      step = &s;
      merged_kind = kind;
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (cand_section[k] < 0 || k == merged_kind) continue;
    const FaceHit& h = cand[k];
    if (h.clip == FaceHit::kEnd) continue;  // reported with the end face
    if (h.clip == FaceHit::kTopClip || h.clip == FaceHit::kBottomClip) {
      // On an edge bordering a step: a local minimum only where the step does not continue the
      // surface (radially outside the step, e.g. next to a root-radius change).
      const int si = flags_[cand_section[k]].step[k][h.clip == FaceHit::kTopClip ? 0 : 1];
      if (si >= 0) {
        const JoinStep& s = steps_[si];
        const double rho = std::hypot(face_point[k].point.x(), face_point[k].point.y());
        if (rho >= s.r_in - same && rho <= s.r_out + same) continue;
      }
    }
    out[n++] = face_point[k];
  }
  if (last_visited) {
    const FaceHit end = sections_[last].end_hit(last_local);
    const bool ok = (end.end_edge == 0 && sections_[last].end_visible(last_local)) || (end.end_edge == 1 && front_end) ||
                    (end.end_edge == -1 && back_end);
    if (ok && end.d2 < limit2) out[n++] = section_point(last, end, last_local, false);
  }
  if (step) out[n++] = step_point(*step, step_hit, p, false);
  return n;
}

double Worm::front_angle_length() const noexcept {
  double total = 0.0;
  for (const ThreadSolid& s : sections_) total += s.front_angle_length();
  return total;
}

double Worm::thread_angle_from_end(const Vec3& p) const noexcept {
  // The section whose front face turn (at the point's angle) is nearest to the point in z.
  const int count = static_cast<int>(sections_.size());
  double best_gap = 1e300, best_angle = 0.0, after = 0.0;
  for (int i = count - 1; i >= 0; --i) {
    const ThreadSolid& s = sections_[i];
    const ThreadLocal L = s.local(p);
    double w = L.phi + kTwoPi * std::round((L.tau - L.phi) / kTwoPi);
    w = std::clamp(w, s.t_start, 0.0);
    const double gap = std::abs(L.tau - w) * s.c;
    if (gap < best_gap) {
      best_gap = gap;
      best_angle = after - w;
    }
    after += s.front_angle_length();
  }
  return best_angle;
}

double Worm::front_patch_area(double a0, double a1) const noexcept {
  double area = 0.0, offset = 0.0;
  for (int i = static_cast<int>(sections_.size()) - 1; i >= 0; --i) {
    const ThreadSolid& s = sections_[i];
    const double lo = std::max(a0, offset), hi = std::min(a1, offset + s.front_angle_length());
    if (hi > lo) area += helicoid_patch_area(hi - lo, s.spec.root_radius, s.spec.tip_radius, s.c);
    offset += s.front_angle_length();
  }
  return area;
}

}  // namespace pressdem
