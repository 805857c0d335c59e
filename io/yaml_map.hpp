#pragma once
/// Strict reading of YAML maps: every value is type- and range-checked, every unknown key is an
/// error with a "did you mean" suggestion, and every message names file, line, key, value found
/// and what was expected. Every number read is finite: inf, nan, .inf and values beyond a double
/// (1e400) are refused for every key ("expected a finite number").
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/vec3.hpp"

namespace pressdem {

/// An invalid scene; what() is the complete message for the user.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Allowed interval of a number; open ends exclude the bound.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  bool contains(double v) const;
  /// "a number > 0", "a number in [0, 1)", ... as messages quote it.
  std::string describe() const;
  /// The bounds alone: " > 0", " in [0, 1)", or "" for any number.
  std::string bounds() const;
};

/// Largest magnitude of an integer key (exactly representable in a double); also the cap of a run's
/// length in steps, whether given as time.steps or derived from time.duration.
inline constexpr double kMaxInteger = 9e15;

/// Closest candidate by edit distance, or "" when none is near.
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);

class YamlMap {
 public:
  /// node must be a map (or null/absent when optional); prefix is the dotted path of the node.
  YamlMap(const YAML::Node& node, std::string prefix, std::string file);

  bool has(const std::string& key) const;
  double number(const std::string& key, std::optional<double> fallback = std::nullopt, Range range = {});
  long long integer(const std::string& key, std::optional<long long> fallback = std::nullopt, Range range = {});
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::string text(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt);
  Vec3 vec3(const std::string& key, std::optional<Vec3> fallback = std::nullopt);
  std::vector<double> numbers(const std::string& key, std::optional<std::vector<double>> fallback = std::nullopt,
                              Range range = {});
  /// Sub-map (an absent key gives an empty map).
  YamlMap map(const std::string& key);
  /// Raw node of a key (marks it as used).
  YAML::Node node(const std::string& key);
  /// Raw node of a key without marking it (for messages about a key already read).
  YAML::Node node_of(const std::string& key) const;
  /// Throws for the first key that was never read.
  void finish() const;

  const std::string& file() const noexcept { return file_; }
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& found, const std::string& expected) const;
  [[noreturn]] static void fail_at(const std::string& file, const YAML::Node& at, const std::string& key,
                                   const std::string& found, const std::string& expected);

 private:
  YAML::Node value(const std::string& key);
  YAML::Node node_;
  std::string prefix_;
  std::string file_;
  std::set<std::string> used_;
  mutable std::set<std::string> known_;  ///< keys asked about with has(): suggested, not accepted
};

/// Text of a scalar node for messages, or a short description of a non-scalar one.
std::string describe_node(const YAML::Node& n);

}  // namespace pressdem
