#include "agvsim/io/text_file.hpp"

#include "agvsim/io/input_error.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

namespace agvsim {

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path, 0, "no such file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(path, 0, "not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(path, 0, "cannot read the file size");
  if (size > max_bytes) {
    throw InputError(path, 0,
                     fmt::format("file has {} bytes, more than the limit of {}", size, max_bytes));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the file");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  // A file that changed size since file_size() is read as far as it goes.
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError(path, 0, "read error");
  return text;
}

namespace {

constexpr std::string_view kSaveAsUtf8 = "save it as 'CSV UTF-8' (comma-separated) or plain UTF-8 text";

bool starts_with_bytes(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}


std::size_t line_of(std::string_view text, std::size_t offset) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n'))) ++line;
  }
  return line;
}

}  // namespace

void check_utf8_text(std::string_view text, const std::string& path) {
  if (starts_with_bytes(text, "\xFF\xFE") || starts_with_bytes(text, "\xFE\xFF")) {
    throw InputError(path, 0,
                     fmt::format("the file is UTF-16 text (it starts with a UTF-16 byte-order mark, as "
                                 "spreadsheets save 'Unicode text'): {}", kSaveAsUtf8));
  }
  if (const auto nul = text.find('\0'); nul != std::string_view::npos) {
    // UTF-16 without a byte-order mark has a NUL beside every ASCII letter.
    throw InputError(path, 0,
                     fmt::format("the file has NUL bytes (the first at byte {}), as UTF-16 text has, or it is "
                                 "not text at all: {}", nul + 1, kSaveAsUtf8));
  }
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t length = utf8_sequence_length(text, i);
    if (length > 0) {
      i += length;
      continue;
    }
    const auto bad = static_cast<unsigned char>(text[i]);
    throw InputError(path, line_of(text, i),
                     fmt::format("the file is not UTF-8: byte 0x{:02X} is not valid UTF-8 (it is probably "
                                 "Latin-1 or Windows-1252 text, as older spreadsheets save CSV): {}",
                                 bad, kSaveAsUtf8));
  }
}

std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < length; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return length;
}

}  // namespace agvsim
