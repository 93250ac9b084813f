// Running the built `agvsim` program from a test, as a user would: a scratch
// folder per test, exit code and both output streams captured.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace agvsim::testing {

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string text(in ? static_cast<std::size_t>(in.tellg()) : 0, '\0');
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

inline std::string quoted(const std::string& text) { return "'" + text + "'"; }

// A fixture with a scratch folder per test, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  CliTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    scratch_ = std::filesystem::temp_directory_path() /
               ("agvsim-cli-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
                std::to_string(::getpid()));
    std::filesystem::remove_all(scratch_);
    std::filesystem::create_directories(scratch_);
  }
  ~CliTest() override {
    std::error_code ignored;
    std::filesystem::remove_all(scratch_, ignored);
  }

  // Runs `agvsim ARGUMENTS` (arguments as a shell would split them).
  CliRun agvsim(const std::string& arguments) const { return shell(quoted(AGVSIM_CLI_PATH) + " " + arguments); }

  // Runs a shell command line, e.g. agvsim under mpirun.
  CliRun shell(const std::string& command_line) const {
    const auto out = scratch_ / "stdout.txt", err = scratch_ / "stderr.txt";
    const std::string command = command_line + " >" + quoted(out.string()) + " 2>" + quoted(err.string());
    const int status = std::system(command.c_str());
    CliRun run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = read_text(out);
    run.err = read_text(err);
    return run;
  }

  // Writes `text` to the scratch file `name`; returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }

  const std::filesystem::path& scratch() const { return scratch_; }
  std::string path(const std::string& name) const { return (scratch_ / name).string(); }

 private:
  std::filesystem::path scratch_;
};

}  // namespace agvsim::testing
