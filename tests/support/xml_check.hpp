// A small strict XML parser for the tests (there is no XML library among the
// dependencies): it refuses what is not well-formed — unbalanced or crossed
// tags, unquoted or repeated attributes, unknown entities, a raw '<' or '&',
// text or a second element outside the root — and gives back the element
// tree, so that tests can count elements and read their text.
// Not supported (refused): DOCTYPE and entity declarations, CDATA.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;  // values with entities replaced
  std::string text;                                // own character data, entities replaced
  std::vector<std::unique_ptr<XmlElement>> children;

  // Every element named `element_name` in this subtree, this one included, in document order.
  std::vector<const XmlElement*> all(std::string_view element_name) const {
    std::vector<const XmlElement*> found;
    collect(element_name, found);
    return found;
  }
  // The text of every <text> element of the subtree (what an SVG shows as words).
  std::vector<std::string> texts() const {
    std::vector<std::string> out;
    for (const auto* e : all("text")) out.push_back(e->text);
    return out;
  }
  std::string attribute(const std::string& key) const {
    const auto it = attributes.find(key);
    return it == attributes.end() ? std::string() : it->second;
  }
  // The first <g id="..."> of the subtree (how the SVG writers name a
  // chart's or figure's parts), or nullptr.
  const XmlElement* find_group(std::string_view id) const {
    for (const auto* g : all("g")) {
      if (g->attribute("id") == id) return g;
    }
    return nullptr;
  }

 private:
  void collect(std::string_view element_name, std::vector<const XmlElement*>& found) const {
    if (name == element_name) found.push_back(this);
    for (const auto& c : children) c->collect(element_name, found);
  }
};

struct XmlResult {
  std::unique_ptr<XmlElement> root;  // null when not well-formed
  std::string problem;               // empty when well-formed
  bool ok() const { return root != nullptr; }
};

namespace xml_detail {

class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  XmlResult parse() {
    XmlResult result;
    try {
      skip_prolog();
      if (at_end() || peek() != '<') fail("expected the root element");
      result.root = element();
      skip_misc();
      if (!at_end()) fail("content after the root element (a second root?)");
    } catch (const Problem& p) {
      result.root.reset();
      result.problem = p.what + " at offset " + std::to_string(i_);
    }
    return result;
  }

 private:
  struct Problem {
    std::string what;
  };
  [[noreturn]] void fail(const std::string& what) { throw Problem{what}; }

  bool at_end() const { return i_ >= s_.size(); }
  char peek() const { return s_[i_]; }
  bool starts(std::string_view prefix) const { return s_.substr(i_, prefix.size()) == prefix; }
  static bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  void skip_space() {
    while (!at_end() && space(peek())) ++i_;
  }
  static bool name_start(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' ||
           static_cast<unsigned char>(c) >= 0x80;
  }
  static bool name_char(char c) { return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }

  std::string name() {
    if (at_end() || !name_start(peek())) fail("expected a name");
    const std::size_t start = i_;
    while (!at_end() && name_char(peek())) ++i_;
    return std::string(s_.substr(start, i_ - start));
  }

  void skip_until(std::string_view end, const std::string& what) {
    const auto at = s_.find(end, i_);
    if (at == std::string_view::npos) fail("unterminated " + what);
    i_ = at + end.size();
  }

  // Comments, processing instructions and white space between elements.
  void skip_misc() {
    for (;;) {
      skip_space();
      if (starts("<!--")) {
        skip_comment();
      } else if (starts("<?")) {
        skip_until("?>", "processing instruction");
      } else {
        return;
      }
    }
  }
  void skip_comment() {
    i_ += 4;
    const auto at = s_.find("--", i_);
    if (at == std::string_view::npos) fail("unterminated comment");
    if (s_.substr(at, 3) != "-->") fail("'--' inside a comment");
    i_ = at + 3;
  }
  void skip_prolog() {
    if (starts("<?xml")) skip_until("?>", "XML declaration");
    skip_misc();
    if (starts("<!")) fail("DOCTYPE and declarations are not supported");
  }

  // An entity reference at i_ ('&' ... ';'), appended to `out` as its character(s).
  void entity(std::string& out) {
    const auto end = s_.find(';', i_);
    if (end == std::string_view::npos || end - i_ > 10) fail("'&' that starts no entity");
    const std::string_view ref = s_.substr(i_ + 1, end - i_ - 1);
    static const std::map<std::string_view, char> named = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    if (const auto it = named.find(ref); it != named.end()) {
      out += it->second;
    } else if (ref.size() > 1 && ref[0] == '#') {
      const bool hex = ref[1] == 'x';
      const std::string_view digits = ref.substr(hex ? 2 : 1);
      if (digits.empty()) fail("empty character reference");
      for (const char c : digits) {
        const bool ok = (c >= '0' && c <= '9') || (hex && ((c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F')));
        if (!ok) fail("bad character reference &" + std::string(ref) + ";");
      }
      out += '?';  // the tests never look at referenced characters
    } else {
      fail("unknown entity &" + std::string(ref) + ";");
    }
    i_ = end + 1;
  }

  std::string attribute_value() {
    if (at_end() || (peek() != '"' && peek() != '\'')) fail("attribute value without quotes");
    const char quote = peek();
    ++i_;
    std::string value;
    while (!at_end() && peek() != quote) {
      if (peek() == '<') fail("'<' inside an attribute value");
      if (peek() == '&') {
        entity(value);
      } else {
        value += peek();
        ++i_;
      }
    }
    if (at_end()) fail("unterminated attribute value");
    ++i_;
    return value;
  }

  std::unique_ptr<XmlElement> element() {
    ++i_;  // '<'
    auto e = std::make_unique<XmlElement>();
    e->name = name();
    for (;;) {
      const bool spaced = !at_end() && space(peek());
      skip_space();
      if (at_end()) fail("unterminated start tag <" + e->name);
      if (starts("/>")) {
        i_ += 2;
        return e;
      }
      if (peek() == '>') {
        ++i_;
        break;
      }
      if (!spaced) fail("attributes of <" + e->name + "> need white space between them");
      const std::string key = name();
      skip_space();
      if (at_end() || peek() != '=') fail("attribute " + key + " without '='");
      ++i_;
      skip_space();
      if (!e->attributes.emplace(key, attribute_value()).second) fail("attribute " + key + " given twice");
    }
    for (;;) {
      if (at_end()) fail("<" + e->name + "> is never closed");
      if (starts("</")) {
        i_ += 2;
        const std::string closing = name();
        skip_space();
        if (closing != e->name) fail("</" + closing + "> closes <" + e->name + ">");
        if (at_end() || peek() != '>') fail("unterminated end tag");
        ++i_;
        return e;
      }
      if (starts("<!--")) {
        skip_comment();
      } else if (starts("<?")) {
        skip_until("?>", "processing instruction");
      } else if (starts("<!")) {
        fail("CDATA and declarations are not supported");
      } else if (peek() == '<') {
        e->children.push_back(element());
      } else if (peek() == '&') {
        entity(e->text);
      } else {
        e->text += peek();
        ++i_;
      }
    }
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

}  // namespace xml_detail

inline XmlResult parse_xml(std::string_view text) { return xml_detail::Parser(text).parse(); }

// The <g id="..."> that a test expects; fails the test (and returns an empty
// element) when there is none.
inline const XmlElement& group(const XmlElement& root, std::string_view id) {
  if (const XmlElement* g = root.find_group(id)) return *g;
  ADD_FAILURE() << "no group " << id;
  static const XmlElement none;
  return none;
}

}  // namespace agvsim::test
