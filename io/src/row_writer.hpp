// Writing one table's rows from its description (store_tables.hpp): the
// INSERT is generated and compiled once per store, every written column is
// bound from its row member, and a value the store refuses (NaN, infinite,
// a count above 2^63 - 1, a node outside the layout) is named by table and
// column. RowConversion turns agvsim's values (0-based AGVs, node and aisle
// indexes, std::size_t counts) into the stored ones. Private to the io library.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/result_store.hpp"
#include "sqlite_handle.hpp"
#include "table_description.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

inline constexpr auto kIntegerMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

// "INSERT INTO t (a, b) VALUES (?, ?)" over the columns the row writes.
template <class Table>
std::string insert_sql(const Table& table) {
  std::vector<std::string_view> names;
  table.for_each_column([&names](const auto& column) {
    if (is_written(column.role)) names.push_back(column.name);
  });
  return fmt::format("INSERT INTO {} ({}) VALUES ({})", table.name, fmt::join(names, ", "),
                     fmt::join(std::vector<std::string_view>(names.size(), "?"), ", "));
}

// "<table>.<column>: <problem>; nothing of the run was written", the one
// form of every refused value.
[[noreturn]] inline void refuse_value(const std::string& store_path, std::string_view table, std::string_view column,
                                      std::string_view problem) {
  throw StoreError(store_path, fmt::format("{}.{}: {}; nothing of the run was written", table, column, problem));
}

// One table's INSERT, compiled once per store and reused for every row.
template <class Table>
class TableWriter {
 public:
  using Row = typename Table::Row;

  TableWriter(const sqlite::Database& db, const Table& table)
      : db_(&db),
        table_(&table),
        statement_(db, insert_sql(table)),
        insert_failure_(fmt::format("cannot insert into {}, so nothing of the run was written", table.name)) {}

  // Inserts one row; throws StoreError naming the column of a refused value.
  void insert(const Row& row) {
    statement_.reset();  // a failed earlier row may have left it mid-step
    int index = 0;
    TableWriter& writer = *this;  // not [this]: clang 14 calls that capture unused in a generic lambda
    table_->for_each_column([&writer, &row, &index](const auto& column) {
      if (is_written(column.role)) writer.bind(++index, column.name, row.*column.member);
    });
    statement_.step(insert_failure_);
    statement_.reset();
  }

  // The row id SQLite gave the row just inserted (runs.run_id, training_runs.id).
  std::int64_t last_row_id() const { return sqlite3_last_insert_rowid(db_->get()); }

 private:
  void bind(int index, std::string_view, std::int64_t value) { statement_.bind_integer(index, value); }
  void bind(int index, std::string_view column, double value) {
    if (std::isnan(value)) refuse_value(db_->path(), table_->name, column, "the value is NaN");
    if (std::isinf(value)) {
      refuse_value(db_->path(), table_->name, column, fmt::format("the value is infinite ({})", value));
    }
    statement_.bind_real(index, value);
  }
  void bind(int index, std::string_view, const std::string& value) { statement_.bind_text(index, value); }
  template <class T>
  void bind(int index, std::string_view column, const std::optional<T>& value) {
    if (value) {
      bind(index, column, *value);
    } else {
      statement_.bind_null(index);
    }
  }

  const sqlite::Database* db_;  // not owned: the connection outlives its statements
  const Table* table_;          // a constexpr description: lives for the program
  sqlite::Statement statement_;
  std::string insert_failure_;  // formatted once: a shift writes ~100k rows
};

// Converts agvsim's values to a table's stored ones, refusing what the
// column cannot hold with the column's name from the description.
template <class Table>
class RowConversion {
 public:
  using Row = typename Table::Row;

  RowConversion(const Table& table, const std::string& store_path, const Layout* layout = nullptr)
      : table_(table), store_path_(store_path), layout_(layout) {}

  template <class T>
  [[noreturn]] void refuse(T Row::*member, std::string_view problem) const {
    refuse_value(store_path_, table_.name, table_.column_name(member), problem);
  }

  std::int64_t count(std::int64_t Row::*member, std::uint64_t value) const {
    if (value > kIntegerMax) refuse(member, fmt::format("{} is above 2^63 - 1, the largest SQLite INTEGER", value));
    return static_cast<std::int64_t>(value);
  }
  std::optional<std::int64_t> count(std::optional<std::int64_t> Row::*member,
                                    const std::optional<std::uint64_t>& value) const {
    if (!value) return std::nullopt;
    if (*value > kIntegerMax) refuse(member, fmt::format("{} is above 2^63 - 1, the largest SQLite INTEGER", *value));
    return static_cast<std::int64_t>(*value);
  }

  // Fleet indexes are 0-based inside agvsim; users count AGVs from 1.
  std::int64_t agv(std::int64_t Row::*member, std::size_t index) const {
    return count(member, std::uint64_t{index} + 1);
  }
  std::optional<std::int64_t> agv(std::optional<std::int64_t> Row::*member,
                                  const std::optional<std::size_t>& index) const {
    if (!index) return std::nullopt;
    return count(member, std::optional<std::uint64_t>(std::uint64_t{*index} + 1));
  }

  // The layout's node id; kNoNode is NULL.
  std::optional<std::string> node(std::optional<std::string> Row::*member, NodeIndex index) const {
    if (index == kNoNode) return std::nullopt;
    if (index >= layout_->node_count()) {
      refuse(member, fmt::format("node index {} is not in the layout ({} nodes)", index, layout_->node_count()));
    }
    return layout_->node(index).id;
  }
  // A column that must name a node.
  std::string node(std::string Row::*member, NodeIndex index) const {
    if (index == kNoNode) refuse(member, "no node, and the column is NOT NULL");
    if (index >= layout_->node_count()) {
      refuse(member, fmt::format("node index {} is not in the layout ({} nodes)", index, layout_->node_count()));
    }
    return layout_->node(index).id;
  }

  // The 0-based row of edges.csv; kNoAisle is NULL.
  std::optional<std::int64_t> aisle(std::optional<std::int64_t> Row::*member, AisleIndex index) const {
    if (index == kNoAisle) return std::nullopt;
    if (index >= layout_->aisle_count()) {
      refuse(member, fmt::format("aisle index {} is not in the layout ({} aisles)", index, layout_->aisle_count()));
    }
    return static_cast<std::int64_t>(index);
  }

 private:
  const Table& table_;
  const std::string& store_path_;
  const Layout* layout_;  // not owned; null for rows without nodes
};

}  // namespace agvsim
