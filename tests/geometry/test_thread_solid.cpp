// ThreadSolid against the brute-force reference (brute_force.hpp) on the reference geometry
// (ARCHITECTURE.md §4): R = 30 mm, r_root = 15 mm, P = 50 mm, z in [0, 0.3], beta in {0, 22.5, 45, 90, 112.5} deg.
#include <catch2/catch.hpp>

#include <ctime>
#include <cstdio>
#include <set>

#include "geometry/rigid_motion.hpp"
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

const double kBetas[] = {0.0, 22.5, 45.0, 90.0, 112.5};

// Parameters of a surface point q on face `feature` of section s (inverse of add_thread_patches),
// and the face's parameter box; returns false when q is not on that face within 1e-12 m.
bool face_params(const ThreadSpec& s, int feature, const Vec3& q, Patch& face, double& u, double& v) {
  std::vector<Patch> all;
  add_thread_patches(s, all);
  const double c = s.pitch / (2.0 * kPi), beta = s.thickness_angle;
  u = std::hypot(q.x(), q.y());
  if (feature == 2 && beta > 0.0) {
    face = all.back();
    v = q.z();
  } else {
    const double dz = (feature == 1 && beta > 0.0) ? c * beta : 0.0;
    v = (q.z() + dz - s.z_start) / c;
    face = all.front();
    face.feature = feature;
    face.v0 = (feature == 1 && beta > 0.0) ? beta : 0.0;
    face.v1 = (s.z_end - s.z_start) / c;
    if (feature == 2) v = face.v1;  // zero-thickness end edge
    face.X = [=](double rho, double lam) {
      const double th = s.start_angle + s.hand * lam;
      return Vec3(rho * std::cos(th), rho * std::sin(th), s.z_start + c * lam - dz);
    };
  }
  const double tol = 1e-12;
  if (u < face.u0 - tol || u > face.u1 + tol || v < face.v0 - 1e-10 || v > face.v1 + 1e-10) return false;
  return (face.X(std::clamp(u, face.u0, face.u1), std::clamp(v, face.v0, face.v1)) - q).norm() < tol;
}

}  // namespace

TEST_CASE("ThreadSolid closest point and signed distance match brute force", "[geometry][thread]") {
  Rng rng;
  for (double beta : kBetas) {
    for (int hand : {1, -1}) {
      const ThreadSpec spec = reference_spec(beta, hand);
      const ThreadSolid thread(spec);
      std::vector<Patch> patches;
      add_thread_patches(spec, patches);
      int compared_points = 0;
      for (const Vec3& p : thread_test_points(spec, rng, 3)) {
        const SurfacePoint sp = thread.closest(p);
        const BruteHit ref = brute_closest(patches, p);
        INFO("beta " << beta << " hand " << hand << " p " << p.transpose() << " mine " << sp.distance << " at "
                     << sp.point.transpose() << " f" << sp.feature << " ref " << ref.d << " at "
                     << ref.q.transpose() << " f" << ref.feature);
        REQUIRE(std::abs(std::abs(sp.distance) - ref.d) < 1e-9);
        // Sign: negative exactly inside the material (definition-level membership test).
        if (std::abs(sp.distance) > 1e-12) REQUIRE((sp.distance < 0.0) == brute_inside(spec, p));
        REQUIRE(std::abs((sp.point - p).norm() - std::abs(sp.distance)) < 1e-12);
        if (ref.second - ref.d > 1e-7) {
          REQUIRE((sp.point - ref.q).norm() < 1e-9);
          ++compared_points;
        }
        // The normal is the unit direction from the surface to the free side.
        REQUIRE(std::abs(sp.normal.norm() - 1.0) < 1e-12);
        if (std::abs(sp.distance) > 1e-9) {
          const Vec3 dir = (p - sp.point) / sp.distance;
          REQUIRE((sp.normal - dir).norm() < 1e-7);
        }
      }
      INFO("points compared " << compared_points);
      CHECK(compared_points > 80);
    }
  }
}

