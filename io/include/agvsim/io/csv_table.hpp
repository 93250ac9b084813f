// A CSV file with a header row: columns named in any order and checked against
// what a format knows; typed field access that reports every bad value with
// its line. The format readers (layout_io, task_io) are built on it.
#pragma once

#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace agvsim {

struct CsvSchema {
  std::vector<std::string> required;
  std::vector<std::string> optional;
};

class CsvTable {
 public:
  // rows.front() is the header. An empty file, an unknown, duplicate, empty or
  // missing required column, and a row with more fields than the header are
  // reported to the sink; such rows are left out of the table. A row with fewer
  // fields reads the missing trailing fields as empty.
  CsvTable(std::vector<CsvRow> rows, std::string file, const CsvSchema& schema,
           DiagnosticSink& sink);

  const std::string& file() const { return file_; }
  bool header_ok() const { return header_ok_; }
  std::size_t size() const { return rows_.size(); }  // data rows
  std::size_t line(std::size_t row) const { return rows_.at(row).line; }
  std::size_t header_line() const { return header_line_; }
  bool has_column(std::string_view name) const;
  // The field of a column in a data row; "" when the column is absent or the row short.
  std::string_view field(std::size_t row, std::string_view column) const;

 private:
  std::optional<std::size_t> position(std::string_view column) const;

  std::string file_;
  std::vector<CsvRow> rows_;
  std::vector<std::pair<std::string, std::size_t>> columns_;  // name, position in the row
  std::size_t header_line_ = 0;
  bool header_ok_ = false;
};

// Reads the file into a table; a file that cannot be read or split (missing,
// too large, unterminated quote) is reported to the sink and gives nullopt.
std::optional<CsvTable> read_csv_table(const std::string& path, const CsvSchema& schema,
                                       DiagnosticSink& sink, const CsvLimits& limits = {});

enum class Presence : bool { optional, required };

// Typed access to one data row. Each bad field is reported to the sink with
// the row's line; ok() tells whether anything in this row was reported.
class CsvRecord {
 public:
  CsvRecord(const CsvTable& table, std::size_t row, DiagnosticSink& sink)
      : table_(table), row_(row), sink_(sink) {}

  std::size_t line() const { return table_.line(row_); }
  std::string_view text(std::string_view column) const { return table_.field(row_, column); }
  bool empty(std::string_view column) const { return text(column).empty(); }
  bool ok() const { return ok_; }
  void report(std::string message);

  // nullopt when the field is empty (reported as missing when required) or bad (reported).
  std::optional<std::string_view> word(std::string_view column, Presence presence);
  std::optional<double> real(std::string_view column, Presence presence);
  std::optional<long long> integer(std::string_view column, Presence presence);

 private:
  bool present(std::string_view column, Presence presence);

  const CsvTable& table_;
  std::size_t row_;
  DiagnosticSink& sink_;
  bool ok_ = true;
};

}  // namespace agvsim
