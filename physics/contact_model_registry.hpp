#pragma once
/// The contact law slot (ARCHITECTURE.md §4): the laws a scene can name (`material.contact_law`),
/// each with the pair and wall loops instantiated for it at compile time. The step calls the loops
/// of its scene's law through ContactModel once per pair region and per block, outside the
/// per-contact loops. The registered laws are listed in physics/contact_model_registry.cpp.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "physics/rolling_resistance.hpp"

namespace pressdem {

struct EngineState;

/// One registered law: its name in a scene and its instantiations of the loops
/// (contact_model_of<Law>() in physics/contact_model_loops.hpp).
struct ContactModel {
  std::string_view name;
  void (*pair_region)(EngineState& engine, std::size_t region) = nullptr;  ///< pair_contacts_of_region_as<Law>
  void (*wall_block)(EngineState& engine, std::size_t block) = nullptr;    ///< wall_contacts_of_block_as<Law>
  int extra_history = 0;           ///< Law::kExtraHistory: doubles of history per contact beyond the shear
  unsigned extra_history_odd = 0;  ///< Law::kExtraHistoryOdd, a bit per component
  bool material_pairs = false;     ///< Law::kMaterialPairs: the loops read the scene's MaterialTable
};

/// The default law, `linear` (LinearContactLaw).
const ContactModel& linear_contact_model() noexcept;
/// The registered law of that name, or nullptr.
const ContactModel* find_contact_model(std::string_view name) noexcept;
/// A built-in law of that name with the rolling resistance `rolling` (physics/rolling_resistance.hpp;
/// none: find_contact_model(name)), or nullptr. The model keeps the law's name.
const ContactModel* find_contact_model(std::string_view name, RollingResistance rolling) noexcept;
/// A built-in law of that name with the rolling resistance `rolling` whose loops read each
/// contact's parameters from the scene's MaterialTable (MaterialPairs, physics/material_table.hpp;
/// a scene with several materials), or nullptr. The model keeps the law's name.
const ContactModel* find_material_pairs_model(std::string_view name, RollingResistance rolling) noexcept;
/// The registered laws' names, in registration order (the built-in ones first).
std::vector<std::string> contact_model_names();
/// Adds a law to the registry (tests and extensions; before any scene names it, not while a
/// simulation runs). Throws std::invalid_argument if the name is taken.
void register_contact_model(const ContactModel& model);

}  // namespace pressdem
