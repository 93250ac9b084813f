// CSV reading after RFC 4180 (Shafranovich, "Common Format and MIME Type for
// Comma-Separated Values (CSV) Files", 2005), widened to what people write:
// LF or CRLF (or a lone CR) line ends, a UTF-8 byte-order mark, blank lines,
// and spaces around unquoted fields. A quoted field keeps its text verbatim.
// Text that is not UTF-8 (UTF-16, Latin-1) is refused with one line saying so.
#include "agvsim/io/csv.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace agvsim {
namespace {

constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
  return text;
}

// Splits the text into records. One pass over the characters; `line` counts
// physical lines so a record spanning quoted newlines keeps its first line.
class CsvSplitter {
 public:
  CsvSplitter(std::string_view text, const std::string& file_name, const CsvLimits& limits)
      : text_(text), file_(file_name), limits_(limits) {}

  std::vector<CsvRow> split() {
    if (text_.substr(0, kUtf8Bom.size()) == kUtf8Bom) pos_ = kUtf8Bom.size();
    while (pos_ < text_.size()) read_record();
    return std::move(rows_);
  }

 private:
  [[noreturn]] void fail(std::size_t line, std::string message) const {
    throw InputError(file_, line, std::move(message));
  }

  bool at_line_end() const { return text_[pos_] == '\n' || text_[pos_] == '\r'; }

  void consume_line_end() {
    if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
    ++pos_;
    ++line_;
  }

  void read_record() {
    CsvRow row;
    row.line = line_;
    bool any_quoted = false;
    for (;;) {
      if (row.fields.size() == limits_.max_fields) {
        fail(row.line, fmt::format("more than {} fields in one row", limits_.max_fields));
      }
      any_quoted = read_field(row) || any_quoted;
      if (pos_ >= text_.size()) break;
      if (text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      consume_line_end();  // read_field stops only at a comma, a line end or the end
      break;
    }
    const bool blank = !any_quoted && row.fields.size() == 1 && row.fields.front().empty();
    if (blank) return;
    if (rows_.size() == limits_.max_rows) {
      fail(row.line, fmt::format("more than {} rows", limits_.max_rows));
    }
    rows_.push_back(std::move(row));
  }

  // Returns whether the field was quoted.
  bool read_field(CsvRow& row) {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '"') {
      row.fields.push_back(read_quoted());
      return true;
    }
    pos_ = start;
    while (pos_ < text_.size() && text_[pos_] != ',' && !at_line_end()) {
      if (text_[pos_] == '"') {
        fail(line_, "quote inside an unquoted field (quote the whole field and double the quote)");
      }
      ++pos_;
    }
    row.fields.emplace_back(trim(text_.substr(start, pos_ - start)));
    return false;
  }

  std::string read_quoted() {
    const std::size_t open_line = line_;
    ++pos_;  // the opening quote
    std::string value;
    for (;;) {
      if (pos_ >= text_.size()) fail(open_line, "unterminated quoted field");
      const char c = text_[pos_];
      if (c == '"') {
        if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '"') {
          value += '"';
          pos_ += 2;
          continue;
        }
        ++pos_;
        break;
      }
      if (c == '\r' || c == '\n') {
        // Keep the newline as written but count it once, so lines stay right.
        if (c == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') {
          value += '\r';
          ++pos_;
        }
        value += text_[pos_];
        ++pos_;
        ++line_;
        continue;
      }
      value += c;
      ++pos_;
    }
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] != ',' && !at_line_end()) {
      fail(line_, "unexpected text after a closing quote");
    }
    return value;
  }

  std::string_view text_;
  const std::string& file_;
  const CsvLimits& limits_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::vector<CsvRow> rows_;
};

}  // namespace

std::vector<CsvRow> parse_csv(std::string_view text, const std::string& file_name,
                              const CsvLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw InputError(file_name, 0,
                     fmt::format("file is larger than the limit of {} bytes", limits.max_bytes));
  }
  // Before splitting: UTF-16 split as UTF-8 gives one garbled line per row.
  check_utf8_text(text, file_name);
  return CsvSplitter(text, file_name, limits).split();
}

std::vector<CsvRow> read_csv_file(const std::string& path, const CsvLimits& limits) {
  return parse_csv(read_text_file(path, limits.max_bytes), path, limits);
}

std::optional<double> parse_double(std::string_view text) {
  double value = 0.0;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || text.empty() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(std::string_view text) {
  long long value = 0;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc{} || ptr != end || text.empty()) return std::nullopt;
  return value;
}

std::string csv_quoted(std::string_view field) {
  const bool needs_quotes = field.find_first_of(",\"\r\n") != std::string_view::npos ||
                            (!field.empty() && (is_blank(field.front()) || is_blank(field.back())));
  if (!needs_quotes) return std::string(field);
  std::string quoted = "\"";
  for (char c : field) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  quoted += '"';
  return quoted;
}

}  // namespace agvsim
