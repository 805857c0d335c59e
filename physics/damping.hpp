#pragma once
/// The damping slot (ARCHITECTURE.md §4): the damping models a scene can name (`damping.model`),
/// each a policy type (physics/no_damping.hpp, physics/local_damping.hpp,
/// physics/viscous_damping.hpp) with the integrator's finish kernel instantiated for it at compile
/// time (finish_block_as<Model>, physics/finish_loop.hpp). The step calls its scene's model's
/// kernel once per block. The registered models are listed in physics/damping_model_registry.cpp.
/// A model's work enters the ledger's damping term (physics/ledger_terms.hpp).
#include <cstddef>
#include <string_view>

namespace pressdem {

struct EngineState;
struct NoDamping;
struct LocalDamping;
struct ViscousDamping;

/// Block `block`'s finish with the damping model Model (physics/finish_loop.hpp).
template <class Model>
void finish_block_as(EngineState& engine, std::size_t block, bool kick);

/// One registered damping model: its name in a scene and its instantiation of the finish.
struct DampingModel {
  std::string_view name;
  void (*finish_block)(EngineState& engine, std::size_t block, bool kick) = nullptr;  ///< finish_block_as<Model>
  bool reads_dashpots = false;  ///< Model::kReadsDashpots: its finish reads the dashpot sums and clears them

  bool operator==(const DampingModel& other) const noexcept { return name == other.name; }

  /// The built-in models: `none`; `local` (Cundall's, F_d = -alpha |F| sign(v) per component, on
  /// forces and torques); `viscous` (the contacts' dashpots, summed per ball by the contact loops).
  static const DampingModel none, local, viscous;
};

inline constexpr DampingModel DampingModel::none{"none", &finish_block_as<NoDamping>, false};
inline constexpr DampingModel DampingModel::local{"local", &finish_block_as<LocalDamping>, false};
inline constexpr DampingModel DampingModel::viscous{"viscous", &finish_block_as<ViscousDamping>, true};

}  // namespace pressdem
