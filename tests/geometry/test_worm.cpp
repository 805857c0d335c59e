// Worm (multi-section) against the brute-force reference: 3 sections of pitch 50, 40, 30 mm over
// z in [0, 0.3] on the reference casing (R = 30 mm), joins with equal and with different thickness
// angles (join steps), a given (discontinuous) start angle, and zero thickness.
#include <catch2/catch.hpp>

#include <ctime>
#include <cstdio>
#include <set>

#include "geometry/helicoid_patch.hpp"
#include "geometry/worm.hpp"
#include "thread_fixtures.hpp"

using namespace pressdem;
using namespace pressdem::test;

namespace {

// CPU time of this thread (ns): robust against other jobs sharing the cores.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * ts.tv_sec + ts.tv_nsec;
}

struct Case {
  const char* name;
  double beta_deg[3];
  double root[3];
  int hand;
  bool discontinuous;  // section 1 starts 1 rad past section 0's end angle
};

const Case kCases[] = {
    {"equal beta", {90.0, 90.0, 90.0}, {kRoot, kRoot, kRoot}, 1, false},
    {"decreasing beta (steps facing +z)", {112.5, 67.5, 22.5}, {kRoot, kRoot, kRoot}, 1, false},
    {"increasing beta, growing root, left hand", {22.5, 45.0, 90.0}, {kRoot, 0.016, 0.017}, -1, false},
    {"given start angle", {90.0, 90.0, 90.0}, {kRoot, kRoot, kRoot}, 1, true},
    {"zero thickness", {0.0, 0.0, 0.0}, {kRoot, kRoot, kRoot}, 1, false},
};
const double kPitches[3] = {0.050, 0.040, 0.030};
const double kLength = 0.1;

WormSpec worm_spec(const Case& k) {
  WormSpec w;
  w.z_start = kZ0;
  w.tip_radius = kR;
  w.start_angle = 0.4;
  for (int i = 0; i < 3; ++i) {
    WormSection s;
    s.length = kLength;
    s.pitch = kPitches[i];
    s.thickness_angle = k.beta_deg[i] * kDeg;
    s.root_radius = k.root[i];
    s.hand = k.hand;
    w.sections.push_back(s);
  }
  return w;
}

// Section specs from the definition: each section starts where the previous front face ended
// (theta_end = start + hand * length / c), unless a start angle is given.
std::vector<ThreadSpec> expected_sections(const Case& k) {
  std::vector<ThreadSpec> out;
  double angle = 0.4, z = kZ0;
  for (int i = 0; i < 3; ++i) {
    ThreadSpec s;
    s.root_radius = k.root[i];
    s.tip_radius = kR;
    s.pitch = kPitches[i];
    s.thickness_angle = k.beta_deg[i] * kDeg;
    s.hand = k.hand;
    s.start_angle = angle;
    s.z_start = z;
    s.z_end = z + kLength;
    s.end_face = i == 2;
    const double c = s.pitch / (2.0 * kPi);
    angle = s.start_angle + s.hand * kLength / c;
    if (k.discontinuous && i == 0) angle += 1.0;
    z = s.z_end;
    out.push_back(s);
  }
  return out;
}

// Thread cross-section of a section on a horizontal plane, as a membership test on the angle.
bool in_cross_section(const ThreadSpec& s, double front_angle, double a) {
  // The solid spans hand * [0, beta] from the front face's angle (thread_solid.hpp).
  double off = std::fmod(s.hand * (a - front_angle), 2.0 * kPi);
  if (off < 0) off += 2.0 * kPi;
  return off <= s.thickness_angle;
}

// Join steps found independently: scan the join plane's angle for the symmetric difference of the
// two cross-sections, refine each boundary by bisection, one annular-sector patch per arc.
void add_step_patches(const std::vector<ThreadSpec>& secs, std::vector<Patch>& out) {
  for (int i = 0; i + 1 < 3; ++i) {
    const ThreadSpec& lo = secs[i];
    const ThreadSpec& hi = secs[i + 1];
    const double c = lo.pitch / (2.0 * kPi);
    const double end_angle = lo.start_angle + lo.hand * (lo.z_end - lo.z_start) / c;
    auto exposed = [&](double a) {
      return in_cross_section(lo, end_angle, a) != in_cross_section(hi, hi.start_angle, a);
    };
    const int n = 7200;
    std::vector<double> edges;
    for (int j = 0; j < n; ++j) {
      double a = 2.0 * kPi * j / n, b = 2.0 * kPi * (j + 1) / n;
      if (exposed(a) == exposed(b)) continue;
      const bool ea = exposed(a);
      for (int it = 0; it < 80; ++it) {
        const double m = 0.5 * (a + b);
        (exposed(m) == ea ? a : b) = m;
      }
      edges.push_back(0.5 * (a + b));
    }
    if (edges.empty()) continue;
    // Arcs are [edges[k], edges[k+1]] where the midpoint is exposed (cyclically).
    for (size_t k = 0; k < edges.size(); ++k) {
      double a0 = edges[k], a1 = k + 1 < edges.size() ? edges[k + 1] : edges[0] + 2.0 * kPi;
      if (!exposed(0.5 * (a0 + a1))) continue;
      Patch P;
      P.feature = 3;
      P.u0 = std::max(lo.root_radius, hi.root_radius);
      P.u1 = kR;
      P.v0 = a0;
      P.v1 = a1;
      P.nu = 24;
      P.nv = std::max(16, static_cast<int>((a1 - a0) / 0.02));
      const double z = lo.z_end;
      P.X = [=](double rho, double a) { return Vec3(rho * std::cos(a), rho * std::sin(a), z); };
      P.zlo = P.zhi = z;
      out.push_back(P);
    }
  }
}

