#pragma once
/// A minimal XML parser for the tests: checks well-formedness (one root, matching tags, quoted
/// attributes without duplicates, known entities) and returns the element tree. Skips the XML
/// declaration, processing instructions, comments and a DOCTYPE with an internal subset.
#include <cctype>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pressdem::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  ///< character data directly inside, entities decoded
  std::vector<XmlElement> children;

  std::vector<const XmlElement*> all(const std::string& child_name) const {
    std::vector<const XmlElement*> out;
    for (const XmlElement& c : children)
      if (c.name == child_name) out.push_back(&c);
    return out;
  }
  /// The only child of that name (throws unless exactly one).
  const XmlElement& one(const std::string& child_name) const {
    const auto found = all(child_name);
    if (found.size() != 1) throw std::runtime_error("<" + name + "> has " + std::to_string(found.size()) + " <" + child_name + ">");
    return *found.front();
  }
  const std::string& attribute(const std::string& key) const {
    const auto it = attributes.find(key);
    if (it == attributes.end()) throw std::runtime_error("<" + name + "> lacks attribute " + key);
    return it->second;
  }
};

class MiniXml {
 public:
  static XmlElement parse(const std::string& text) {
    MiniXml p(text);
    p.misc();
    if (!p.at("<")) p.fail("no root element");
    XmlElement root = p.element();
    p.misc();
    if (p.pos_ != p.s_.size()) p.fail("content after the root element");
    return root;
  }

 private:
  explicit MiniXml(const std::string& s) : s_(s) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML not well-formed at offset " + std::to_string(pos_) + ": " + what);
  }
  bool at(const char* prefix) const { return s_.compare(pos_, std::char_traits<char>::length(prefix), prefix) == 0; }
  void expect(const char* prefix) {
    if (!at(prefix)) fail(std::string("expected '") + prefix + "'");
    pos_ += std::char_traits<char>::length(prefix);
  }
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void skip_past(const char* end) {
    const std::size_t found = s_.find(end, pos_);
    if (found == std::string::npos) fail(std::string("unterminated, no '") + end + "'");
    pos_ = found + std::char_traits<char>::length(end);
  }
  /// Whitespace, comments, processing instructions and the DOCTYPE outside the root.
  void misc() {
    for (;;) {
      skip_space();
      if (at("<?")) skip_past("?>");
      else if (at("<!--")) skip_past("-->");
      else if (at("<!DOCTYPE")) {
        const std::size_t bracket = s_.find_first_of("[>", pos_);
        if (bracket == std::string::npos) fail("unterminated DOCTYPE");
        pos_ = bracket;
        if (s_[pos_] == '[') skip_past("]");
        skip_space();
        expect(">");
      } else return;
    }
  }
  std::string name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || std::string_view("_:-.").find(s_[pos_]) != std::string_view::npos))
      ++pos_;
    if (pos_ == start || std::isdigit(static_cast<unsigned char>(s_[start])) || s_[start] == '-' || s_[start] == '.')
      fail("bad name");
    return s_.substr(start, pos_ - start);
  }
  std::string decoded(const std::string& raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '<') fail("'<' in character data or attribute value");
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t semi = raw.find(';', i);
      if (semi == std::string::npos) fail("unterminated entity");
      const std::string entity = raw.substr(i + 1, semi - i - 1);
      static const std::map<std::string, char> known = {{"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
      if (const auto it = known.find(entity); it != known.end()) out += it->second;
      else if (entity.size() > 1 && entity[0] == '#' && entity.find_first_not_of("0123456789", 1) == std::string::npos)
        out += static_cast<char>(std::stoi(entity.substr(1)));
      else fail("unknown entity &" + entity + ";");
      i = semi;
    }
    return out;
  }
  XmlElement element() {
    expect("<");
    XmlElement e;
    e.name = name();
    for (;;) {
      const std::size_t before = pos_;
      skip_space();
      if (at("/>")) {
        pos_ += 2;
        return e;
      }
      if (at(">")) {
        ++pos_;
        break;
      }
      if (pos_ == before) fail("expected whitespace before an attribute");
      const std::string key = name();
      skip_space();
      expect("=");
      skip_space();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail("unquoted attribute value");
      const char quote = s_[pos_++];
      const std::size_t end = s_.find(quote, pos_);
      if (end == std::string::npos) fail("unterminated attribute value");
      if (!e.attributes.emplace(key, decoded(s_.substr(pos_, end - pos_))).second) fail("duplicate attribute " + key);
      pos_ = end + 1;
    }
    for (;;) {  // content
      const std::size_t lt = s_.find('<', pos_);
      if (lt == std::string::npos) fail("unterminated element <" + e.name + ">");
      e.text += decoded(s_.substr(pos_, lt - pos_));
      pos_ = lt;
      if (at("</")) {
        pos_ += 2;
        if (name() != e.name) fail("end tag does not match <" + e.name + ">");
        skip_space();
        expect(">");
        return e;
      }
      if (at("<!--")) skip_past("-->");
      else if (at("<?")) skip_past("?>");
      else e.children.push_back(element());
    }
  }

  const std::string& s_;
  std::size_t pos_ = 0;
};

}  // namespace pressdem::test
