// Whole-file output that never leaves a half-written file behind, and never
// replaces what is not a regular file (docs/hardening.md, issue 18).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string_view>

namespace agvsim::cli {

// Where `path` leads:
// - "-": written to standard output;
// - an existing device, FIFO or socket, or anything under /dev or /proc
//   (/dev/stdout, /dev/null): opened and written through, no temporary, so
//   the reader of a FIFO gets the content and a device stays a device;
// - a symlink: followed; the file it names is replaced, the link is kept
//   (a link to nothing is refused);
// - a regular file or a new name: written to a temporary in the same folder,
//   then renamed over it (atomic within one file system), keeping an existing
//   file's permission bits.
// Throws std::runtime_error naming the path when anything fails; a temporary
// is removed.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Where a command prints its "wrote ..." line: stderr when the output itself
// goes to standard output (`-`, /dev/stdout), so the two never mix.
std::FILE* status_stream_for(const std::filesystem::path& output_path);

}  // namespace agvsim::cli
