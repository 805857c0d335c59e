#pragma once
/// The Verlet skin the engine uses when a scene leaves `neighbours.skin` at 0, and the size of the
/// neighbour list a skin implies (ARCHITECTURE.md "Neighbour lists"; `pressdem check` prints both).
#include <algorithm>

namespace pressdem {

/// The rule: a fifth of the smallest ball's diameter (0.4 of its radius); 1 mm without balls. The
/// list is rebuilt when a ball has moved half the skin, so a larger skin rebuilds less often but
/// holds more pairs. Measured (docs/performance.md, "The skin"): 0.4 r is within 3 % of the fastest
/// skin of the consolidated presses (2 mm: as fast as the best, 0.5 r; 7 mm: best 0.6 r) and of the
/// dense bed (best 0.2 r); 0.2 r was 9 % slower on the 2 mm press.
inline double chosen_skin(double configured, double min_radius) {
  if (configured > 0.0) return configured;
  return min_radius > 0.0 ? 0.4 * min_radius : 1e-3;
}

/// Expected neighbour-list entries per ball (pairs closer than r_i + r_j + skin, each pair counted
/// once) for equal balls of radius r at solid fraction phi, the centres spread evenly: the other
/// centres within d = 2 r + skin of one are phi (d / r)^3 - 1, and each pair is one entry of two balls.
inline double expected_list_entries_per_ball(double radius, double skin, double solid_fraction) {
  if (!(radius > 0.0)) return 0.0;
  const double d = (2.0 * radius + skin) / radius;
  return std::max(0.0, 0.5 * (solid_fraction * d * d * d - 1.0));
}

/// The solid fraction of a consolidated random packing of equal spheres (random close packing).
inline constexpr double kPackedSolidFraction = 0.64;

}  // namespace pressdem
