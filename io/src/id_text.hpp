// Ids from CSV files name nodes, obstacles and tasks in every output (SVG,
// HTML, Markdown, the terminal, error messages): a control character would
// be invisible there, break the document or drive the terminal, so the
// readers refuse it at its line (issue 18); the LIF and LoRR readers refuse
// it at its JSON pointer with the same check (issue 16). Private to the io library.
#pragma once

#include "agvsim/io/csv_table.hpp"

#include <fmt/format.h>

#include <optional>
#include <string>
#include <string_view>

namespace agvsim {

// The position of the first control character (below 0x20, or DEL) in
// `text`, if any; tab included: an id with a tab cannot be told from one with
// blanks in a table.
inline std::optional<std::size_t> first_control_character(std::string_view text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x20U || byte == 0x7FU) return i;
  }
  return std::nullopt;
}

// "U+0007": how a refusal names the control character at `position` of
// `text` (JSON readers, whose places are pointers, not byte offsets).
inline std::string control_character_code(std::string_view text, std::size_t position) {
  return fmt::format("U+{:04X}", static_cast<unsigned char>(text[position]));
}

// How an error message quotes a line it could not read: control characters
// as their code (U+0007) and at most `max_bytes` of it, so a binary or
// garbled file can neither drive the terminal nor flood the message.
inline std::string quoted_excerpt(std::string_view text, std::size_t max_bytes = 80) {
  std::string shown;
  for (std::size_t i = 0; i < text.size() && i < max_bytes; ++i) {
    if (first_control_character(text.substr(i, 1))) {
      shown += control_character_code(text, i);
    } else {
      shown += text[i];
    }
  }
  if (text.size() > max_bytes) shown += fmt::format("... ({} bytes)", text.size());
  return shown;
}

// Reports "`what` holds control character 0xNN at byte K" at the record's line.
// Returns false when it did.
inline bool check_no_control_characters(CsvRecord& record, std::string_view what, std::string_view text) {
  const auto position = first_control_character(text);
  if (!position) return true;
  record.report(fmt::format("{} holds control character 0x{:02X} at byte {}; ids and names may not hold "
                            "control characters",
                            what, static_cast<unsigned char>(text[*position]), *position + 1));
  return false;
}

// record.word(column) for an id or a name: nullopt (reported) when missing
// or holding a control character.
inline std::optional<std::string_view> read_id(CsvRecord& record, std::string_view column, Presence presence) {
  const auto id = record.word(column, presence);
  if (!id || !check_no_control_characters(record, column, *id)) return std::nullopt;
  return id;
}

}  // namespace agvsim
