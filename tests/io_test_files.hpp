// Shared by the io tests: scratch folders for input files written by a test,
// and assertions on the diagnostics an InputError carries.
#pragma once

#include "agvsim/io/input_error.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace agvsim::test {

// A fresh folder under the system temp dir, named after the running test and
// the process so parallel test runs never share one; removed afterwards.
class ScratchFolder {
 public:
  ScratchFolder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::temp_directory_path() /
            ("agvsim-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  ~ScratchFolder() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;

  std::string path(const std::string& relative = "") const {
    return relative.empty() ? root_.string() : (root_ / relative).string();
  }
  // Writes the bytes as given (no newline translation) and returns the path.
  std::string write(const std::string& relative, const std::string& text) const {
    const auto file = root_ / relative;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file.string();
  }

 private:
  std::filesystem::path root_;
};

// The formatted diagnostics ("file:line: message") thrown by f; empty when f does not throw.
template <class F>
std::vector<std::string> diagnostics_of(F&& f) {
  std::vector<std::string> lines;
  try {
    f();
  } catch (const InputError& error) {
    for (const auto& d : error.diagnostics()) lines.push_back(format_diagnostic(d));
  }
  return lines;
}

// Some diagnostic starts with `prefix` (e.g. "dir/nodes.csv:3: ") and contains `phrase`.
inline ::testing::AssertionResult has_diagnostic(const std::vector<std::string>& lines,
                                                 const std::string& prefix,
                                                 const std::string& phrase) {
  for (const auto& line : lines) {
    if (line.rfind(prefix, 0) == 0 && line.find(phrase) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
  }
  auto failure = ::testing::AssertionFailure();
  failure << "no diagnostic starting with '" << prefix << "' and containing '" << phrase
          << "' among " << lines.size() << ":";
  for (const auto& line : lines) failure << "\n  " << line;
  return failure;
}

}  // namespace agvsim::test
