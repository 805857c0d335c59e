#pragma once
// Brute-force reference for closest-point tests: a wall surface given as parametric patches
// X(u, v) over boxes, sampled on a dense grid, every grid-local minimum near the best one refined by
// a bounded pattern search directly on |p - X(u, v)|^2. It shares no code with the walls under test.
#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "core/vec3.hpp"

namespace pressdem::test {

struct Patch {
  int feature = 0;
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;  // parameter box
  int nu = 16, nv = 16;                   // grid samples along u and v
  std::function<Vec3(double, double)> X;  // surface point
  double zlo = -1e300, zhi = 1e300;       // z range of the patch (for pruning; default: none)
};

struct BruteHit {
  double d = 1e300;    // unsigned distance (m)
  Vec3 q = Vec3::Zero();
  int feature = -1;
  double u = 0, v = 0;
  int patch = -1;         // index of the patch holding q
  double second = 1e300;  // unsigned distance of the best other local minimum (> 1e-6 m away)
};

// Newton polish of a pattern-search result on the stationarity condition (X - p).X_u = (X - p).X_v = 0,
// with central-difference derivatives of X; a parameter sitting on its bound stays there. Steps that
// raise |p - X|^2 beyond rounding are rejected (the value cannot resolve the last digits, the gradient can).
inline void polish(const Patch& P, const Vec3& p, double& u, double& v, double& f) {
  const double lu = std::min(P.u0, P.u1), hu = std::max(P.u0, P.u1);
  const double lv = std::min(P.v0, P.v1), hv = std::max(P.v0, P.v1);
  const double hu_ = 1e-5 * std::max(1e-3, hu - lu), hv_ = 1e-5 * std::max(1e-3, hv - lv);
  for (int it = 0; it < 8; ++it) {
    const double a = std::clamp(u, lu + hu_, hu - hu_), b = std::clamp(v, lv + hv_, hv - hv_);
    // Derivatives along one parameter are taken at the other's actual value (which may sit on a bound).
    const Vec3 X = P.X(u, v);
    const Vec3 Xu = (P.X(a + hu_, v) - P.X(a - hu_, v)) / (2 * hu_);
    const Vec3 Xv = (P.X(u, b + hv_) - P.X(u, b - hv_)) / (2 * hv_);
    const Vec3 Xuu = (P.X(a + hu_, v) - 2 * P.X(a, v) + P.X(a - hu_, v)) / (hu_ * hu_);
    const Vec3 Xvv = (P.X(u, b + hv_) - 2 * P.X(u, b) + P.X(u, b - hv_)) / (hv_ * hv_);
    const Vec3 Xuv = (P.X(a + hu_, b + hv_) - P.X(a + hu_, b - hv_) - P.X(a - hu_, b + hv_) + P.X(a - hu_, b - hv_)) /
                     (4 * hu_ * hv_);
    const Vec3 e = X - p;
    double gu = e.dot(Xu), gv = e.dot(Xv);
    double huu = Xu.dot(Xu) + e.dot(Xuu), hvv = Xv.dot(Xv) + e.dot(Xvv), huv = Xu.dot(Xv) + e.dot(Xuv);
    const bool fix_u = (u <= lu && gu > 0) || (u >= hu && gu < 0);
    const bool fix_v = (v <= lv && gv > 0) || (v >= hv && gv < 0);
    double su = 0, sv = 0;
    if (fix_u && fix_v) return;
    if (fix_u) {
      if (hvv <= 0) return;
      sv = -gv / hvv;
    } else if (fix_v) {
      if (huu <= 0) return;
      su = -gu / huu;
    } else {
      const double det = huu * hvv - huv * huv;
      if (!(det > 0) || huu <= 0) return;
      su = (-gu * hvv + gv * huv) / det;
      sv = (-gv * huu + gu * huv) / det;
    }
    const double un = std::clamp(u + su, lu, hu), vn = std::clamp(v + sv, lv, hv);
    const double fn = (P.X(un, vn) - p).squaredNorm();
    if (!(fn <= f * (1.0 + 1e-13))) return;  // accept steps within rounding of f
    const bool done = un == u && vn == v;
    u = un;
    v = vn;
    f = fn;
    if (done) return;
  }
}

// Pattern search from (u, v) with initial steps (du, dv) on the box of the patch.
inline void refine(const Patch& P, const Vec3& p, double& u, double& v, double& f, double du, double dv) {
  auto eval = [&](double a, double b) { return (P.X(a, b) - p).squaredNorm(); };
  f = eval(u, v);
  const double stop_u = 1e-14 * std::max(1.0, std::abs(P.u1 - P.u0));
  const double stop_v = 1e-14 * std::max(1.0, std::abs(P.v1 - P.v0));
  int guard = 0;
  while ((du > stop_u || dv > stop_v) && guard++ < 20000) {
    bool moved = false;
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        if (i == 0 && j == 0) continue;
        const double a = std::clamp(u + i * du, std::min(P.u0, P.u1), std::max(P.u0, P.u1));
        const double b = std::clamp(v + j * dv, std::min(P.v0, P.v1), std::max(P.v0, P.v1));
        const double g = eval(a, b);
        if (g < f) {
          f = g;
          u = a;
          v = b;
          moved = true;
        }
      }
    }
    if (!moved) {
      du *= 0.5;
      dv *= 0.5;
    }
  }
  polish(P, p, u, v, f);
}

