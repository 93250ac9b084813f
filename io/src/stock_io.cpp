// Reading stock.csv (docs/formats.md) on top of CsvTable, reporting every bad
// row with its line like the layout and task readers.
#include "agvsim/io/stock_io.hpp"

#include "agvsim/io/csv_table.hpp"
#include "agvsim/io/input_error.hpp"

#include <fmt/format.h>

#include <limits>
#include <optional>

namespace agvsim {
namespace {

CsvSchema stock_schema() { return {{"node", "capacity", "fill"}, {}}; }

// The rack node the row names; reports why when it names none.
std::optional<NodeIndex> rack_node(const Layout& layout, CsvRecord& record) {
  const auto id = record.word("node", Presence::required);
  if (!id) return std::nullopt;
  if (const auto node = layout.find(*id)) {
    if (layout.node(*node).kind == NodeKind::rack) return node;
    record.report(fmt::format("node '{}' is a {} node, not a rack node", *id,
                              to_string(layout.node(*node).kind)));
    return std::nullopt;
  }
  // An alias may name several nodes, and the same slot under two names would
  // slip past the duplicate check, so stock is keyed by node id only.
  const auto named = layout.resolve(*id);
  if (named.size() == 1) {
    record.report(fmt::format("node '{}' is an alias of node '{}': stock.csv names nodes by id", *id,
                              layout.node(named.front()).id));
  } else if (!named.empty()) {
    record.report(fmt::format("node '{}' is an alias of {} nodes: stock.csv names nodes by id", *id,
                              named.size()));
  } else {
    record.report(fmt::format("node '{}' is not a node id of the layout", *id));
  }
  return std::nullopt;
}

// A whole number from 0 to int's maximum, or nullopt (reported).
std::optional<int> unit_count(CsvRecord& record, const char* column) {
  const auto value = record.integer(column, Presence::required);
  if (!value) return std::nullopt;
  if (*value < 0) {
    record.report(fmt::format("{} must not be negative, got {}", column, *value));
    return std::nullopt;
  }
  if (*value > std::numeric_limits<int>::max()) {
    record.report(fmt::format("{} {} is too large (at most {})", column, *value,
                              std::numeric_limits<int>::max()));
    return std::nullopt;
  }
  return static_cast<int>(*value);
}

}  // namespace

std::unordered_map<NodeIndex, SlotStock> load_rack_stock(const std::string& path,
                                                         const Layout& layout) {
  DiagnosticSink sink;
  auto table = read_csv_table(path, stock_schema(), sink);
  if (!table || !table->header_ok()) {
    sink.throw_if_any();
    return {};
  }
  std::unordered_map<NodeIndex, SlotStock> stock;
  std::unordered_map<NodeIndex, std::size_t> first_line;
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    const auto node = rack_node(layout, record);
    if (node) {
      const auto [it, inserted] = first_line.emplace(*node, record.line());
      if (!inserted) {
        record.report(fmt::format("node '{}' is listed twice (first on line {})",
                                  layout.node(*node).id, it->second));
      }
    }
    const auto capacity = unit_count(record, "capacity");
    const auto fill = unit_count(record, "fill");
    if (capacity && fill && *fill > *capacity) {
      record.report(fmt::format("fill {} is more than the capacity {}", *fill, *capacity));
    }
    if (record.ok() && node && capacity && fill) stock.emplace(*node, SlotStock{*capacity, *fill});
  }
  sink.throw_if_any();
  return stock;
}

}  // namespace agvsim