TEST_CASE("ThreadSolid normal is the analytic helicoid normal and continuous", "[geometry][thread]") {
  Rng rng;
  for (double beta : kBetas) {
    for (int hand : {1, -1}) {
      const ThreadSpec spec = reference_spec(beta, hand);
      const ThreadSolid thread(spec);
      const double c = spec.pitch / (2.0 * kPi);
      int face_contacts = 0;
      for (int i = 0; i < 200; ++i) {
        const Vec3 p = rng.cyl(rng.uni(0.016, 0.029), rng.uni(-kPi, kPi), rng.uni(0.02, 0.27));
        const SurfacePoint sp = thread.closest(p);
        if (sp.feature > 1) continue;
        const double rho = std::hypot(sp.point.x(), sp.point.y());
        if (rho < kRoot + 1e-6 || rho > kR - 1e-6 || sp.point.z() > kZ1 - 0.01 || sp.point.z() < kZ0 + 1e-6) continue;
        ++face_contacts;
        // Analytic normal of the face (rho cos t, rho sin t, z0 + h c t): X_rho x X_t = (h c sin t, -h c cos t, rho).
        const double t = std::atan2(sp.point.y(), sp.point.x());
        const Vec3 a = Vec3(hand * c * std::sin(t), -hand * c * std::cos(t), rho).normalized();
        INFO("p " << p.transpose() << " feature " << sp.feature);
        REQUIRE(sp.normal.cross(a).norm() < 1e-12);
        // Orientation: the front face (and the +z side of a zero-thickness helicoid) faces +z.
        REQUIRE((sp.normal.z() > 0.0) == (sp.feature == 0));
        // Continuity: a move of 1e-7 m changes the normal by O(1e-7 / distance), no jump.
        const Vec3 p2 = p + 1e-7 * rng.unit();
        const SurfacePoint sp2 = thread.closest(p2);
        REQUIRE(sp2.feature == sp.feature);
        REQUIRE((sp2.normal - sp.normal).norm() < 1e-7 / std::max(std::abs(sp.distance), 1e-4) * 20.0);
      }
      CHECK(face_contacts > 50);
    }
  }
}

TEST_CASE("ThreadSolid query emits every local closest point once", "[geometry][thread]") {
  Rng rng;
  for (double beta : kBetas) {
    for (int hand : {1, -1}) {
      const ThreadSpec spec = reference_spec(beta, hand);
      const ThreadSolid thread(spec);
      const double c = spec.pitch / (2.0 * kPi);
      INFO("beta " << beta << " hand " << hand);
      SECTION("a point midway between two turns touches the front face below and the back face above") {
        for (double lam : {7.0, 12.5, 20.0, 28.0}) {
          const double th = spec.start_angle + hand * lam;
          const double gap = 2.0 * kPi * c - c * spec.thickness_angle;  // axial free gap at that angle
          const Vec3 p = rng.cyl(0.0225, th, spec.z_start + c * lam + 0.5 * gap);
          std::vector<SurfacePoint> got;
          thread.query(p, 0.5 * gap + 0.002, [&](const SurfacePoint& s) { got.push_back(s); });
          REQUIRE(got.size() == 2);
          REQUIRE(std::set<int>{got[0].feature, got[1].feature} == std::set<int>{0, 1});
          for (const SurfacePoint& s : got) {
            REQUIRE(s.distance > 0.0);
            REQUIRE(s.distance < 0.5 * gap + 1e-12);  // no farther than the axial half gap
            REQUIRE((s.normal.z() > 0.0) == (s.feature == 0));
          }
        }
      }
      SECTION("emitted points are local minima on their faces, distinct features, and include the global one") {
        std::vector<Vec3> pts = thread_test_points(spec, rng, 3);
        for (int i = 0; i < 100; ++i)
          pts.push_back(rng.cyl(rng.uni(kRoot, kR), rng.uni(-kPi, kPi), rng.uni(0.0, kZ1 + 0.01)));
        const double reach = 0.006;
        for (const Vec3& p : pts) {
          const SurfacePoint g = thread.closest(p);
          std::vector<SurfacePoint> got;
          thread.query(p, reach, [&](const SurfacePoint& s) { got.push_back(s); });
          INFO("p " << p.transpose() << " closest " << g.distance << " f" << g.feature);
          std::set<int> features;
          double best = 1e300;
          for (const SurfacePoint& s : got) {
            INFO("emitted " << s.distance << " f" << s.feature << " at " << s.point.transpose());
            REQUIRE(s.distance < reach);
            REQUIRE(features.insert(s.feature).second);
            REQUIRE(std::abs((s.point - p).norm() - std::abs(s.distance)) < 1e-12);
            Patch face;
            double u = 0, v = 0;
            REQUIRE(face_params(spec, s.feature, s.point, face, u, v));
            REQUIRE(is_local_min(face, p, u, v, (s.feature == 2 && spec.thickness_angle > 0.0) ? 1.0 : 1.0 / 0.03));
            best = std::min(best, s.distance);
          }
          if (g.distance < 0.0) REQUIRE(got.size() == 1);
          // Below z_start (inside the first cover) a face seen through the clip is not a contact.
          if (g.distance < reach && p.z() >= spec.z_start) REQUIRE(std::abs(best - g.distance) < 1e-12);
        }
      }
    }
  }
}

