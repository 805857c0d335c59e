#pragma once
/// Materials per ball and per wall (docs/scenes.md "Materials"): the contact parameters of every
/// pair of materials, which the loops of a law wrapped in MaterialPairs read lane by lane, and the
/// pair rules that build them from the materials' own values. A scene with one ball material and
/// no wall material has an empty table and runs the plain law's loops.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "physics/contact_law.hpp"
#include "physics/hertz_mindlin_law.hpp"

namespace pressdem {

/// The contact parameters of a scene with several materials. Ball material a is the per-ball
/// field ParticleStore::material (0, the scene's `material`, where the store has none).
struct MaterialTable {
  int ball_materials = 0;               ///< 0: the table is not used (one material, no wall material)
  int walls = 0;                        ///< walls of the scene (the columns of `wall`)
  std::vector<ContactParameters> pair;  ///< ball-ball: [a * ball_materials + b], symmetric
  std::vector<ContactParameters> wall;  ///< ball-wall: [a * walls + w]
  std::vector<HertzMaterial> elastic;   ///< per ball material, hertz_mindlin only: its Rayleigh step

  bool used() const noexcept { return ball_materials > 0; }
  std::uint32_t pair_kind(std::uint32_t a, std::uint32_t b) const noexcept {
    return a * static_cast<std::uint32_t>(ball_materials) + b;
  }
  std::uint32_t wall_kind(std::uint32_t a, int w) const noexcept {
    return a * static_cast<std::uint32_t>(walls) + static_cast<std::uint32_t>(w);
  }
};

/// A law whose loops take each contact's parameters from the MaterialTable (by the materials of
/// its two bodies) instead of the scene's one set: instantiated apart, so that the plain laws'
/// loops stay as they are.
template <class Law>
struct MaterialPairs : Law {
  static constexpr bool kMaterialPairs = true;
};

/// The law of one lane of a batch: `uniform`, the scene's one law, or for a law with material pairs
/// the law of that lane's pair kind, built from table[kind] into `paired` (the caller's storage).
template <class Law>
[[gnu::always_inline]] inline const Law& lane_law(const Law& uniform, [[maybe_unused]] const ContactParameters* table,
                                                  [[maybe_unused]] std::uint32_t kind, [[maybe_unused]] Law& paired) noexcept {
  if constexpr (Law::kMaterialPairs) {
    paired = Law{table[kind]};
    return paired;
  } else {
    return uniform;
  }
}

/// Pair rule of two stiffnesses (N/m): the two springs in series, doubled, 2 ka kb / (ka + kb), so
/// that two balls of one material keep its stiffness; 0 where either is 0.
inline double paired_stiffness(double a, double b) noexcept { return a > 0.0 && b > 0.0 ? 2.0 * a * b / (a + b) : 0.0; }

/// The coefficients every law pairs alike: friction, rolling friction, rolling damping and the
/// plastic overlap limit take the smaller of the two materials' values.
inline void pair_coefficients(const ContactParameters& a, const ContactParameters& b, ContactParameters& p) noexcept {
  p.friction = std::min(a.friction, b.friction);
  p.rolling_friction = std::min(a.rolling_friction, b.rolling_friction);
  p.rolling_damping = std::min(a.rolling_damping, b.rolling_damping);
  p.plastic_overlap_limit = std::min(a.plastic_overlap_limit, b.plastic_overlap_limit);
}

/// The linear and hysteretic laws' parameters of a contact between materials a and b, from each
/// material's own ball-ball parameters: kn, ks and k2 by paired_stiffness(), the coefficients by
/// pair_coefficients(); the dashpot ratio and pulling are the scene's (damping block), as a's.
inline ContactParameters paired_spring_parameters(const ContactParameters& a, const ContactParameters& b) noexcept {
  ContactParameters p = a;
  p.kn = paired_stiffness(a.kn, b.kn);
  p.ks = paired_stiffness(a.ks, b.ks);
  p.unloading_stiffness = paired_stiffness(a.unloading_stiffness, b.unloading_stiffness);
  pair_coefficients(a, b, p);
  return p;
}

/// The hertz_mindlin law's parameters of a contact between materials a and b (elastic constants
/// ea, eb; own ball-ball parameters pa, pb): E* and G* from both (Hertz, Mindlin), the dashpot of
/// the smaller restitution, the coefficients by pair_coefficients(); kn and ks the reference
/// stiffnesses of reference_radius (pair: ball-ball, else ball-wall).
inline ContactParameters paired_hertz_parameters(const HertzMaterial& ea, const ContactParameters& pa,
                                                 const HertzMaterial& eb, const ContactParameters& pb,
                                                 double reference_radius, bool pair) noexcept {
  ContactParameters p = hertz_mindlin_parameters(ea, eb, 0.0, reference_radius, pair);
  pair_coefficients(pa, pb, p);
  return p;
}

/// The envelope of a table's parameters, which the step limits, guards and servo read: the
/// stiffest kn, ks and k2 and the largest damping ratio over `entries`, on a copy of `base`.
inline ContactParameters stiffest_of(const ContactParameters& base, const std::vector<ContactParameters>& entries) noexcept {
  ContactParameters e = base;
  for (const ContactParameters& p : entries) {
    e.kn = std::max(e.kn, p.kn);
    e.ks = std::max(e.ks, p.ks);
    e.unloading_stiffness = std::max(e.unloading_stiffness, p.unloading_stiffness);
    e.viscous_ratio = std::max(e.viscous_ratio, p.viscous_ratio);
  }
  return e;
}

}  // namespace pressdem
