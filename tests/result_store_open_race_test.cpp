// Processes that open one new store at the same moment (two sweeps, two
// `simulate --db` into one file) all get it: none is refused because another
// was creating it (CI saw "cannot switch to the WAL journal: database is locked").
#include "agvsim/io/result_store.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;

TEST(ResultStoreOpen, ProcessesCreatingOneStoreAtOnceAllSucceed) {
  const fs::path dir = fs::temp_directory_path() / ("agvsim_open_race_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  constexpr int kRounds = 40;
  constexpr int kProcesses = 8;
  constexpr int kOpensPerProcess = 10;
  int failures = 0;
  std::string first_error;
  for (int round = 0; round < kRounds; ++round) {
    const std::string db = (dir / ("round" + std::to_string(round) + ".sqlite")).string();
    const std::string error_file = db + ".error";
    // The children wait on a pipe the parent closes, so they open together.
    int start[2];
    ASSERT_EQ(::pipe(start), 0);
    std::vector<pid_t> children;
    for (int p = 0; p < kProcesses; ++p) {
      const pid_t pid = ::fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        ::close(start[1]);
        char byte = 0;
        (void)!::read(start[0], &byte, 1);
        int code = 0;
        try {
          // Opened and closed again and again: closing the last connection
          // checkpoints and removes the log while the others open.
          for (int again = 0; again < kOpensPerProcess; ++again) const ResultStore store(db);
        } catch (const std::exception& e) {
          std::ofstream(error_file, std::ios::app) << e.what() << "\n";
          code = 1;
        }
        _exit(code);
      }
      children.push_back(pid);
    }
    ::close(start[0]);
    ::close(start[1]);
    for (const pid_t pid : children) {
      int status = 0;
      ASSERT_EQ(::waitpid(pid, &status, 0), pid);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
    }
    if (first_error.empty() && fs::exists(error_file)) {
      std::ifstream in(error_file);
      std::getline(in, first_error);
    }
    // The store every process opened is one whole store.
    EXPECT_NO_THROW(ResultStore(db, StoreAccess::read_only).query("SELECT COUNT(*) FROM runs")) << db;
  }
  fs::remove_all(dir);
  EXPECT_EQ(failures, 0) << "first error: " << first_error;
}

}  // namespace
}  // namespace agvsim