// Closest point of p over all patches. Patches whose z range is farther from p than the best grid
// value so far cannot hold the minimum and are skipped (they are visited nearest first).
inline BruteHit brute_closest(const std::vector<Patch>& patches, const Vec3& p) {
  struct Cand {
    double f, u, v;
    int patch;
  };
  std::vector<Cand> cands;
  double best_grid = 1e300;
  std::vector<double> grid;
  std::vector<std::pair<double, int>> order;
  for (int k = 0; k < static_cast<int>(patches.size()); ++k) {
    const double gap = std::max({0.0, patches[k].zlo - p.z(), p.z() - patches[k].zhi});
    order.push_back({gap, k});
  }
  std::sort(order.begin(), order.end());
  for (const auto& [gap, k] : order) {
    if (best_grid < 1e300 && gap * gap > best_grid) continue;
    const Patch& P = patches[k];
    const int nu = P.nu, nv = P.nv;
    grid.assign(static_cast<size_t>(nu) * nv, 0.0);
    auto at = [&](int i, int j) -> double& { return grid[static_cast<size_t>(i) * nv + j]; };
    for (int i = 0; i < nu; ++i) {
      const double u = P.u0 + (P.u1 - P.u0) * i / (nu - 1);
      for (int j = 0; j < nv; ++j) {
        const double v = P.v0 + (P.v1 - P.v0) * j / (nv - 1);
        at(i, j) = (P.X(u, v) - p).squaredNorm();
      }
    }
    for (int i = 0; i < nu; ++i) {
      for (int j = 0; j < nv; ++j) {
        const double f = at(i, j);
        bool local = true;
        for (int a = -1; a <= 1 && local; ++a) {
          for (int b = -1; b <= 1; ++b) {
            const int ii = i + a, jj = j + b;
            if ((a || b) && ii >= 0 && ii < nu && jj >= 0 && jj < nv && at(ii, jj) < f) {
              local = false;
              break;
            }
          }
        }
        if (!local) continue;
        cands.push_back({f, P.u0 + (P.u1 - P.u0) * i / (nu - 1), P.v0 + (P.v1 - P.v0) * j / (nv - 1), k});
        best_grid = std::min(best_grid, f);
      }
    }
  }
  BruteHit hit;
  std::vector<BruteHit> mins;
  for (const Cand& c : cands) {
    // Grid error bound: a grid point lies within one cell diagonal of the true minimiser.
    const Patch& P = patches[c.patch];
    const double du = (P.u1 - P.u0) / (P.nu - 1), dv = (P.v1 - P.v0) / (P.nv - 1);
    const Vec3 e = P.X(c.u + du, c.v + dv) - P.X(c.u, c.v);
    const double slack = 2.0 * e.norm();
    if (std::sqrt(c.f) > std::sqrt(best_grid) + slack) continue;
    double u = c.u, v = c.v, f = 0;
    refine(P, p, u, v, f, std::abs(du), std::abs(dv));
    BruteHit m;
    m.d = std::sqrt(f);
    m.q = P.X(u, v);
    m.feature = P.feature;
    m.u = u;
    m.v = v;
    m.patch = c.patch;
    mins.push_back(m);
  }
  for (const BruteHit& m : mins) {
    if (m.d < hit.d) hit = m;
  }
  for (const BruteHit& m : mins) {
    if ((m.q - hit.q).norm() > 1e-6) hit.second = std::min(hit.second, m.d);
  }
  return hit;
}

// True when no move of size eps (u) or eps * v_scale (v) in parameter space, clamped to the patch,
// brings the patch closer to p than X(u, v): (u, v) is a local minimiser of the distance on the patch.
inline bool is_local_min(const Patch& face, const Vec3& p, double u, double v, double v_scale) {
  const double f0 = (face.X(u, v) - p).squaredNorm();
  const double lu = std::min(face.u0, face.u1), hu = std::max(face.u0, face.u1);
  const double lv = std::min(face.v0, face.v1), hv = std::max(face.v0, face.v1);
  for (double e : {1e-6, 1e-8}) {
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        const double a = std::clamp(u + i * e, lu, hu);
        const double b = std::clamp(v + j * e * v_scale, lv, hv);
        if ((face.X(a, b) - p).squaredNorm() < f0 - 1e-18) return false;
      }
    }
  }
  return true;
}

}  // namespace pressdem::test
