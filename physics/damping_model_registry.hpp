#pragma once
/// The damping models a scene can name (`damping.model`, physics/damping.hpp), each with the
/// finish kernel instantiated for it. The registered models are listed in
/// physics/damping_model_registry.cpp.
#include <string>
#include <string_view>
#include <vector>

#include "physics/damping.hpp"

namespace pressdem {

/// The registered model of that name, or nullptr.
const DampingModel* find_damping_model(std::string_view name) noexcept;
/// The registered models' names, in registration order (the built-in ones first).
std::vector<std::string> damping_model_names();
/// Adds a model to the registry (tests and extensions; before any scene names it, not while a
/// simulation runs). Throws std::invalid_argument if the name is taken.
void register_damping_model(const DampingModel& model);

}  // namespace pressdem
