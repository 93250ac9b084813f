// JSON pointers for LIF diagnostics, and the lines they point at.
#include "lif_json.hpp"

#include "id_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace agvsim::lif {

std::string pointer_child(const std::string& pointer, std::string_view key) {
  std::string child = pointer + '/';
  for (const char c : key) {
    if (c == '~') {
      child += "~0";
    } else if (c == '/') {
      child += "~1";
    } else {
      child += c;
    }
  }
  return child;
}

std::string pointer_child(const std::string& pointer, std::size_t index) {
  return fmt::format("{}/{}", pointer, index);
}

namespace {

// Walks valid JSON text without building values, calling `visit(pointer,
// line)` at the start of every value. Iterative (an explicit stack), so deep
// nesting cannot overflow the call stack.
template <typename Visit>
void scan_values(std::string_view text, Visit&& visit) {
  struct Container {
    bool is_array = false;
    std::size_t index = 0;
    std::size_t pointer_size = 0;  // the container's own pointer
  };
  enum class Expect { value, key_or_end, value_or_end, after_value };
  std::vector<Container> stack;
  std::string pointer;
  std::size_t line = 1;
  std::size_t i = 0;
  const auto skip_space = [&] {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r')) {
      if (text[i] == '\n') ++line;
      ++i;
    }
  };
  // A string starting at text[i] == '"'; returns its text with \" and \\ undone
  // (enough for member names, which LIF keeps plain).
  const auto read_string = [&] {
    std::string value;
    ++i;
    while (i < text.size() && text[i] != '"') {
      if (text[i] == '\\' && i + 1 < text.size()) ++i;
      value += text[i++];
    }
    ++i;
    return value;
  };
  Expect expect = Expect::value;
  while (i <= text.size()) {
    skip_space();
    if (expect == Expect::value) {
      if (i >= text.size()) return;
      visit(pointer, line);
      const char c = text[i];
      if (c == '{' || c == '[') {
        stack.push_back({c == '[', 0, pointer.size()});
        ++i;
        expect = c == '[' ? Expect::value_or_end : Expect::key_or_end;
      } else if (c == '"') {
        read_string();
        expect = Expect::after_value;
      } else {
        while (i < text.size() && text[i] != ',' && text[i] != ']' && text[i] != '}' && text[i] != ' ' &&
               text[i] != '\n' && text[i] != '\r' && text[i] != '\t') {
          ++i;
        }
        expect = Expect::after_value;
      }
    } else if (expect == Expect::key_or_end || expect == Expect::value_or_end) {
      if (i >= text.size()) return;
      if (text[i] == '}' || text[i] == ']') {
        ++i;
        pointer.resize(stack.back().pointer_size);
        stack.pop_back();
        expect = Expect::after_value;
      } else if (expect == Expect::key_or_end) {
        const std::string key = read_string();
        skip_space();
        ++i;  // ':'
        pointer = pointer_child(pointer, key);
        expect = Expect::value;
      } else {
        pointer = pointer_child(pointer, std::size_t{0});
        expect = Expect::value;
      }
    } else {  // after_value
      if (stack.empty() || i >= text.size()) return;
      Container& top = stack.back();
      pointer.resize(top.pointer_size);
      if (text[i] == ',') {
        ++i;
        if (top.is_array) {
          pointer = pointer_child(pointer, ++top.index);
          expect = Expect::value;
        } else {
          expect = Expect::key_or_end;
        }
      } else {  // '}' or ']'
        ++i;
        stack.pop_back();
        expect = Expect::after_value;
      }
    }
  }
}

}  // namespace

std::unordered_map<std::string, std::size_t> pointer_lines(std::string_view text,
                                                           const std::vector<std::string>& pointers) {
  // Every pointer and its parents, so a missing member falls back to its object.
  std::unordered_set<std::string> wanted;
  for (const auto& p : pointers) {
    std::string prefix = p;
    while (wanted.insert(prefix).second && !prefix.empty()) {
      prefix.resize(prefix.rfind('/') == std::string::npos ? 0 : prefix.rfind('/'));
    }
  }
  std::unordered_map<std::string, std::size_t> found;
  scan_values(text, [&](const std::string& pointer, std::size_t line) {
    if (wanted.contains(pointer)) found.emplace(pointer, line);
  });
  std::unordered_map<std::string, std::size_t> lines;
  for (const auto& p : pointers) {
    std::string prefix = p;
    for (;;) {
      if (const auto it = found.find(prefix); it != found.end()) {
        lines[p] = it->second;
        break;
      }
      if (prefix.empty()) break;
      prefix.resize(prefix.rfind('/') == std::string::npos ? 0 : prefix.rfind('/'));
    }
  }
  return lines;
}

