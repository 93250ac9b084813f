#include "agvsim/io/text_file.hpp"

#include "agvsim/io/input_error.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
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

}  // namespace agvsim
