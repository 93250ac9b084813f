#include "number_checks.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

namespace agvsim::cli {

namespace {

// CLI11 accepts a leading '+' and surrounding blanks; so do we.
std::string_view trimmed(const std::string& text) {
  std::string_view view(text);
  while (!view.empty() && (view.front() == ' ' || view.front() == '\t')) view.remove_prefix(1);
  while (!view.empty() && (view.back() == ' ' || view.back() == '\t')) view.remove_suffix(1);
  if (!view.empty() && view.front() == '+') view.remove_prefix(1);
  return view;
}

// The number `text` holds, when it is one (nullopt: CLI11's conversion
// names the problem) and it is finite; an error message otherwise.
struct ParsedNumber {
  std::optional<double> value;
  std::string error;
};

ParsedNumber parse_finite(const std::string& text) {
  const std::string number(trimmed(text));
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size()) return {};
  if (!std::isfinite(value) || (errno == ERANGE && std::fabs(value) > 1.0)) {
    return {std::nullopt, fmt::format("'{}' is not a finite number", text)};
  }
  return {value, {}};
}

CLI::Validator bounded_number(std::string description, bool (*in_range)(double, double, double), double lowest,
                              double highest, std::string bound_text) {
  return CLI::Validator(
      [in_range, lowest, highest, bound_text](std::string& text) -> std::string {
        const ParsedNumber parsed = parse_finite(text);
        if (!parsed.value) return parsed.error;
        if (!in_range(*parsed.value, lowest, highest)) return fmt::format("'{}' is not {}", text, bound_text);
        return {};
      },
      "", std::move(description));
}

}  // namespace

CLI::Validator positive_number() {
  return bounded_number("positive number", [](double v, double, double) { return v > 0.0; }, 0.0, 0.0, "> 0");
}

CLI::Validator non_negative_number() {
  return bounded_number("non-negative number", [](double v, double, double) { return v >= 0.0; }, 0.0, 0.0,
                        ">= 0");
}

CLI::Validator number_in(double lowest, double highest) {
  return bounded_number(
      "number in range", [](double v, double lo, double hi) { return v >= lo && v <= hi; }, lowest, highest,
      fmt::format("in [{:g}, {:g}]", lowest, highest));
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return parse_finite(text).error; },
      "", "finite number");
}

CLI::Validator whole_number(bool allow_negative) {
  return CLI::Validator(
      [allow_negative](std::string& text) -> std::string {
        const std::string_view number = trimmed(text);
        const char* const first = number.data();
        const char* const last = number.data() + number.size();
        const bool negative = !number.empty() && number.front() == '-';
        if (negative && !allow_negative) return fmt::format("'{}' is negative; a count or id is >= 0", text);
        std::from_chars_result result{};
        if (negative) {
          std::int64_t value = 0;
          result = std::from_chars(first, last, value);
        } else {
          std::uint64_t value = 0;
          result = std::from_chars(first, last, value);
          if (result.ec == std::errc() && allow_negative && value > static_cast<std::uint64_t>(INT64_MAX)) {
            result.ec = std::errc::result_out_of_range;
          }
        }
        if (result.ec == std::errc::result_out_of_range) return fmt::format("'{}' is out of range", text);
        return {};  // anything else: CLI11's conversion names the problem
      },
      "", "whole number");
}

void check_every_number(CLI::App& app) {
  for (CLI::Option* option : app.get_options([](CLI::Option*) { return true; })) {
    if (option->get_type_size() == 0) continue;  // a flag
    const std::string type = option->get_type_name();
    if (type.rfind("FLOAT", 0) == 0) {
      option->check(finite_number());
    } else if (type.rfind("UINT", 0) == 0) {
      option->check(whole_number(false));
    } else if (type.rfind("INT", 0) == 0) {
      option->check(whole_number(true));
    }
  }
  for (CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) check_every_number(*command);
}

}  // namespace agvsim::cli
