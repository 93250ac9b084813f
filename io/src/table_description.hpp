// How a store table is described once: its name and, per column, the
// column's name, the row member that holds it, and who sets it. The SQL type
// and NOT NULL follow from the member's C++ type (SqlType below), so the
// INSERT and SELECT texts, the binding and the reading are all generated
// from the description (row_writer.hpp, table_reader.hpp), and a test
// compares it with the schema SQLite reports (tests/store_records_test.cpp).
// Private to the io library; the descriptions are in store_tables.hpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>

namespace agvsim {

// Who sets a column's value.
enum class ColumnRole : std::uint8_t {
  value,        // written from the row
  key,          // written from the row, part of the primary key (in key order)
  row_id,       // INTEGER PRIMARY KEY: SQLite assigns it; never written
  store_clock,  // a DEFAULT timestamp SQLite sets on insert; never written
};

constexpr bool is_written(ColumnRole role) { return role == ColumnRole::value || role == ColumnRole::key; }
constexpr bool is_primary_key(ColumnRole role) { return role == ColumnRole::key || role == ColumnRole::row_id; }

// The SQL side of a member type: only these four types (and their optionals)
// may describe a column, so a new member of another type fails to compile.
template <class T>
struct SqlType;
template <>
struct SqlType<std::int64_t> {
  static constexpr std::string_view name = "INTEGER";
  static constexpr bool nullable = false;
};
template <>
struct SqlType<double> {
  static constexpr std::string_view name = "REAL";
  static constexpr bool nullable = false;
};
template <>
struct SqlType<std::string> {
  static constexpr std::string_view name = "TEXT";
  static constexpr bool nullable = false;
};
template <class T>
struct SqlType<std::optional<T>> {
  static constexpr std::string_view name = SqlType<T>::name;
  static constexpr bool nullable = true;
};

template <class Row, class T>
struct Column {
  using Value = T;
  std::string_view name;
  T Row::*member;
  ColumnRole role = ColumnRole::value;

  static constexpr std::string_view sql_type = SqlType<T>::name;
  // As PRAGMA table_info reports it: an INTEGER PRIMARY KEY is not declared NOT NULL.
  constexpr bool not_null() const { return !SqlType<T>::nullable && role != ColumnRole::row_id; }
};

template <class Row, class T>
constexpr Column<Row, T> column(std::string_view name, T Row::*member, ColumnRole role = ColumnRole::value) {
  return {name, member, role};
}

template <class RowType, class... Columns>
struct Table {
  using Row = RowType;
  std::string_view name;
  std::tuple<Columns...> columns;

  static constexpr std::size_t column_count = sizeof...(Columns);

  // Calls visit(column) for every column, in table order.
  template <class Visit>
  constexpr void for_each_column(Visit&& visit) const {
    std::apply([&visit](const auto&... each) { (visit(each), ...); }, columns);
  }

  // The name of the column held by `member`, for messages that refuse a value.
  template <class T>
  constexpr std::string_view column_name(T Row::*member) const {
    std::string_view found;
    for_each_column([&found, member](const auto& each) {
      if constexpr (std::is_same_v<typename std::decay_t<decltype(each)>::Value, T>) {
        if (each.member == member) found = each.name;
      }
    });
    return found;
  }
};

// table<Row>("name", column(...), ...): the row type is given, the member types deduced.
template <class Row, class... T>
constexpr Table<Row, Column<Row, T>...> table(std::string_view name, Column<Row, T>... columns) {
  return {name, {columns...}};
}

}  // namespace agvsim
