#pragma once
/// The message a scene text is refused with, for the scene-reader tests.
#include <string>

#include "io/scene.hpp"
#include "io/yaml_map.hpp"

namespace pressdem::test {

/// What parse_scene(text, "bad.yaml") throws as SceneError, or "(no SceneError thrown)".
inline std::string scene_error_of(const std::string& text) {
  try {
    parse_scene(text, "bad.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no SceneError thrown)";
}

}  // namespace pressdem::test
