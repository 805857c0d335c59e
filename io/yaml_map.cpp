#include "io/yaml_map.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <map>
#include <sstream>

namespace pressdem {

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const { return "a number" + bounds(); }

std::string Range::bounds() const {
  std::ostringstream s;
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    s << " in " << (min_open ? "(" : "[") << min << ", " << max << (max_open ? ")" : "]");
  else if (lo)
    s << (min_open ? " > " : " >= ") << min;
  else if (hi)
    s << (max_open ? " < " : " <= ") << max;
  return s.str();
}

std::string closest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_cost = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    std::vector<std::size_t> row(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (word[i - 1] == c[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    if (row[c.size()] < best_cost) {
      best_cost = row[c.size()];
      best = c;
    }
  }
  return best;
}

std::string describe_node(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size()) + " items";
  return "a map";
}

YamlMap::YamlMap(const YAML::Node& node, std::string prefix, std::string file)
    : node_(node), prefix_(std::move(prefix)), file_(std::move(file)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    fail_at(file_, node_, prefix_.empty() ? "(top level)" : prefix_, describe_node(node_), "a map of keys");
  if (!node_.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar())
      fail_at(file_, kv.first, prefix_.empty() ? "(top level)" : prefix_, describe_node(kv.first) + " as a key",
              "key names");
    const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
    if (!fresh)
      fail_at(file_, kv.first, path(kv.first.Scalar()), "a duplicate key",
              "each key once in a map (first at line " + std::to_string(it->second) + ")");
  }
}

void YamlMap::fail_at(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& found,
                      const std::string& expected) {
  std::ostringstream s;
  s << file;
  if (at.IsDefined() && at.Mark().line >= 0) s << ":" << at.Mark().line + 1;
  s << ": " << key << ": found " << found << ", expected " << expected;
  throw SceneError(s.str());
}

void YamlMap::fail(const std::string& key, const std::string& found, const std::string& expected) const {
  YAML::Node at = node_;
  if (node_.IsMap() && node_[key].IsDefined()) at = node_[key];
  fail_at(file_, at, path(key), found, expected);
}

bool YamlMap::has(const std::string& key) const {
  known_.insert(key);
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlMap::value(const std::string& key) {
  used_.insert(key);
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

YAML::Node YamlMap::node(const std::string& key) { return value(key); }

YAML::Node YamlMap::node_of(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

namespace {

/// What a scalar holds: a finite number, no number at all, or a number that is not finite (inf,
/// nan, YAML's .inf and .nan, or a value beyond the range of a double such as 1e400).
enum class Parsed { finite, not_a_number, not_finite };

bool is_yaml_special(const std::string& text) {
  static const char* const words[] = {".inf", "+.inf", "-.inf", ".Inf", "+.Inf", "-.Inf", ".INF", "+.INF",
                                      "-.INF", ".nan", ".NaN", ".NAN"};
  return std::find(std::begin(words), std::end(words), text) != std::end(words);
}

Parsed parse_plain(const std::string& text, double& out) {
  if (is_yaml_special(text)) return Parsed::not_finite;
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return Parsed::not_a_number;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return Parsed::not_a_number;
  if (!std::isfinite(out)) return Parsed::not_finite;  // inf, nan, and overflow (strtod gives HUGE_VAL)
  if (errno == ERANGE) return Parsed::not_a_number;   // underflow below the smallest normal double
  return Parsed::finite;
}

/// A number, or a multiple of pi written as pi, 2*pi, pi/2, 3*pi/4, -pi/2.
Parsed parse_double(const std::string& text, double& out) {
  const Parsed plain = parse_plain(text, out);
  if (plain != Parsed::not_a_number) return plain;
  const std::size_t at = text.find("pi");
  if (at == std::string::npos) return Parsed::not_a_number;
  double factor = 1.0, divisor = 1.0;
  std::string head = text.substr(0, at), tail = text.substr(at + 2);
  if (head == "-") factor = -1.0;
  else if (!head.empty()) {
    if (head.back() != '*') return Parsed::not_a_number;
    const Parsed p = parse_plain(head.substr(0, head.size() - 1), factor);
    if (p != Parsed::finite) return p;
  }
  if (!tail.empty()) {
    if (tail.front() != '/') return Parsed::not_a_number;
    const Parsed p = parse_plain(tail.substr(1), divisor);
    if (p != Parsed::finite) return p;
    if (divisor == 0.0) return Parsed::not_finite;
  }
  out = factor * 3.14159265358979323846 / divisor;
  return std::isfinite(out) ? Parsed::finite : Parsed::not_finite;
}

Parsed parse_node(const YAML::Node& v, double& out) {
  return v.IsScalar() ? parse_double(v.Scalar(), out) : Parsed::not_a_number;
}

}  // namespace

double YamlMap::number(const std::string& key, std::optional<double> fallback, Range range) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    if (fallback) return *fallback;
    fail(key, "nothing (the key is required)", range.describe());
  }
  double out = 0.0;
  const Parsed p = parse_node(v, out);
  if (p == Parsed::not_finite) fail(key, describe_node(v), "a finite number" + range.bounds());
  if (p != Parsed::finite || !range.contains(out)) fail(key, describe_node(v), range.describe());
  return out;
}

long long YamlMap::integer(const std::string& key, std::optional<long long> fallback, Range range) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    if (fallback) return *fallback;
    fail(key, "nothing (the key is required)", "an integer");
  }
  double out = 0.0;
  const Parsed p = parse_node(v, out);
  if (p == Parsed::not_finite) fail(key, describe_node(v), "a finite number: an integer" + range.bounds());
  if (p != Parsed::finite || std::floor(out) != out || std::abs(out) > kMaxInteger)
    fail(key, describe_node(v), "an integer");
  if (!range.contains(out)) fail(key, describe_node(v), "an integer, " + range.describe());
  return static_cast<long long>(out);
}

