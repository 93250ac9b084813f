// Reading one table's rows into its row struct from its description
// (store_tables.hpp): the SELECT names every described column, in table
// order, and sorts by the primary key. Private to the io library.
#pragma once

#include "sqlite_handle.hpp"
#include "table_description.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

namespace agvsim {

// "SELECT a, b, c FROM t WHERE a = ?1 ORDER BY a, b": the rows whose first
// column (the run id, or the training run's id) is ?1, in primary-key order.
template <class Table>
std::string select_sql(const Table& table) {
  std::vector<std::string_view> names;
  std::vector<std::string_view> key;
  table.for_each_column([&names, &key](const auto& column) {
    names.push_back(column.name);
    if (is_primary_key(column.role)) key.push_back(column.name);
  });
  return fmt::format("SELECT {} FROM {} WHERE {} = ?1 ORDER BY {}", fmt::join(names, ", "), table.name,
                     std::get<0>(table.columns).name, fmt::join(key, ", "));
}

namespace table_reading {

inline void read(const sqlite::Statement& statement, int index, std::int64_t& value) {
  value = statement.column_integer(index);
}
inline void read(const sqlite::Statement& statement, int index, double& value) {
  value = statement.column_real(index);
}
inline void read(const sqlite::Statement& statement, int index, std::string& value) {
  value = statement.column_text(index);
}
template <class T>
void read(const sqlite::Statement& statement, int index, std::optional<T>& value) {
  if (statement.column_type(index) == SQLITE_NULL) {
    value.reset();
    return;
  }
  T present{};
  read(statement, index, present);
  value = std::move(present);
}

}  // namespace table_reading

// The rows of `table` whose first column is `id`, in primary-key order.
template <class Table>
std::vector<typename Table::Row> read_rows(const sqlite::Database& db, const Table& table, std::int64_t id) {
  using Row = typename Table::Row;
  sqlite::Statement statement(db, select_sql(table));
  statement.bind_integer(1, id);
  const std::string failure = fmt::format("cannot read {}", table.name);
  std::vector<Row> rows;
  while (statement.step(failure)) {
    Row& row = rows.emplace_back();
    int index = 0;
    table.for_each_column([&db, &table, &statement, &row, &index](const auto& column) {
      using Value = typename std::decay_t<decltype(column)>::Value;
      // A NULL in a column the description calls NOT NULL: the file's schema is not this build's.
      if (!SqlType<Value>::nullable && statement.column_type(index) == SQLITE_NULL) {
        throw StoreError(db.path(), fmt::format("{}.{}: NULL in a NOT NULL column", table.name, column.name));
      }
      table_reading::read(statement, index++, row.*column.member);
    });
  }
  return rows;
}

}  // namespace agvsim
