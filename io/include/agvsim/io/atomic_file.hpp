// Whole-file output that never leaves a half-written file behind and never
// replaces what is not a regular file (docs/hardening.md, issues 16 and 18):
// the one rule for every file agvsim writes (maps, reports, exports, trained
// models), in io so that the model writer below cli follows it too.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace agvsim {

// What could not be written, and why; what() is "cannot write PATH: REASON".
class OutputFileError : public std::runtime_error {
 public:
  OutputFileError(std::string path, std::string reason);
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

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
// Throws OutputFileError when anything fails; a temporary is removed.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

// Throws the OutputFileError write_file_atomically would throw before it
// writes anything (a folder, a link to nothing, a missing parent folder), so
// a command can refuse its output path before hours of work, not after.
void check_output_path(const std::filesystem::path& path);

// Where a command prints its "wrote ..." line: stderr when the output itself
// goes to standard output (`-`, /dev/stdout), so the two never mix.
std::FILE* status_stream_for(const std::filesystem::path& output_path);

}  // namespace agvsim
