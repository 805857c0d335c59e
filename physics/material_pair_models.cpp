/// The built-in laws with material pairs (physics/material_table.hpp), with and without rolling
/// resistance: instantiated in a file of their own, so that the plain laws' file compiles alongside.
#include "physics/contact_law.hpp"
#include "physics/contact_model_loops.hpp"
#include "physics/contact_model_registry.hpp"
#include "physics/hertz_mindlin_law.hpp"
#include "physics/hysteretic_linear_law.hpp"
#include "physics/material_table.hpp"
#include "physics/rolling_resistance.hpp"

namespace pressdem {

namespace {

template <template <class> class Rolling>
std::vector<ContactModel> paired_models() {
  return {contact_model_of<MaterialPairs<Rolling<LinearContactLaw>>>(),
          contact_model_of<MaterialPairs<Rolling<HertzMindlinLaw>>>(),
          contact_model_of<MaterialPairs<Rolling<HystereticLinearLaw>>>()};
}

template <class Law>
using NoRolling = Law;

}  // namespace

const ContactModel* find_material_pairs_model(std::string_view name, RollingResistance rolling) noexcept {
  static const std::vector<ContactModel> plain = paired_models<NoRolling>();
  static const std::vector<ContactModel> constant = paired_models<ConstantTorqueRolling>();
  static const std::vector<ContactModel> epsd = paired_models<EpsdRolling>();
  const std::vector<ContactModel>& models =
      rolling == RollingResistance::none ? plain : rolling == RollingResistance::epsd ? epsd : constant;
  for (const ContactModel& m : models)
    if (m.name == name) return &m;
  return nullptr;
}

}  // namespace pressdem
