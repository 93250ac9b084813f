#include "agvsim/io/csv_table.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace agvsim {
namespace {

std::string known_columns(const CsvSchema& schema) {
  std::string text;
  for (const auto& name : schema.required) text += (text.empty() ? "" : ", ") + name;
  for (const auto& name : schema.optional) text += (text.empty() ? "" : ", ") + name;
  return text;
}

bool contains(const std::vector<std::string>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

// Levenshtein distance ignoring case, for suggesting the column meant.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = previous[j - 1] + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitute});
    }
    std::swap(previous, current);
  }
  return previous[b.size()];
}

// The known column a misspelt header name most likely means ("x" -> "x_m",
// "Kind" -> "kind", "lenght_m" -> "length_m"): one not given yet, within two
// edits or the name without its unit suffix. Empty when nothing is close.
std::string closest_column(std::string_view name, const CsvSchema& schema,
                           const std::vector<std::string>& header) {
  std::string best;
  std::size_t best_distance = 3;
  for (const auto* names : {&schema.required, &schema.optional}) {
    for (const auto& known : *names) {
      if (contains(header, known)) continue;
      const std::size_t unit = known.rfind('_');
      const bool without_unit = unit != std::string::npos && edit_distance(name, known.substr(0, unit)) == 0;
      const std::size_t distance = without_unit ? 0 : edit_distance(name, known);
      if (distance < best_distance) {
        best = known;
        best_distance = distance;
      }
    }
  }
  return best;
}

// A header that did not split at commas but holds another separator: the
// file was written by a spreadsheet set to ';' (most of Europe) or saved as
// tab-separated text.
std::string other_separator_problem(const CsvRow& header) {
  if (header.fields.size() != 1) return {};
  const std::string& only = header.fields.front();
  if (only.find(';') != std::string::npos) {
    return "the file is separated by ';' (as spreadsheets in many locales write CSV): save it "
           "comma-separated";
  }
  if (only.find('\t') != std::string::npos) {
    return "the file is separated by tabs (tab-separated text): save it as CSV, comma-separated";
  }
  return {};
}

}  // namespace

CsvTable::CsvTable(std::vector<CsvRow> rows, std::string file, const CsvSchema& schema,
                   DiagnosticSink& sink)
    : file_(std::move(file)) {
  if (rows.empty()) {
    sink.add(file_, 0, fmt::format("file is empty: expected a header row naming the columns ({})",
                                   known_columns(schema)));
    return;
  }
  const CsvRow& header = rows.front();
  header_line_ = header.line;
  header_ok_ = true;
  auto header_problem = [&](std::string message) {
    sink.add(file_, header_line_, std::move(message));
    header_ok_ = false;
  };
  if (const auto separator = other_separator_problem(header); !separator.empty()) {
    // One line for the file: every row would repeat the same mistake.
    header_problem(separator);
    return;
  }
  std::vector<std::string> suggested;  // missing columns already named in an unknown one's hint
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    const std::string& name = header.fields[i];
    if (name.empty()) {
      header_problem(fmt::format("empty column name at position {}", i + 1));
    } else if (!contains(schema.required, name) && !contains(schema.optional, name)) {
      const std::string meant = closest_column(name, schema, header.fields);
      if (!meant.empty() && !contains(suggested, meant)) {
        suggested.push_back(meant);
        header_problem(fmt::format("unknown column '{}': did you mean '{}'? (known columns: {})", name, meant,
                                   known_columns(schema)));
      } else {
        header_problem(fmt::format("unknown column '{}' (known columns: {})", name, known_columns(schema)));
      }
    } else if (position(name)) {
      header_problem(fmt::format("column '{}' appears twice", name));
    } else {
      columns_.emplace_back(name, i);
    }
  }
  for (const auto& name : schema.required) {
    if (!has_column(name) && !contains(suggested, name)) {
      header_problem(fmt::format("missing required column '{}'", name));
    }
  }
  const std::size_t width = header.fields.size();
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r].fields.size() > width) {
      sink.add(file_, rows[r].line,
               fmt::format("too many fields: {} in this row, the header names {} columns",
                           rows[r].fields.size(), width));
      continue;
    }
    rows_.push_back(std::move(rows[r]));
  }
}

std::optional<std::size_t> CsvTable::position(std::string_view column) const {
  for (const auto& [name, pos] : columns_) {
    if (name == column) return pos;
  }
  return std::nullopt;
}

bool CsvTable::has_column(std::string_view name) const { return position(name).has_value(); }

std::string_view CsvTable::field(std::size_t row, std::string_view column) const {
  const auto pos = position(column);
  const auto& fields = rows_.at(row).fields;
  if (!pos || *pos >= fields.size()) return {};
  return fields[*pos];
}

std::optional<CsvTable> read_csv_table(const std::string& path, const CsvSchema& schema,
                                       DiagnosticSink& sink, const CsvLimits& limits) {
  try {
    return CsvTable(read_csv_file(path, limits), path, schema, sink);
  } catch (const InputError& error) {
    for (const auto& d : error.diagnostics()) sink.add(d.file, d.line, d.message);
    return std::nullopt;
  }
}

void CsvRecord::report(std::string message) {
  sink_.add(table_.file(), line(), std::move(message));
  ok_ = false;
}

bool CsvRecord::present(std::string_view column, Presence presence) {
  if (!empty(column)) return true;
  if (presence == Presence::required) report(fmt::format("missing value for '{}'", column));
  return false;
}

std::optional<std::string_view> CsvRecord::word(std::string_view column, Presence presence) {
  if (!present(column, presence)) return std::nullopt;
  return text(column);
}

std::optional<double> CsvRecord::real(std::string_view column, Presence presence) {
  if (!present(column, presence)) return std::nullopt;
  auto value = parse_double(text(column));
  if (!value) report(fmt::format("{} '{}' is not a finite number", column, text(column)));
  return value;
}

std::optional<long long> CsvRecord::integer(std::string_view column, Presence presence) {
  if (!present(column, presence)) return std::nullopt;
  auto value = parse_integer(text(column));
  if (!value) report(fmt::format("{} '{}' is not a whole number", column, text(column)));
  return value;
}

}  // namespace agvsim
