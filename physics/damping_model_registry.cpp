#include "physics/damping_model_registry.hpp"

#include <stdexcept>

#include "physics/finish_loop.hpp"
#include "physics/local_damping.hpp"
#include "physics/no_damping.hpp"
#include "physics/viscous_damping.hpp"

namespace pressdem {

static_assert(DampingModel::none.name == NoDamping::kName && DampingModel::local.name == LocalDamping::kName &&
              DampingModel::viscous.name == ViscousDamping::kName);

namespace {

/// The registered models: a new model is one line here (and its file; physics/no_damping.hpp says
/// what a model provides).
std::vector<DampingModel>& registry() {
  static std::vector<DampingModel> models = {
      damping_model_of<LocalDamping>(),
      damping_model_of<ViscousDamping>(),
      damping_model_of<NoDamping>(),
  };
  return models;
}

}  // namespace

const DampingModel* find_damping_model(std::string_view name) noexcept {
  for (const DampingModel& m : registry())
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> damping_model_names() {
  std::vector<std::string> names;
  for (const DampingModel& m : registry()) names.emplace_back(m.name);
  return names;
}

void register_damping_model(const DampingModel& model) {
  if (find_damping_model(model.name))
    throw std::invalid_argument("damping model '" + std::string(model.name) + "' is registered already");
  registry().push_back(model);
}

}  // namespace pressdem
