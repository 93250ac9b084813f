// A table of text cells for reports, rendered three ways: aligned columns
// for a terminal, Markdown, and CSV (RFC 4180) for spreadsheets.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

struct Table {
  std::string title;                           // a heading above the table; empty: none
  std::vector<std::string> header;             // column names
  std::vector<std::vector<std::string>> rows;  // each exactly as wide as header
};

// The table with only the named columns, in the order named. Throws
// std::invalid_argument naming the columns it does not have and those it has.
Table select_columns(const Table& table, const std::vector<std::string>& names);

// The renderers throw std::invalid_argument for a row whose width differs
// from the header's.

// Title line, header, a rule of dashes, rows; two spaces between columns.
// A column whose every non-empty cell is a number (or a counted note such
// as "1 outcome" in place of one) is right-aligned, others left. Widths count UTF-8 code points, not bytes.
std::string render_text(const Table& table);

// "## title" (when set) and a pipe table, aligned as render_text; `|` in a
// cell is escaped and line breaks become spaces, so a cell cannot break the
// table, other control characters are shown as by visible_text, and what GitHub would render as code, emphasis, HTML or a link is
// escaped, so a cell shows its text as written.
std::string render_markdown(const Table& table);

// `text` escaped as render_markdown escapes a cell, for Markdown written
// around the tables (a store's path, the selection of a report).
std::string markdown_text(std::string_view text);

// `text` with every control character (below 0x20 and DEL) shown as its
// Unicode control picture (0x1B -> U+241B), so a name from a file or a
// store cannot move the cursor, recolour or clear a terminal. render_text
// and render_markdown show every cell and title this way.
std::string visible_text(std::string_view text);

// Header and rows, CRLF line ends; a field holding a comma, a double quote,
// CR or LF is quoted, its quotes doubled. The title is not written.
std::string render_csv(const Table& table);

}  // namespace agvsim