namespace {
bool same_hit(const FaceHit& a, const FaceHit& b) {
  return a.d2 == b.d2 && a.q == b.q && a.n == b.n && a.face == b.face && a.edge == b.edge && a.clip == b.clip &&
         a.end_edge == b.end_edge;
}
}  // namespace

// The channel search (helicoid::ChannelWell) must answer as the general one or not at all: every
// field of both candidates equal, for points all around the thread (inside and beyond the faces'
// radii, past the clips and the end, sections with and without the end face, a fine, the reference
// and a coarse pitch), and where it may search (c^2 <= 0.99 r r_root: not for the coarse pitch, c = 32
// mm) it must answer for the points where balls touch a face in the channel, or it saves nothing.
TEST_CASE("ThreadSolid channel candidates are the general search's bit for bit", "[geometry][thread]") {
  Rng rng;
  for (double pitch : {0.012, kPitch, 0.2}) {
    for (double beta : kBetas) {
      for (int hand : {1, -1}) {
        for (bool end_face : {true, false}) {
          ThreadSpec spec = reference_spec(beta, hand);
          spec.end_face = end_face;
          spec.pitch = pitch;
          const ThreadSolid thread(spec);
          INFO("pitch " << pitch << " beta " << beta << " hand " << hand << " end face " << end_face);
          int compared = 0, channel = 0, channel_taken = 0;
          for (int i = 0; i < 10000; ++i) {
            const double r = rng.uni(0.0, kR + 0.003), angle = rng.uni(-kPi, kPi);
            const Vec3 p = rng.cyl(r, angle, rng.uni(kZ0 - 0.005, kZ1 + 0.005));
            const ThreadLocal L = thread.local(p);
            if (thread.contains(L)) continue;
            for (double reach : {0.001, 0.003, 0.006}) {
              FaceHit front, back, channel_front, channel_back;
              thread.face_candidates(L, thread.profile(L), reach * reach, front, back);
              const bool taken = thread.channel_candidates(L, reach * reach, channel_front, channel_back);
              if (taken) {
                ++compared;
                INFO("p " << p.transpose() << " reach " << reach);
                REQUIRE(same_hit(front, channel_front));
                REQUIRE(same_hit(back, channel_back));
              }
              // A ball of radius `reach` touching a face, at least a radius inside the faces' radii and
              // a pitch from the clips.
              const bool touches = (front.valid() || back.valid()) && L.r > kRoot + reach && L.r < kR - reach &&
                                   p.z() > kZ0 + pitch && p.z() < kZ1 - pitch;
              if (touches && reach == 0.001) {
                ++channel;
                channel_taken += taken;
              }
            }
          }
          REQUIRE(compared > 1000);  // for the coarse pitch only where no face lies within reach
          if (pitch < 0.1) REQUIRE(channel_taken >= 0.95 * channel);
        }
      }
    }
  }
}

TEST_CASE("ThreadSolid thread_angle_from_end on the front face", "[geometry][thread]") {
  for (int hand : {1, -1}) {
    for (double beta : {0.0, 90.0}) {
      const ThreadSpec spec = reference_spec(beta, hand, -1.1);
      const ThreadSolid thread(spec);
      const double c = spec.pitch / (2.0 * kPi);
      const double L = (spec.z_end - spec.z_start) / c;
      REQUIRE(std::abs(thread.front_angle_length() - L) < 1e-12);
      for (double back : {0.0, 0.3, kPi / 3.0 + 1e-3, 2.0, 6.0, 13.7, L - 0.01}) {
        for (double rho : {kRoot, 0.021, kR}) {
          // Front face point at angle `back` behind the end: lam = L - back (definition in thread_solid.hpp).
          const double lam = L - back;
          const double th = spec.start_angle + hand * lam;
          const Vec3 p(rho * std::cos(th), rho * std::sin(th), spec.z_start + c * lam);
          REQUIRE(std::abs(thread.thread_angle_from_end(p) - back) < 1e-12);
        }
      }
    }
  }
}

