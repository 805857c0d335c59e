#pragma once
/// contact_model_of<Law>(): the pair and wall loops instantiated for one contact law, for its
/// registration (physics/contact_model_registry.cpp, or a test's register_contact_model()).
#include "physics/contact_model_registry.hpp"
#include "physics/pair_contacts_loop.hpp"
#include "physics/wall_contacts_loop.hpp"

namespace pressdem {

/// Law: the law's type (physics/contact_law.hpp describes what it provides), named Law::kName.
template <class Law>
ContactModel contact_model_of() noexcept {
  static_assert(Law::kExtraHistory >= 0 && Law::kExtraHistory <= kMaxExtraHistory);
  return {Law::kName, &pair_contacts_of_region_as<Law>, &wall_contacts_of_block_as<Law>, Law::kExtraHistory,
          Law::kExtraHistoryOdd, Law::kMaterialPairs};
}

}  // namespace pressdem
