// Table rendering (table.hpp).
#include "agvsim/reports/table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstddef>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace agvsim {
namespace {

void check_widths(const Table& table) {
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    if (table.rows[i].size() != table.header.size()) {
      throw std::invalid_argument(fmt::format("table '{}': row {} has {} cells but the header has {} columns",
                                              table.title, i + 1, table.rows[i].size(), table.header.size()));
    }
  }
}

std::size_t code_points(std::string_view text) {
  // Continuation bytes of UTF-8 are 10xxxxxx.
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0U) != 0x80U;
  }));
}

bool is_number(std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc{} && end == text.data() + text.size();
}

// A number with a word after it ("1 outcome"): a note where a column of
// numbers has no value to show, aligned with them.
bool is_counted_note(std::string_view text) {
  const std::size_t space = text.find(' ');
  if (space == std::string_view::npos || space == 0 || space + 1 == text.size()) return false;
  const std::string_view words = text.substr(space + 1);
  const auto is_letter_or_space = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == ' '; };
  return is_number(text.substr(0, space)) && std::all_of(words.begin(), words.end(), is_letter_or_space);
}

bool is_numeric_column(const Table& table, std::size_t column) {
  bool any = false;
  for (const auto& row : table.rows) {
    if (row[column].empty() || is_counted_note(row[column])) continue;
    if (!is_number(row[column])) return false;
    any = true;
  }
  return any;
}

std::string padded(std::string_view cell, std::size_t width, bool right) {
  const std::string fill(width - code_points(cell), ' ');
  return right ? fill + std::string(cell) : std::string(cell) + fill;
}

bool is_control(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return byte < 0x20U || byte == 0x7FU;
}

// U+2400 + code for 0x00..0x1F, U+2421 for DEL, as UTF-8.
std::string control_picture(char c) {
  const auto byte = static_cast<unsigned char>(c);
  const unsigned picture = byte == 0x7FU ? 0x2421U : 0x2400U + byte;
  return {static_cast<char>(0xE0U | (picture >> 12)), static_cast<char>(0x80U | ((picture >> 6) & 0x3FU)),
          static_cast<char>(0x80U | (picture & 0x3FU))};
}

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

// A cell shows its text as written on GitHub: `|` would end the cell, and
// \ ` * ~ < & and a `_` at either end of a word would start code, emphasis,
// strike-through, HTML or an entity, so they get a backslash. An `_` inside
// a word (energy_sd_kj) is literal in GitHub Markdown and stays bare, as do
// brackets not followed by a link target ("paper [f15db8c2]").
std::string markdown_cell(std::string_view cell) {
  std::string out;
  for (std::size_t i = 0; i < cell.size(); ++i) {
    const char c = cell[i];
    const bool inside_word = i > 0 && i + 1 < cell.size() && is_word_char(cell[i - 1]) && is_word_char(cell[i + 1]);
    if (c == '\n' || c == '\r' || c == '\t') {
      out += ' ';
    } else if (is_control(c)) {
      out += control_picture(c);
    } else if (std::string_view("|\\`*~<&").find(c) != std::string_view::npos || (c == '_' && !inside_word) ||
               (c == '[' && cell.find("](", i) != std::string_view::npos)) {
      out += '\\';
      out += c;
    } else {
      out += c;
    }
  }
  return out;
}

std::string csv_field(std::string_view cell) {
  if (cell.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(cell);
  std::string out = "\"";
  for (const char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

}  // namespace

std::string markdown_text(std::string_view text) { return markdown_cell(text); }

std::string visible_text(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (is_control(c)) {
      out += control_picture(c);
    } else {
      out += c;
    }
  }
  return out;
}

std::string render_text(const Table& shown) {
  check_widths(shown);
  Table table = shown;
  table.title = visible_text(table.title);
  for (std::string& cell : table.header) cell = visible_text(cell);
  for (auto& row : table.rows) {
    for (std::string& cell : row) cell = visible_text(cell);
  }
  const std::size_t columns = table.header.size();
  std::vector<std::size_t> widths(columns, 0);
  std::vector<bool> right(columns, false);
  for (std::size_t c = 0; c < columns; ++c) {
    widths[c] = code_points(table.header[c]);
    for (const auto& row : table.rows) widths[c] = std::max(widths[c], code_points(row[c]));
    right[c] = is_numeric_column(table, c);
  }
  const auto line = [&](const std::vector<std::string>& cells) {
    std::string text;
    for (std::size_t c = 0; c < columns; ++c) {
      if (c > 0) text += "  ";
      text += padded(cells[c], widths[c], right[c]);
    }
    // Trailing blanks of a left-aligned last column are noise in a terminal.
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text + '\n';
  };
  std::string out;
  if (!table.title.empty()) out += table.title + '\n';
  out += line(table.header);
  std::size_t rule = 0;
  for (std::size_t c = 0; c < columns; ++c) rule += widths[c] + (c > 0 ? 2 : 0);
  out += std::string(rule, '-') + '\n';
  for (const auto& row : table.rows) out += line(row);
  return out;
}

std::string render_markdown(const Table& table) {
  check_widths(table);
  std::string out;
  if (!table.title.empty()) out += fmt::format("## {}\n\n", markdown_cell(table.title));
  const auto line = [](const std::vector<std::string>& cells) {
    std::string text = "|";
    for (const auto& cell : cells) text += fmt::format(" {} |", markdown_cell(cell));
    return text + '\n';
  };
  out += line(table.header);
  std::string rule = "|";
  for (std::size_t c = 0; c < table.header.size(); ++c) rule += is_numeric_column(table, c) ? " ---: |" : " --- |";
  out += rule + '\n';
  for (const auto& row : table.rows) out += line(row);
  return out;
}

std::string render_csv(const Table& table) {
  check_widths(table);
  const auto line = [](const std::vector<std::string>& cells) {
    std::string text;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c > 0) text += ',';
      text += csv_field(cells[c]);
    }
    return text + "\r\n";
  };
  std::string out = line(table.header);
  for (const auto& row : table.rows) out += line(row);
  return out;
}

Table select_columns(const Table& table, const std::vector<std::string>& names) {
  std::vector<std::size_t> picked;
  std::string unknown;
  for (const std::string& name : names) {
    const auto it = std::find(table.header.begin(), table.header.end(), name);
    if (it == table.header.end()) {
      unknown += (unknown.empty() ? "" : ", ") + name;
    } else {
      picked.push_back(static_cast<std::size_t>(it - table.header.begin()));
    }
  }
  if (!unknown.empty()) {
    std::string known;
    for (const std::string& h : table.header) known += (known.empty() ? "" : ", ") + h;
    throw std::invalid_argument(fmt::format("{} has no column {} (it has: {})",
                                            table.title.empty() ? std::string("the table") : table.title, unknown,
                                            known));
  }
  Table out;
  out.title = table.title;
  for (const std::size_t c : picked) out.header.push_back(table.header[c]);
  for (const auto& row : table.rows) {
    std::vector<std::string>& cells = out.rows.emplace_back();
    for (const std::size_t c : picked) cells.push_back(row.at(c));
  }
  return out;
}

}  // namespace agvsim