TEST_CASE("ThreadSolid rejects bad specs", "[geometry][thread]") {
  ThreadSpec s = reference_spec(45.0, 1);
  s.hand = 0;
  REQUIRE_THROWS_AS(ThreadSolid(s), std::invalid_argument);
  s = reference_spec(45.0, 1);
  s.thickness_angle = 2.0 * kPi;
  REQUIRE_THROWS_AS(ThreadSolid(s), std::invalid_argument);
  s = reference_spec(45.0, 1);
  s.tip_radius = s.root_radius;
  REQUIRE_THROWS_AS(ThreadSolid(s), std::invalid_argument);
}

TEST_CASE("ThreadSolid query cost", "[.][timing]") {
  Rng rng;
  for (double beta : {0.0, 90.0}) {
    const ThreadSolid thread(reference_spec(beta, 1));
    std::vector<Vec3> pts;
    for (int i = 0; i < 200000; ++i) {
      // Free points in the annulus between the shaft and the casing, as ball centres would be.
      Vec3 p = rng.cyl(rng.uni(kRoot + 0.0035, kR - 0.0035), rng.uni(-kPi, kPi), rng.uni(0.0, kZ1));
      pts.push_back(p);
    }
    volatile double sink = 0;
    auto t0 = cpu_now();
    for (const Vec3& p : pts) thread.query(p, 0.0035, [&](const SurfacePoint& s) { sink = sink + s.distance; });
    auto t1 = cpu_now();
    for (const Vec3& p : pts) sink = sink + thread.closest(p).distance;
    auto t2 = cpu_now();
    const double nq = (t1 - t0) / pts.size();
    const double nc = (t2 - t1) / pts.size();
    // Worst case: only points with a face within reach (each needs a full Newton solve).
    std::vector<Vec3> touching;
    for (const Vec3& p : pts) {
      if (thread.closest(p).distance < 0.0035) touching.push_back(p);
    }
    auto t3 = cpu_now();
    for (const Vec3& p : touching) thread.query(p, 0.0035, [&](const SurfacePoint& s) { sink = sink + s.distance; });
    auto t4 = cpu_now();
    std::printf("ThreadSolid beta=%g deg: query %.0f ns/call, closest %.0f ns/call; query with a contact %.0f ns/call\n",
                beta, nq, nc, (t4 - t3) / touching.size());
  }
}

TEST_CASE("Conveying direction: hand +1 pushes material toward +z for a negative angular velocity",
          "[geometry][thread]") {
  // Convention stated in thread_solid.hpp; RigidMotion turns the body by `angle` about +z.
  for (int hand : {1, -1}) {
    const ThreadSpec spec = reference_spec(45.0, hand);
    const ThreadSolid thread(spec);
    const double c = spec.pitch / (2.0 * kPi);
    const double lam = 15.0, th = spec.start_angle + hand * lam;
    const Vec3 world = Rng().cyl(0.0225, th, spec.z_start + c * lam + 0.004);  // 4 mm above the front face
    auto front_distance = [&](double angle) {
      RigidMotion m;
      m.angle = angle;
      double d = 1e300;
      thread.query(m.to_body(world), 0.01, [&](const SurfacePoint& s) {
        if (s.feature == 0) d = s.distance;
      });
      return d;
    };
    const double d0 = front_distance(0.0);
    // Tangent-plane estimate: 4 mm axial offset times the cosine of the helix angle atan(c / rho).
    REQUIRE(d0 == Approx(0.004 / std::sqrt(1.0 + c * c / (0.0225 * 0.0225))).epsilon(1e-3));
    // The face approaches a point above it (pushes it toward +z) when the worm turns by -hand * 0.01.
    REQUIRE(front_distance(-hand * 0.01) < d0 - 1e-5);
    REQUIRE(front_distance(hand * 0.01) > d0 + 1e-5);
  }
}
