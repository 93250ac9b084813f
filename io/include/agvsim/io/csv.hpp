// CSV as people really write it: RFC 4180 quoting, CRLF or LF, a UTF-8 BOM,
// blank lines and spaces around fields. The reader only splits; typed parsing
// and column checks live in CsvTable and the format readers.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

struct CsvRow {
  std::size_t line = 0;  // 1-based line where the record starts
  std::vector<std::string> fields;
};

struct CsvLimits {
  std::size_t max_bytes = std::size_t{256} << 20;  // refuse larger files
  std::size_t max_rows = 5'000'000;
  std::size_t max_fields = 64;
};

// Parses text; blank lines are skipped, fields are trimmed unless quoted.
// Throws InputError (file:line) for an unterminated quote or a limit exceeded.
std::vector<CsvRow> parse_csv(std::string_view text, const std::string& file_name,
                              const CsvLimits& limits = {});
std::vector<CsvRow> read_csv_file(const std::string& path, const CsvLimits& limits = {});

// Strict number parsing: the whole field, finite. nullopt otherwise.
std::optional<double> parse_double(std::string_view text);
std::optional<long long> parse_integer(std::string_view text);

// The field as a writer must put it so parse_csv reads it back unchanged:
// quoted (inner quotes doubled) when it holds a comma, quote, line break, or
// spaces at either end; otherwise as it is.
std::string csv_quoted(std::string_view field);

}  // namespace agvsim
