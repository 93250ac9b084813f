#include "agvsim/io/atomic_file.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace agvsim {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, std::string_view reason) {
  throw OutputFileError(path.string(), std::string(reason));
}

std::optional<struct stat> stat_following_links(const fs::path& path) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) return std::nullopt;
  return status;
}

bool is_link(const fs::path& path) {
  struct stat status {};
  return ::lstat(path.c_str(), &status) == 0 && S_ISLNK(status.st_mode);
}

// Pseudo-file systems: renaming over /dev/null or /proc/self/fd/1 would
// replace the device or fail, never do what the user meant.
bool under_special_folder(const fs::path& path) {
  std::error_code ignored;
  const std::string absolute = fs::absolute(path, ignored).lexically_normal().string();
  return absolute.rfind("/dev/", 0) == 0 || absolute.rfind("/proc/", 0) == 0;
}

void write_all(int descriptor, const fs::path& path, std::string_view content) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t written = ::write(descriptor, content.data() + done, content.size() - done);
    if (written < 0 && errno == EINTR) continue;
    if (written < 0) fail(path, std::strerror(errno));
    done += static_cast<std::size_t>(written);
  }
}

void write_through(const fs::path& path, std::string_view content) {
  // No O_CREAT or O_TRUNC: the thing exists and is not a file to replace.
  const int descriptor = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (descriptor < 0) fail(path, std::strerror(errno));
  try {
    write_all(descriptor, path, content);
  } catch (...) {
    ::close(descriptor);
    throw;
  }
  if (::close(descriptor) != 0 && errno != EINTR) fail(path, std::strerror(errno));
}

// `target`'s folder exists (check_output_path).
void replace_regular_file(const fs::path& shown, const fs::path& target, std::string_view content,
                          std::optional<mode_t> mode) {
  const auto folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // The process id keeps two agvsim runs writing the same file from sharing a temporary.
  const auto temporary = folder / fmt::format(".{}.{}.partial", target.filename().string(), ::getpid());
  const auto remove_temporary = [&temporary] {
    std::error_code ignored;
    fs::remove(temporary, ignored);
  };
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (out) out.write(content.data(), static_cast<std::streamsize>(content.size()));
    if (!out.flush()) {
      const std::string reason = std::strerror(errno);
      remove_temporary();
      fail(shown, reason);
    }
  }
  if (mode) ::chmod(temporary.c_str(), *mode & 07777);  // best effort: the content matters more
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    remove_temporary();
    fail(shown, error.message());
  }
}

}  // namespace

OutputFileError::OutputFileError(std::string path, std::string reason)
    : std::runtime_error(fmt::format("cannot write {}: {}", path, reason)),
      path_(std::move(path)),
      reason_(std::move(reason)) {}

void check_output_path(const fs::path& path) {
  if (path == "-") return;
  const auto status = stat_following_links(path);
  if (status && S_ISDIR(status->st_mode)) fail(path, "it is a folder");
  if ((status && !S_ISREG(status->st_mode)) || under_special_folder(path)) return;
  if (is_link(path)) {
    if (!status) fail(path, "it is a symbolic link to nothing");
    return;  // it names an existing file, so its folder exists
  }
  const auto folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(folder)) fail(path, fmt::format("folder {} does not exist", folder.string()));
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  if (path == "-") {
    std::fflush(stdout);  // whatever was printed before comes first
    write_all(STDOUT_FILENO, "standard output", content);
    return;
  }
  check_output_path(path);
  const auto status = stat_following_links(path);
  if ((status && !S_ISREG(status->st_mode)) || under_special_folder(path)) {
    write_through(path, content);
    return;
  }
  if (is_link(path)) {
    std::error_code error;
    const fs::path target = fs::canonical(path, error);
    if (error) fail(path, error.message());
    replace_regular_file(path, target, content, status->st_mode);
    return;
  }
  replace_regular_file(path, path, content,
                       status ? std::optional<mode_t>(status->st_mode) : std::nullopt);
}

std::FILE* status_stream_for(const fs::path& output_path) {
  if (output_path == "-") return stderr;
  struct stat out_status {};
  const auto status = stat_following_links(output_path);
  if (status && ::fstat(STDOUT_FILENO, &out_status) == 0 && status->st_dev == out_status.st_dev &&
      status->st_ino == out_status.st_ino) {
    return stderr;
  }
  return stdout;
}

}  // namespace agvsim
