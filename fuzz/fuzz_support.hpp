// Shared by the fuzz targets: the fuzzer's bytes become files in a scratch
// folder (the readers take paths, not text), and any exception other than the
// readers' documented InputError ends the program so libFuzzer records it.
#pragma once

#include "agvsim/io/input_error.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim::fuzz {

inline std::string_view bytes_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// One folder per fuzzing process (libFuzzer's -jobs/-workers run several).
inline std::filesystem::path scratch_folder() {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("agvsim-fuzz-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  return folder;
}

inline std::string write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

// The parts of an input separated by NUL bytes: one input holds several files.
inline std::vector<std::string_view> split_at_nul(std::string_view bytes, std::size_t max_parts) {
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < max_parts) {
    const std::size_t nul = bytes.find('\0');
    if (nul == std::string_view::npos) break;
    parts.push_back(bytes.substr(0, nul));
    bytes.remove_prefix(nul + 1);
  }
  parts.push_back(bytes);
  return parts;
}

// Runs the reader; a clean InputError is the expected way to refuse an input.
template <class Read>
void expect_input_error_at_most(Read&& read) {
  try {
    read();
  } catch (const InputError& error) {
    if (error.diagnostics().empty()) {
      std::fputs("InputError without a diagnostic\n", stderr);
      std::abort();
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "undocumented exception: %s\n", error.what());
    std::abort();
  }
}

}  // namespace agvsim::fuzz
