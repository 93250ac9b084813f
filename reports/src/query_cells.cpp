#include "query_cells.hpp"

#include <fmt/format.h>

#include <charconv>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace agvsim {

std::string cell_text(const Cell& cell) { return cell.value_or(""); }

double cell_number(const Cell& cell) {
  if (!cell) return std::numeric_limits<double>::quiet_NaN();
  const std::string& text = *cell;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size()) {
    throw std::runtime_error(fmt::format("report: '{}' in the store is not a number", text));
  }
  return value;
}

std::int64_t cell_integer(const Cell& cell) {
  if (!cell) throw std::runtime_error("report: a count or id in the store is NULL");
  const std::string& text = *cell;
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size()) {
    throw std::runtime_error(fmt::format("report: '{}' in the store is not an integer", text));
  }
  return value;
}

}  // namespace agvsim
