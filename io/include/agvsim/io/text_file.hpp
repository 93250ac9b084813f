// Reading a whole input file into memory, refusing sizes that could exhaust it.
#pragma once

#include <cstddef>
#include <string>

namespace agvsim {

// The bytes of a regular file. Throws InputError (path as given) when the path
// does not exist, is not a regular file, cannot be read or exceeds max_bytes;
// the size is checked before anything is allocated.
std::string read_text_file(const std::string& path, std::size_t max_bytes);

}  // namespace agvsim