bool YamlMap::boolean(const std::string& key, std::optional<bool> fallback) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    if (fallback) return *fallback;
    fail(key, "nothing (the key is required)", "true or false");
  }
  if (v.IsScalar()) {
    const std::string& s = v.Scalar();
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
  }
  fail(key, describe_node(v), "true or false");
}

std::string YamlMap::text(const std::string& key, std::optional<std::string> fallback) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    if (fallback) return *fallback;
    fail(key, "nothing (the key is required)", "a text");
  }
  if (!v.IsScalar()) fail(key, describe_node(v), "a text");
  return v.Scalar();
}

std::string YamlMap::choice(const std::string& key, const std::vector<std::string>& allowed,
                            std::optional<std::string> fallback) {
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    if (fallback) return *fallback;
    fail(key, "nothing (the key is required)", "one of " + list);
  }
  if (v.IsScalar() && std::find(allowed.begin(), allowed.end(), v.Scalar()) != allowed.end()) return v.Scalar();
  std::string hint;
  if (v.IsScalar()) {
    const std::string near = closest_name(v.Scalar(), allowed);
    if (!near.empty()) hint = " (did you mean '" + near + "'?)";
  }
  fail(key, describe_node(v), "one of " + list + hint);
}

std::vector<double> YamlMap::numbers(const std::string& key, std::optional<std::vector<double>> fallback,
                                     Range range) {
  const YAML::Node v = value(key);
  if (!v.IsDefined() || v.IsNull()) {
    if (fallback) return *fallback;
    fail(key, "nothing (the key is required)", "a list of numbers");
  }
  if (!v.IsSequence()) fail(key, describe_node(v), "a list of numbers");
  std::vector<double> out;
  for (std::size_t k = 0; k < v.size(); ++k) {
    double x = 0.0;
    const Parsed p = parse_node(v[k], x);
    const std::string where = path(key) + "[" + std::to_string(k) + "]";
    if (p == Parsed::not_finite) fail_at(file_, v[k], where, describe_node(v[k]), "a finite number" + range.bounds());
    if (p != Parsed::finite || !range.contains(x)) fail_at(file_, v[k], where, describe_node(v[k]), range.describe());
    out.push_back(x);
  }
  return out;
}

Vec3 YamlMap::vec3(const std::string& key, std::optional<Vec3> fallback) {
  if (!has(key)) {
    used_.insert(key);
    if (fallback) return *fallback;
    fail(key, "nothing (the key is required)", "a list of 3 numbers [x, y, z]");
  }
  const YAML::Node v = node_[key];
  if (!v.IsSequence() || v.size() != 3) fail(key, describe_node(v), "a list of 3 numbers [x, y, z]");
  const std::vector<double> x = numbers(key);
  return {x[0], x[1], x[2]};
}

YamlMap YamlMap::map(const std::string& key) { return YamlMap(value(key), path(key), file_); }

void YamlMap::finish() const {
  if (!node_.IsMap()) return;
  std::set<std::string> names = used_;
  names.insert(known_.begin(), known_.end());
  std::vector<std::string> known(names.begin(), names.end());
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (used_.count(key)) continue;
    const std::string near = closest_name(key, known);
    std::ostringstream s;
    s << file_ << ":" << kv.first.Mark().line + 1 << ": " << path(key) << ": unknown key";
    if (!near.empty()) s << " (did you mean '" << near << "'?)";
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    s << "; allowed here: " << list;
    throw SceneError(s.str());
  }
}

}  // namespace pressdem