std::string peek_string(const Json& object, std::string_view key) {
  if (!object.is_object()) return {};
  const auto it = object.find(key);
  return it != object.end() && it->is_string() ? it->get<std::string>() : std::string{};
}

std::string_view type_name(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number";
    default: return "not a JSON value";
  }
}

void JsonChecker::error(std::string pointer, std::string message) {
  errors_.push_back({std::move(pointer), std::move(message)});
}

void JsonChecker::warning(std::string pointer, std::string message) {
  warnings_.push_back({std::move(pointer), std::move(message)});
}

bool JsonChecker::expect_object(const Json& value, const std::string& pointer) {
  if (value.is_object()) return true;
  error(pointer, fmt::format("expected an object, got {}", type_name(value)));
  return false;
}

const Json* JsonChecker::member(const Json& parent, const std::string& pointer, std::string_view key, bool required) {
  if (!parent.is_object()) return nullptr;
  const auto it = parent.find(key);
  if (it == parent.end()) {
    if (required) error(pointer_child(pointer, key), "missing (required)");
    return nullptr;
  }
  return &*it;
}

const Json* JsonChecker::object(const Json& parent, const std::string& pointer, std::string_view key, bool required) {
  const Json* value = member(parent, pointer, key, required);
  if (value == nullptr) return nullptr;
  if (!value->is_object()) {
    error(pointer_child(pointer, key), fmt::format("expected an object, got {}", type_name(*value)));
    return nullptr;
  }
  return value;
}

const Json* JsonChecker::array(const Json& parent, const std::string& pointer, std::string_view key, bool required) {
  const Json* value = member(parent, pointer, key, required);
  if (value == nullptr) return nullptr;
  if (!value->is_array()) {
    error(pointer_child(pointer, key), fmt::format("expected an array, got {}", type_name(*value)));
    return nullptr;
  }
  return value;
}

std::optional<std::string> JsonChecker::string(const Json& parent, const std::string& pointer, std::string_view key,
                                               bool required) {
  const Json* value = member(parent, pointer, key, required);
  if (value == nullptr) return std::nullopt;
  if (!value->is_string()) {
    error(pointer_child(pointer, key), fmt::format("expected a string, got {}", type_name(*value)));
    return std::nullopt;
  }
  return value->get<std::string>();
}

std::optional<std::string> JsonChecker::id(const Json& parent, const std::string& pointer, std::string_view key,
                                           bool required) {
  auto text = string(parent, pointer, key, required);
  if (text && !check_id(*text, pointer_child(pointer, key))) return std::nullopt;
  return text;
}

bool JsonChecker::check_id(std::string_view id, const std::string& pointer) {
  const auto position = first_control_character(id);
  if (!position) return true;
  error(pointer, fmt::format("the id holds a control character ({})", control_character_code(id, *position)));
  return false;
}

std::optional<double> JsonChecker::number(const Json& parent, const std::string& pointer, std::string_view key,
                                          bool required) {
  const Json* value = member(parent, pointer, key, required);
  if (value == nullptr) return std::nullopt;
  if (!value->is_number()) {
    error(pointer_child(pointer, key), fmt::format("expected a number, got {}", type_name(*value)));
    return std::nullopt;
  }
  const double number = value->get<double>();
  if (!std::isfinite(number)) {
    error(pointer_child(pointer, key), "the number is out of range");
    return std::nullopt;
  }
  return number;
}

std::optional<bool> JsonChecker::boolean(const Json& parent, const std::string& pointer, std::string_view key,
                                         bool required) {
  const Json* value = member(parent, pointer, key, required);
  if (value == nullptr) return std::nullopt;
  if (!value->is_boolean()) {
    error(pointer_child(pointer, key), fmt::format("expected true or false, got {}", type_name(*value)));
    return std::nullopt;
  }
  return value->get<bool>();
}

std::vector<Diagnostic> JsonChecker::diagnostics(const std::vector<Problem>& problems, const std::string& file,
                                                 std::string_view text) {
  std::vector<std::string> pointers;
  pointers.reserve(problems.size());
  for (const auto& p : problems) pointers.push_back(p.pointer);
  const auto lines = pointer_lines(text, pointers);
  std::vector<Diagnostic> out;
  out.reserve(problems.size());
  for (const auto& p : problems) {
    const auto it = lines.find(p.pointer);
    out.push_back({file, it == lines.end() ? 0 : it->second,
                   fmt::format("{}: {}", p.pointer.empty() ? "/" : p.pointer, p.message)});
  }
  return out;
}

std::vector<Diagnostic> JsonChecker::error_diagnostics(const std::string& file, std::string_view text) const {
  return diagnostics(errors_, file, text);
}

std::vector<Diagnostic> JsonChecker::warning_diagnostics(const std::string& file, std::string_view text) const {
  return diagnostics(warnings_, file, text);
}

}  // namespace agvsim::lif
