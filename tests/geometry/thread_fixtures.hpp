#pragma once
// Reference geometry of the tests (ARCHITECTURE.md §4): casing radius 30 mm, root 15 mm, pitch 50 mm,
// worm z in [0, 0.3]; and an independent parametric description of a thread section's exposed faces
// written from the ThreadSpec definition (thread_solid.hpp), for the brute-force reference.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "brute_force.hpp"
#include "geometry/thread_solid.hpp"

namespace pressdem::test {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kR = 0.030, kRoot = 0.015, kPitch = 0.050, kZ0 = 0.0, kZ1 = 0.300;

inline ThreadSpec reference_spec(double beta_deg, int hand, double start_angle = 0.3) {
  ThreadSpec s;
  s.root_radius = kRoot;
  s.tip_radius = kR;
  s.pitch = kPitch;
  s.thickness_angle = beta_deg * kDeg;
  s.hand = hand;
  s.start_angle = start_angle;
  s.z_start = kZ0;
  s.z_end = kZ1;
  return s;
}

// Body-frame faces of a section: front z = z_start + c*lam at body angle start + hand*lam, lam in
// [0, L]; back = front - c*beta; end = half-plane at the end angle. Split into half-turn patches.
inline void add_thread_patches(const ThreadSpec& s, std::vector<Patch>& out, int nu = 24, int nv_half_turn = 160) {
  const double c = s.pitch / (2.0 * kPi), beta = s.thickness_angle, h = s.hand, th0 = s.start_angle;
  const double L = (s.z_end - s.z_start) / c;
  auto add_helicoid = [&](int feature, double lam0, double lam1, double dz) {
    const int chunks = static_cast<int>(std::ceil((lam1 - lam0) / kPi - 1e-9));
    for (int k = 0; k < chunks; ++k) {
      Patch P;
      P.feature = feature;
      P.u0 = s.root_radius;
      P.u1 = s.tip_radius;
      P.v0 = lam0 + (lam1 - lam0) * k / chunks;
      P.v1 = lam0 + (lam1 - lam0) * (k + 1) / chunks;
      P.nu = nu;
      P.nv = nv_half_turn;
      P.X = [=](double rho, double lam) {
        const double th = th0 + h * lam;
        return Vec3(rho * std::cos(th), rho * std::sin(th), s.z_start + c * lam - dz);
      };
      P.zlo = s.z_start + c * P.v0 - dz;
      P.zhi = s.z_start + c * P.v1 - dz;
      out.push_back(P);
    }
  };
  add_helicoid(0, 0.0, L, 0.0);
  if (beta > 0.0) {
    add_helicoid(1, beta, s.end_face ? L : L + beta, c * beta);
    if (s.end_face) {
      const double the = th0 + h * L;
      Patch E;
      E.feature = 2;
      E.u0 = s.root_radius;
      E.u1 = s.tip_radius;
      E.v0 = s.z_end - c * beta;
      E.v1 = s.z_end;
      E.nu = 32;
      E.nv = 32;
      E.X = [=](double rho, double z) { return Vec3(rho * std::cos(the), rho * std::sin(the), z); };
      E.zlo = E.v0;
      E.zhi = E.v1;
      out.push_back(E);
    }
  }
}

// Membership in the section's material straight from the definition: at the point's angle, some turn
// (front parameter lam in range) has front height zf with zf - c beta <= z <= zf, within the clips.
inline bool brute_inside(const ThreadSpec& s, const Vec3& p) {
  const double c = s.pitch / (2.0 * kPi), beta = s.thickness_angle;
  if (beta == 0.0) return false;
  const double r = std::hypot(p.x(), p.y());
  if (r < s.root_radius || r > s.tip_radius || p.z() < s.z_start) return false;
  if (!s.end_face && p.z() > s.z_end) return false;
  const double L = (s.z_end - s.z_start) / c;
  const double lam_max = s.end_face ? L : L + beta;
  const double phi = std::atan2(p.y(), p.x());
  for (int k = -200; k <= 200; ++k) {
    const double th = phi + 2.0 * kPi * k;
    const double lam = s.hand * (th - s.start_angle);
    if (lam < 0.0 || lam > lam_max) continue;
    const double zf = s.z_start + c * lam;
    if (p.z() <= zf && p.z() >= zf - c * beta) return true;
  }
  return false;
}

// Uniform random helpers.
struct Rng {
  std::mt19937_64 gen{777};
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  Vec3 cyl(double r, double th, double z) { return {r * std::cos(th), r * std::sin(th), z}; }
  Vec3 unit() {
    for (;;) {
      Vec3 v(uni(-1, 1), uni(-1, 1), uni(-1, 1));
      const double n = v.norm();
      if (n > 0.1 && n <= 1.0) return v / n;
    }
  }
};

// Test points around a section: random, near the end, near tip/root edges, inside, near corners.
inline std::vector<Vec3> thread_test_points(const ThreadSpec& s, Rng& rng, int scale = 1) {
  const double c = s.pitch / (2.0 * kPi), beta = s.thickness_angle, h = s.hand;
  const double L = (s.z_end - s.z_start) / c, the = s.start_angle + h * L;
  std::vector<Vec3> pts;
  for (int i = 0; i < 40 * scale; ++i)
    pts.push_back(rng.cyl(rng.uni(0.0, 0.034), rng.uni(-kPi, kPi), rng.uni(s.z_start - 0.005, s.z_end + 0.01)));
  for (int i = 0; i < 25 * scale; ++i)
    pts.push_back(rng.cyl(rng.uni(0.012, 0.033), the + rng.uni(-0.8, 0.8), s.z_end + rng.uni(-0.02, 0.012)));
  for (int i = 0; i < 25 * scale; ++i) {
    const double lam = rng.uni(0.5, L - 0.2);
    const double rho = rng.uni(0.0, 1.0) < 0.5 ? s.root_radius : s.tip_radius;
    const double dz = rng.uni(0.0, 1.0) < 0.5 ? 0.0 : c * beta;
    const double th = s.start_angle + h * lam;
    pts.push_back(rng.cyl(rho, th, s.z_start + c * lam - dz) + 0.002 * rng.uni(0.0, 1.0) * rng.unit());
  }
  if (beta > 0.0) {
    for (int i = 0; i < 15 * scale; ++i) {
      const double lam = rng.uni(0.3, L);
      const double th = s.start_angle + h * lam;
      pts.push_back(rng.cyl(rng.uni(s.root_radius, s.tip_radius), th, s.z_start + c * lam - rng.uni(0.0, c * beta)));
    }
    for (int i = 0; i < 10 * scale; ++i) {
      const double rho = rng.uni(0.0, 1.0) < 0.5 ? s.root_radius : s.tip_radius;
      const double z = rng.uni(0.0, 1.0) < 0.5 ? s.z_end : s.z_end - c * beta;
      pts.push_back(rng.cyl(rho, the, z) + 0.0015 * rng.uni(0.0, 1.0) * rng.unit());
    }
  }
  return pts;
}

}  // namespace pressdem::test
