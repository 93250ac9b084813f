// The report's one rule for the cells of a query (ResultStore::query_table):
// SQL NULL is std::nullopt, a table shows it as "", a chart as NaN (no
// point), and a count or an id is never NULL.
#pragma once

#include "agvsim/io/result_store.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

using Cell = QueryResult::Cell;

// The cell's text, "" for NULL.
std::string cell_text(const Cell& cell);
// The cell's number, NaN for NULL. Throws for text that is not a number.
double cell_number(const Cell& cell);
// The cell's integer. Throws for NULL or text that is not an integer.
std::int64_t cell_integer(const Cell& cell);

// One row of a QueryResult, its cells by column name: for rows read once,
// where naming each column beats resolving its position beforehand.
class NamedRow {
 public:
  NamedRow(const QueryResult& result, const std::vector<Cell>& cells) : result_(&result), cells_(&cells) {}
  // Throws StoreError for a column the statement does not have.
  const Cell& operator[](std::string_view column) const { return cells_->at(result_->column(column)); }

 private:
  const QueryResult* result_;
  const std::vector<Cell>* cells_;
};

// Every row of `result` as a NamedRow; `result` must outlive them.
inline std::vector<NamedRow> named_rows(const QueryResult& result) {
  std::vector<NamedRow> rows;
  rows.reserve(result.rows.size());
  for (const auto& cells : result.rows) rows.emplace_back(result, cells);
  return rows;
}

}  // namespace agvsim