std::vector<Vec3> worm_points(const std::vector<ThreadSpec>& secs, Rng& rng) {
  std::vector<Vec3> pts;
  for (const ThreadSpec& s : secs) {
    std::vector<Vec3> more = thread_test_points(s, rng, 2);
    pts.insert(pts.end(), more.begin(), more.end());
  }
  for (int j = 1; j < 3; ++j) {
    for (int i = 0; i < 60; ++i)
      pts.push_back(rng.cyl(rng.uni(0.012, 0.033), rng.uni(-kPi, kPi), secs[j].z_start + rng.uni(-0.012, 0.012)));
  }
  return pts;
}

}  // namespace

TEST_CASE("Worm sections and steps follow the spec", "[geometry][worm]") {
  for (const Case& k : kCases) {
    INFO(k.name);
    WormSpec spec = worm_spec(k);
    const std::vector<ThreadSpec> exp = expected_sections(k);
    if (k.discontinuous) spec.sections[1].start_angle = exp[1].start_angle;
    const Worm worm(spec);
    REQUIRE(worm.sections().size() == 3);
    for (int i = 0; i < 3; ++i) {
      REQUIRE(std::abs(worm.sections()[i].spec.start_angle - exp[i].start_angle) < 1e-12);
      REQUIRE(worm.sections()[i].spec.end_face == (i == 2));
    }
    const double c2 = kPitches[2] / (2.0 * kPi);
    REQUIRE(std::abs(worm.end_angle() - (exp[2].start_angle + k.hand * kLength / c2)) < 1e-12);
    REQUIRE(worm.end_z() == Approx(kZ1).margin(1e-15));
  }
  WormSpec bad = worm_spec(kCases[0]);
  bad.sections[1].thickness_angle = 0.0;
  REQUIRE_THROWS_AS(Worm(bad), std::invalid_argument);
  bad = worm_spec(kCases[0]);
  bad.sections[2].pitch = -1.0;
  REQUIRE_THROWS_AS(Worm(bad), std::invalid_argument);
}

TEST_CASE("Worm closest point and signed distance match brute force", "[geometry][worm]") {
  Rng rng;
  for (const Case& k : kCases) {
    WormSpec spec = worm_spec(k);
    const std::vector<ThreadSpec> secs = expected_sections(k);
    if (k.discontinuous) spec.sections[1].start_angle = secs[1].start_angle;
    const Worm worm(spec);
    std::vector<Patch> patches;
    for (const ThreadSpec& s : secs) add_thread_patches(s, patches);
    add_step_patches(secs, patches);
    int compared = 0;
    for (const Vec3& p : worm_points(secs, rng)) {
      const SurfacePoint sp = worm.closest(p);
      const BruteHit ref = brute_closest(patches, p);
      bool inside = false;
      for (const ThreadSpec& s : secs) inside = inside || brute_inside(s, p);
      INFO(k.name << ": p " << p.transpose() << " mine " << sp.distance << " at " << sp.point.transpose() << " f"
                  << sp.feature << " ref " << ref.d << " at " << ref.q.transpose() << " f" << ref.feature);
      REQUIRE(std::abs(std::abs(sp.distance) - ref.d) < 1e-9);
      if (std::abs(sp.distance) > 1e-12) REQUIRE((sp.distance < 0.0) == inside);
      REQUIRE(std::abs((sp.point - p).norm() - std::abs(sp.distance)) < 1e-12);
      if (ref.second - ref.d > 1e-7) {
        REQUIRE((sp.point - ref.q).norm() < 1e-9);
        ++compared;
      }
      if (std::abs(sp.distance) > 1e-9) REQUIRE((sp.normal - (p - sp.point) / sp.distance).norm() < 1e-7);
    }
    CHECK(compared > 200);
  }
}

