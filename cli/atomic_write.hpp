// Whole-file output that never leaves a half-written file behind.
#pragma once

#include <filesystem>
#include <string_view>

namespace agvsim::cli {

// Writes to a temporary file in the same folder, then renames it over path
// (rename is atomic within one file system). Throws std::runtime_error naming
// the path when anything fails; the temporary file is removed.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace agvsim::cli
