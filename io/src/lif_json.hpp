// Reading a LIF file's JSON with every problem named by its JSON pointer
// (RFC 6901), e.g. `/layouts/0/edges/12/startNodeId: unknown node 'N9'`, and
// turned into file:line diagnostics once the whole file has been checked.
// Internal to the LIF importer (lif_import.cpp).
#pragma once

#include "agvsim/io/input_error.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace agvsim::lif {

using Json = nlohmann::json;

// "/a/b" + "c~d" -> "/a/b/c~0d" (RFC 6901 escapes ~ and /).
std::string pointer_child(const std::string& pointer, std::string_view key);
std::string pointer_child(const std::string& pointer, std::size_t index);

// The 1-based line where the value at each of `pointers` starts in `text`
// (valid JSON). A pointer that names no value (a missing member) gets the
// line of its nearest existing parent. One pass over the text.
std::unordered_map<std::string, std::size_t> pointer_lines(std::string_view text,
                                                           const std::vector<std::string>& pointers);

// Collects problems as (pointer, message) and warnings alike; typed access to
// members reports a missing required member or a wrong type at its pointer.
class JsonChecker {
 public:
  void error(std::string pointer, std::string message);
  void warning(std::string pointer, std::string message);
  bool has_errors() const { return !errors_.empty(); }
  std::size_t error_count() const { return errors_.size(); }

  // The member, or nullptr when absent (reported when required) or not an object.
  const Json* object(const Json& parent, const std::string& pointer, std::string_view key, bool required);
  const Json* array(const Json& parent, const std::string& pointer, std::string_view key, bool required);
  std::optional<std::string> string(const Json& parent, const std::string& pointer, std::string_view key,
                                    bool required);
  // A string that names something (a node, an edge, a layout...): refused
  // at its pointer when it holds a control character (id_text.hpp), as the
  // CSV readers refuse one at its line.
  std::optional<std::string> id(const Json& parent, const std::string& pointer, std::string_view key, bool required);
  // False (reported at `pointer`) when `id` holds a control character.
  bool check_id(std::string_view id, const std::string& pointer);
  // A finite JSON number.
  std::optional<double> number(const Json& parent, const std::string& pointer, std::string_view key, bool required);
  std::optional<bool> boolean(const Json& parent, const std::string& pointer, std::string_view key, bool required);
  // True when `value` is an object; otherwise reports "expected an object".
  bool expect_object(const Json& value, const std::string& pointer);

  // Diagnostics at file:line (line of the pointer in `text`), "pointer: message".
  std::vector<Diagnostic> error_diagnostics(const std::string& file, std::string_view text) const;
  std::vector<Diagnostic> warning_diagnostics(const std::string& file, std::string_view text) const;

 private:
  struct Problem {
    std::string pointer;
    std::string message;
  };
  const Json* member(const Json& parent, const std::string& pointer, std::string_view key, bool required);
  static std::vector<Diagnostic> diagnostics(const std::vector<Problem>& problems, const std::string& file,
                                             std::string_view text);
  std::vector<Problem> errors_;
  std::vector<Problem> warnings_;
};

// The string member `key` of `object`, or "" when it is absent or not a
// string: a look that reports nothing (nlohmann's value() would throw).
std::string peek_string(const Json& object, std::string_view key);

// The JSON value's type as a word for messages ("a string", "a number", ...).
std::string_view type_name(const Json& value);

}  // namespace agvsim::lif