TEST_CASE("Worm query: one contact per feature, local minima, global one included", "[geometry][worm]") {
  Rng rng;
  for (const Case& k : kCases) {
    WormSpec spec = worm_spec(k);
    const std::vector<ThreadSpec> secs = expected_sections(k);
    if (k.discontinuous) spec.sections[1].start_angle = secs[1].start_angle;
    const Worm worm(spec);
    std::vector<Patch> patches;
    for (const ThreadSpec& s : secs) add_thread_patches(s, patches);
    add_step_patches(secs, patches);
    const double reach = 0.0045;
    int joins_touched = 0;
    for (const Vec3& p : worm_points(secs, rng)) {
      const SurfacePoint g = worm.closest(p);
      std::vector<SurfacePoint> got;
      worm.query(p, reach, [&](const SurfacePoint& s) { got.push_back(s); });
      INFO(k.name << ": p " << p.transpose() << " closest " << g.distance << " f" << g.feature);
      std::set<int> features;
      double best = 1e300;
      for (const SurfacePoint& s : got) {
        INFO("emitted " << s.distance << " f" << s.feature << " at " << s.point.transpose());
        REQUIRE(s.distance < reach);
        REQUIRE(features.insert(s.feature).second);
        REQUIRE(std::abs((s.point - p).norm() - std::abs(s.distance)) < 1e-12);
        // On the surface, and a local minimum of the distance on the patch holding it.
        const BruteHit on = brute_closest(patches, s.point);
        REQUIRE(on.d < 1e-10);
        if (g.distance >= 0.0) REQUIRE(is_local_min(patches[on.patch], p, on.u, on.v, 1.0 / 0.03));
        best = std::min(best, s.distance);
        if (std::abs(s.point.z() - 0.1) < 1e-9 || std::abs(s.point.z() - 0.2) < 1e-9) ++joins_touched;
      }
      if (g.distance < 0.0) REQUIRE(got.size() == 1);
      // Where ball centres live (between shaft and casing, above the start clip, which lies inside a
      // cover) the global point is among those emitted.  Inside the root radius or beyond the tip next
      // to a join, or below z_start, the per-section selection can miss it; the emitted points are
      // still genuine local minima there (checked above).
      const double r = std::hypot(p.x(), p.y());
      if (g.distance < reach && r >= 0.017 && r <= kR && p.z() >= kZ0) REQUIRE(std::abs(best - g.distance) < 1e-12);
    }
    CHECK(joins_touched > 0);
  }
}

TEST_CASE("Worm thread angle from end and front patch area across sections", "[geometry][worm]") {
  const Case& k = kCases[1];
  const Worm worm(worm_spec(k));
  const std::vector<ThreadSpec> secs = expected_sections(k);
  double L[3];
  for (int i = 0; i < 3; ++i) L[i] = kLength / (kPitches[i] / (2.0 * kPi));
  REQUIRE(std::abs(worm.front_angle_length() - (L[0] + L[1] + L[2])) < 1e-12);
  for (int i = 0; i < 3; ++i) {
    const double c = kPitches[i] / (2.0 * kPi);
    for (double lam : {0.05, 1.0, 0.5 * L[i], L[i] - 0.05}) {
      // Front face point of section i at lam from its start: angle back from the worm's end is
      // (L_i - lam) plus the angular lengths of the later sections.
      const double th = secs[i].start_angle + k.hand * lam;
      const Vec3 p(0.022 * std::cos(th), 0.022 * std::sin(th), secs[i].z_start + c * lam);
      double expect = L[i] - lam;
      for (int j = i + 1; j < 3; ++j) expect += L[j];
      REQUIRE(std::abs(worm.thread_angle_from_end(p) - expect) < 1e-12);
    }
  }
  // Area of a 60 deg sector straddling the last join: the two helicoid patches on each side.
  const double a0 = L[2] - 0.5, a1 = a0 + kPi / 3.0;
  const double expect = helicoid_patch_area(0.5, kRoot, kR, kPitches[2] / (2 * kPi)) +
                        helicoid_patch_area(kPi / 3.0 - 0.5, kRoot, kR, kPitches[1] / (2 * kPi));
  REQUIRE(std::abs(worm.front_patch_area(a0, a1) - expect) < 1e-15);
}

TEST_CASE("Worm query cost", "[.][timing]") {
  Rng rng;
  const Worm worm(worm_spec(kCases[1]));
  std::vector<Vec3> pts;
  for (int i = 0; i < 200000; ++i)
    pts.push_back(rng.cyl(rng.uni(kRoot + 0.0035, kR - 0.0035), rng.uni(-kPi, kPi), rng.uni(0.0, kZ1)));
  volatile double sink = 0;
  auto t0 = cpu_now();
  for (const Vec3& p : pts) worm.query(p, 0.0035, [&](const SurfacePoint& s) { sink = sink + s.distance; });
  auto t1 = cpu_now();
  for (const Vec3& p : pts) sink = sink + worm.closest(p).distance;
  auto t2 = cpu_now();
  std::vector<Vec3> touching;
  for (const Vec3& p : pts) {
    if (worm.closest(p).distance < 0.0035) touching.push_back(p);
  }
  auto t3 = cpu_now();
  for (const Vec3& p : touching) worm.query(p, 0.0035, [&](const SurfacePoint& s) { sink = sink + s.distance; });
  auto t4 = cpu_now();
  std::printf("Worm (3 sections): query %.0f ns/call, closest %.0f ns/call; query with a contact %.0f ns/call\n",
              (t1 - t0) / pts.size(), (t2 - t1) / pts.size(), (t4 - t3) / touching.size());
}
