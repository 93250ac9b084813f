// Writing one table's rows: an INSERT compiled once per store and a binder
// that refuses NaN, infinities, out-of-range counts and unknown nodes by
// naming table and column. Private to the io library.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/result_store.hpp"
#include "sqlite_handle.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

inline constexpr auto kIntegerMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

// One table's INSERT, compiled once per store and reused for every row.
struct TableInsert {
  TableInsert(const sqlite::Database& database, std::string_view table_name,
              std::vector<std::string_view> column_names)
      : db(&database),
        table(table_name),
        columns(std::move(column_names)),
        statement(database, fmt::format("INSERT INTO {} ({}) VALUES ({})", table, fmt::join(columns, ", "),
                                        fmt::join(std::vector<std::string_view>(columns.size(), "?"), ", "))),
        insert_failure(fmt::format("cannot insert into {}, so nothing of the run was written", table)) {}
  const sqlite::Database* db;
  std::string_view table;
  std::vector<std::string_view> columns;
  sqlite::Statement statement;
  std::string insert_failure;  // formatted once: a shift writes ~100k rows
};

// Binds one row column by column, in the order of TableInsert::columns, so
// that a refused value can name its table and column.
class RowWriter {
 public:
  RowWriter(TableInsert& insert, const Layout& layout) : insert_(insert), layout_(&layout) {
    insert_.statement.reset();  // a failed earlier row may have left it mid-step
  }
  // For rows without nodes or aisles (training episodes).
  explicit RowWriter(TableInsert& insert) : insert_(insert) { insert_.statement.reset(); }

  RowWriter& integer(std::int64_t value) {
    insert_.statement.bind_integer(next(), value);
    return *this;
  }
  RowWriter& count(std::uint64_t value) {
    if (value > kIntegerMax) fail(fmt::format("{} is above 2^63 - 1, the largest SQLite INTEGER", value));
    return integer(static_cast<std::int64_t>(value));
  }
  RowWriter& real(double value) {
    if (std::isnan(value)) fail("the value is NaN");
    if (std::isinf(value)) fail(fmt::format("the value is infinite ({})", value));
    insert_.statement.bind_real(next(), value);
    return *this;
  }
  RowWriter& real(const std::optional<double>& value) { return value ? real(*value) : null(); }
  RowWriter& text(std::string_view value) {
    insert_.statement.bind_text(next(), value);
    return *this;
  }
  RowWriter& text_or_null(const std::optional<std::string>& value) { return value ? text(*value) : null(); }
  // Fleet indexes are 0-based inside agvsim; users count AGVs from 1.
  RowWriter& agv(std::size_t index) { return count(std::uint64_t{index} + 1); }
  RowWriter& agv(const std::optional<std::size_t>& index) { return index ? agv(*index) : null(); }
  RowWriter& node(NodeIndex index) {
    assert(layout_ != nullptr);
    if (index == kNoNode) return null();
    if (index >= layout_->node_count()) {
      fail(fmt::format("node index {} is not in the layout ({} nodes)", index, layout_->node_count()));
    }
    return text(layout_->node(index).id);
  }
  RowWriter& aisle(AisleIndex index) {
    assert(layout_ != nullptr);
    if (index == kNoAisle) return null();
    if (index >= layout_->aisle_count()) {
      fail(fmt::format("aisle index {} is not in the layout ({} aisles)", index, layout_->aisle_count()));
    }
    return integer(index);
  }
  RowWriter& null() {
    insert_.statement.bind_null(next());
    return *this;
  }

  // Refuses the value of the next column, naming table and column. Called
  // before next(), so bound_ is the index of the refused column.
  [[noreturn]] void fail(std::string_view problem) const {
    throw StoreError(insert_.db->path(), fmt::format("{}.{}: {}; nothing of the run was written", insert_.table,
                                                     insert_.columns[bound_], problem));
  }

  void insert() {
    assert(bound_ == insert_.columns.size());
    insert_.statement.step(insert_.insert_failure);
    insert_.statement.reset();
  }

 private:
  int next() {
    assert(bound_ < insert_.columns.size());
    return static_cast<int>(++bound_);
  }

  TableInsert& insert_;
  const Layout* layout_ = nullptr;  // not owned; null for rows without nodes
  std::size_t bound_ = 0;
};

}  // namespace agvsim
