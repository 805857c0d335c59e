/// The reference 7 mm ball striking the front face of a still square-thread worm (one section,
/// beta = 90 deg, the reference thread of ARCHITECTURE.md §4): normal restitution of the linear
/// contact law and the contact normal against the analytic helicoid normal.
///
/// Helicoid front face (thread_solid.hpp, ARCHITECTURE.md §7): X(rho, t) = (rho cos t, rho sin t,
/// z0 + h c t), c = pitch / 2 pi. Its normal X_rho x X_t = (h c sin t, -h c cos t, rho) has a positive
/// z component, so it is the normal toward the free side of the FRONT face (which faces +z). It does
/// not depend on the phase z0, so it holds in world coordinates for any worm angle with t the world
/// angle of the point. It has no radial component: a ball moving along the axis stays on its radius.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "ball_scene.hpp"

using namespace pressdem;
using namespace pressdem::test;
using std::numbers::pi;

namespace {

constexpr double kPitch = 0.050;      ///< m
constexpr double kRoot = 0.015;       ///< m
constexpr double kTip = 0.030;        ///< m
constexpr int kHand = -1;             ///< left-handed, as the reference scene
constexpr double kWormAngle = 0.3;    ///< rad: a turned (but still) worm exercises the body/world transform
const double kC = kPitch / (2.0 * pi);

Wall still_worm() {
  WormSpec spec;
  spec.z_start = 0.0;
  spec.tip_radius = kTip;
  WormSection s;
  s.length = 0.300;
  s.pitch = kPitch;
  s.thickness_angle = pi / 2;
  s.root_radius = kRoot;
  s.hand = kHand;
  spec.sections = {s};
  Wall w;
  w.name = "worm";
  w.shape = Worm(spec);
  w.motion.angle = kWormAngle;
  return w;
}

/// Analytic unit normal of the front face at world point q (see the file comment).
Vec3 helicoid_normal(const Vec3& q) {
  const double t = std::atan2(q.y(), q.x());
  const double rho = std::hypot(q.x(), q.y());
  return Vec3(kHand * kC * std::sin(t), -kHand * kC * std::cos(t), rho).normalized();
}

/// Height of the front face at world angle t (rad) on the turn nearest to z_near (m): body angle
/// t - worm angle, z = h c (t_body - start angle) + k pitch (z_start = 0, start angle 0).
double front_z(double t, double z_near) {
  const double z = kHand * kC * (t - kWormAngle);
  return z + kPitch * std::round((z_near - z) / kPitch);
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// Records every wall contact of the run.
struct WallEvents : ContactObserver {
  std::vector<WallContactEvent> events;
  void begin_step(int) override {}
  void on_pair(int, const PairContactEvent&) override {}
  void on_wall(int, const WallContactEvent& e) override { events.push_back(e); }
  void end_step(double) override {}
};

struct Impact {
  Vec3 v_in, v_out;              ///< ball velocity before and after (m/s)
  Vec3 n_peak;                   ///< analytic normal at the contact point of the largest normal force
  double worst_normal_angle = 0; ///< rad, engine normal vs analytic normal over all contact steps
  double worst_point_height = 0; ///< m, |z of the contact point - front face height there|
  double contact_rho = 0;        ///< m, radius of the contact point at the peak
  int other_features = 0;        ///< contact events on any feature but the front face
  std::size_t contact_steps = 0;
  double ledger_residual = 0;    ///< worst |residual| / initial kinetic energy
};

Impact strike(const SimulationConfig& config, const Vec3& x0, const Vec3& v0) {
  ParticleStore p;
  p.add(x0, v0, kRadius, kDensity);
  Simulation sim(config, p, {still_worm()});
  WallEvents obs;
  sim.set_observer(&obs);
  LedgerWatch watch{0.5 * kMass * v0.squaredNorm()};
  auto gap = [](const Simulation& s) { return s.walls()[0].signed_distance(s.particles().position[0]) - kRadius; };
  const Collision c = collide(sim, gap, [&](const Simulation& s) { watch.observe(s); });
  Impact r;
  r.v_in = v0;
  r.v_out = sim.particles().velocity[0];
  r.contact_steps = obs.events.size();
  r.ledger_residual = watch.worst;
  double peak = -1.0;
  for (const WallContactEvent& e : obs.events) {
    if (e.feature != 0) {
      ++r.other_features;
      continue;
    }
    const Vec3 a = helicoid_normal(e.point);
    r.worst_normal_angle = std::max(r.worst_normal_angle, angle_between(e.normal, a));
    r.worst_point_height =
        std::max(r.worst_point_height, std::abs(e.point.z() - front_z(std::atan2(e.point.y(), e.point.x()), e.point.z())));
    if (e.normal_force > peak) {
      peak = e.normal_force;
      r.n_peak = a;
      r.contact_rho = std::hypot(e.point.x(), e.point.y());
    }
  }
  (void)c;
  return r;
}

/// Ball centre above the front face at world angle t and radius rho, `clearance` (m) from the face
/// along the axis direction projected on the normal (the face is locally its tangent plane).
Vec3 above_face(double rho, double t, double z_near, double clearance) {
  const Vec3 q(rho * std::cos(t), rho * std::sin(t), front_z(t, z_near));
  const double nz = helicoid_normal(q).z();
  return q + Vec3(0, 0, (kRadius + clearance) / nz);
}

}  // namespace

TEST_CASE("axial drop on the still helicoid: e = 1 undamped, contact normal = analytic helicoid normal",
          "[physics][press][helicoid]") {
  single_thread();
  // Linear spring, no damping: the normal velocity reverses with restitution 1 (Johnson 1985; the
  // plane case is in test_impact.cpp). The ball falls along -z, oblique to the face (lead angle
  // atan(c / rho) = 24 to 16 deg), so e is taken on the normal component: e = -v_out.n / v_in.n with
  // the analytic normal at the contact point of peak force. Frictionless so that the normal problem
  // is alone; at 0.1 m/s the contact slides 3e-5 m and the normal turns by ~5e-4 rad during it.
  const double v0 = 0.1;
  const SimulationConfig config = base_config(0.0);
  const double t0 = 0.7;  // world angle of the drop (rad)
  for (double rho : {0.018, 0.0225, 0.027}) {
    const Impact r = strike(config, above_face(rho, t0, 0.15, 5e-5), Vec3(0, 0, -v0));
    const double e = -r.v_out.dot(r.n_peak) / r.v_in.dot(r.n_peak);
    INFO(std::setprecision(9) << "rho " << rho << ": restitution " << e << ", speed ratio " << r.v_out.norm() / v0
                              << ", worst normal angle " << r.worst_normal_angle << " rad, contact point off the face by "
                              << r.worst_point_height << " m, contact rho " << r.contact_rho << ", " << r.contact_steps
                              << " contact steps, ledger residual " << r.ledger_residual);
    std::printf("press_helicoid_impact: undamped axial drop at rho %.4f m: e = %.6f (expected 1), worst normal "
                "angle %.3g rad (limit 1e-6)\n",
                rho, e, r.worst_normal_angle);
    REQUIRE(r.contact_steps > 300);  // contact time pi sqrt(m/k) = 6.7e-4 s = 670 steps of 1e-6 s
    CHECK(r.other_features == 0);
    CHECK(std::abs(e - 1.0) < 2e-3);
    // Frictionless and undamped: the speed is kept too (energy conservation).
    CHECK(std::abs(r.v_out.norm() / v0 - 1.0) < 2e-3);
    // The engine's normal is the analytic one at its own contact point, and that point is on the face.
    CHECK(r.worst_normal_angle < 1e-6);
    CHECK(r.worst_point_height < 1e-9);
    // The helicoid normal has no radial component: the contact point is at the ball's radius to
    // O((r c / L)^2 / rho) (the centre is offset along -n by r, sideways by r c / L).
    CHECK(std::abs(r.contact_rho - rho) < 0.01 * rho);
    CHECK(r.ledger_residual < 1e-3);
  }
}

TEST_CASE("impact along the helicoid normal with local damping 0.14: e = sqrt((1-a)/(1+a))",
          "[physics][press][helicoid][damping]") {
  single_thread();
  // Cundall's local damping (PFC manual; ARCHITECTURE.md §4) acts per Cartesian component,
  // -a |F_k| sign(v_k). For a ball moving along the contact normal (velocity and force both parallel to
  // n) every component changes sign with the normal velocity, the damping force is -a Fn sign(v_n) n,
  // and the contact is the 1-D damped spring of test_impact.cpp: stiffness k(1+a) loading, k(1-a)
  // unloading, e = sqrt((1-a)/(1+a)) = 0.8686. (An axial drop is NOT that case: v_z and v_tangential
  // change sign at different times, see the next test.)
  const double a = 0.14, v0 = 0.1;
  SimulationConfig config = base_config(0.1);
  config.damping = DampingModel::local;
  config.local_damping = a;
  const double expected = std::sqrt((1 - a) / (1 + a));
  const double t0 = -1.1;
  for (double rho : {0.018, 0.0225, 0.027}) {
    const Vec3 q(rho * std::cos(t0), rho * std::sin(t0), front_z(t0, 0.12));
    const Vec3 n = helicoid_normal(q);
    const Impact r = strike(config, q + (kRadius + 5e-5) * n, -v0 * n);
    const double e = -r.v_out.dot(n) / r.v_in.dot(n);
    const Vec3 v_tangential = r.v_out - r.v_out.dot(n) * n;
    INFO(std::setprecision(9) << "rho " << rho << ": restitution " << e << " vs " << expected << ", tangential "
                              << v_tangential.norm() << " m/s, worst normal angle " << r.worst_normal_angle
                              << " rad, contact rho " << r.contact_rho);
    std::printf("press_helicoid_impact: local damping 0.14, normal impact at rho %.4f m: e = %.6f (expected %.6f, "
                "relative error %.2e), worst normal angle %.3g rad\n",
                rho, e, expected, e / expected - 1, r.worst_normal_angle);
    CHECK(r.other_features == 0);
    CHECK(e == Approx(expected).epsilon(3e-3));
    // The foot of the normal stays put: the contact is 1-D, nothing tangential (so friction is idle).
    CHECK(v_tangential.norm() < 1e-6 * v0);
    CHECK(r.worst_normal_angle < 1e-6);
    CHECK(angle_between(r.n_peak, n) < 1e-6);
    CHECK(std::abs(r.contact_rho - rho) < 1e-9);
  }
}

TEST_CASE("axial drop with local damping: the per-component law, not the 1-D formula",
          "[physics][press][helicoid][damping]") {
  single_thread();
  // Local damping is not objective: on an axial drop onto the inclined face, sign(v_z) flips before
  // the normal velocity does and the tangential components never flip, so the normal restitution is
  // above sqrt((1-a)/(1+a)) (0.889 instead of 0.869 at rho = 18 mm, lead 24 deg). Reference: the same
  // per-component law -a |F_k| sign(v_k) on a frictionless linear spring against the tangent plane at
  // the contact point, integrated here with a 100 times finer step (semi-implicit Euler, 1e-8 s).
  const double a = 0.14, v0 = 0.1;
  SimulationConfig config = base_config(0.0);
  config.damping = DampingModel::local;
  config.local_damping = a;
  const double t0 = 2.0;
  for (double rho : {0.018, 0.027}) {
    const Vec3 x0 = above_face(rho, t0, 0.2, 5e-5);
    const Impact r = strike(config, x0, Vec3(0, 0, -v0));
    const Vec3 n = r.n_peak;
    const double e = -r.v_out.dot(n) / r.v_in.dot(n);

    // Reference: plane through the peak contact point with normal n.
    Vec3 x = x0, v(0, 0, -v0);
    const Vec3 q = x0 - Vec3(0, 0, (kRadius + 5e-5) / n.z());  // a point of the tangent plane
    const double h = 1e-8;
    bool touched = false;
    for (int k = 0; k < 10000000; ++k) {
      const double overlap = kRadius - (x - q).dot(n);
      if (overlap <= 0.0 && touched) break;
      Vec3 f = Vec3::Zero();
      if (overlap > 0.0) {
        touched = true;
        f = kStiffness * overlap * n;
        for (int d = 0; d < 3; ++d) f[d] -= a * std::abs(f[d]) * ((v[d] > 0) - (v[d] < 0));
      }
      v += h * f / kMass;
      x += h * v;
    }
    const double e_ref = v.dot(n) / (v0 * n.z());  // -v_out.n / v_in.n, v_in.n = -v0 n_z
    std::printf("press_helicoid_impact: local damping 0.14, axial drop at rho %.4f m: e = %.6f, per-component "
                "reference %.6f, 1-D formula %.6f\n",
                rho, e, e_ref, std::sqrt((1 - a) / (1 + a)));
    INFO("rho " << rho << ": e " << e << ", reference " << e_ref);
    CHECK(r.worst_normal_angle < 1e-6);
    CHECK(e == Approx(e_ref).epsilon(3e-3));
    CHECK(e > std::sqrt((1 - a) / (1 + a)) * 1.005);
  }
}
