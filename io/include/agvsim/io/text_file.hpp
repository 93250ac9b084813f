// Reading a whole input file into memory, refusing sizes that could exhaust it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace agvsim {

// The bytes of a regular file. Throws InputError (path as given) when the path
// does not exist, is not a regular file, cannot be read or exceeds max_bytes;
// the size is checked before anything is allocated.
std::string read_text_file(const std::string& path, std::size_t max_bytes);

}  // namespace agvsim

namespace agvsim {

// Input files are UTF-8 text (a UTF-8 byte-order mark is fine). Spreadsheets
// also save "Unicode text" (UTF-16) and, in older versions, Latin-1 or
// Windows-1252: read as UTF-8 such a file gives nonsense column names and ids
// that break the XML of every map. Throws InputError with one line saying
// what the file is and how to save it instead: UTF-16 (a byte-order mark, or
// NUL bytes) as the file as a whole, invalid UTF-8 at the line of its first
// bad byte. `path` is only used in the message.
void check_utf8_text(std::string_view text, const std::string& path);

// Length of the valid UTF-8 sequence at text[i] (i < text.size()), or 0 when
// it is not one (RFC 3629: no overlong forms, no surrogates, nothing above
// U+10FFFF).
std::size_t utf8_sequence_length(std::string_view text, std::size_t i);

}  // namespace agvsim
