// The results store under faults: a writer killed with SIGKILL mid-run, two
// processes writing one file at once, a file or folder it may not write, and
// a disk that fills up. Each fault ends in a consistent database holding
// whole runs only, or in a StoreError that says what went wrong.
#include "agvsim/core/simulation.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
constexpr uid_t kNobody = 65534;

// One run of the paper's scenario with its trace: thousands of event rows, so
// writing it takes long enough to be interrupted half-way.
struct PaperRun {
  Layout layout = load_layout(kPaper);
  std::vector<Task> tasks = load_tasks(kPaper + "/tasks.csv", layout);
  RunResult result;
  std::vector<TraceEvent> events;

  PaperRun() {
    auto policy = make_policy("dstar-lite", layout, 1);
    Simulation sim(layout, tasks, SimulationConfig{}, *policy);
    TraceRecorder trace;
    sim.add_observer(trace);
    result = sim.run();
    events = std::move(trace.events);
  }

  // Run `number` is told apart by its seed.
  std::int64_t write(ResultStore& store, std::uint64_t number) const {
    RunInfo info;
    info.policy = "dstar-lite";
    info.layout = kPaper;
    info.tasks_file = kPaper + "/tasks.csv";
    info.seed = number;
    info.energy_preset = "paper";
    info.scenario = "crash-safety";
    return store.write_run(info, result, layout, tasks, &events);
  }
};

class CrashSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_crash_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::permissions(dir_, fs::perms::all);  // unprivileged children write here too
  }
  void TearDown() override {
    std::error_code ignored;
    fs::permissions(dir_, fs::perms::owner_all, ignored);
    fs::remove_all(dir_, ignored);
  }
  std::string db_path() const { return (dir_ / "results.db").string(); }

  fs::path dir_;
  PaperRun run_;
};

// What SQLite itself says about the file, through a connection of its own.
std::string integrity_check(const std::string& path) {
  sqlite3* db = nullptr;
  std::string verdict = "cannot open";
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &statement, nullptr) == SQLITE_OK &&
        sqlite3_step(statement) == SQLITE_ROW) {
      verdict = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return verdict;
}

std::int64_t count(const ResultStore& store, const std::string& sql) {
  return std::stoll(store.query(sql).at(0).at(0));
}

// Every run in the store is whole: as many task, AGV and event rows as the
// run that was written, and no row belongs to a run that is not there.
void expect_only_whole_runs(const ResultStore& store, const PaperRun& run) {
  const auto runs = store.query("SELECT run_id FROM runs");
  for (const auto& row : runs) {
    const std::string& id = row.at(0);
    EXPECT_EQ(count(store, "SELECT count(*) FROM tasks WHERE run_id = " + id),
              static_cast<std::int64_t>(run.tasks.size()));
    EXPECT_EQ(count(store, "SELECT count(*) FROM agvs WHERE run_id = " + id),
              static_cast<std::int64_t>(run.result.agvs.size()));
    EXPECT_EQ(count(store, "SELECT count(*) FROM events WHERE run_id = " + id),
              static_cast<std::int64_t>(run.events.size()));
  }
  for (const char* table : {"run_params", "tasks", "agvs", "conflicts", "deadlocks", "events"}) {
    EXPECT_EQ(count(store, std::string("SELECT count(*) FROM ") + table +
                               " WHERE run_id NOT IN (SELECT run_id FROM runs)"),
              0)
        << table;
  }
}

// A child process that ends in _exit, never in the test's own teardown.
template <class Body>
pid_t fork_child(Body&& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int code = 1;
    try {
      code = body();
    } catch (...) {
      code = 2;
    }
    ::_exit(code);
  }
  return pid;
}

int exit_code_of(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST_F(CrashSafety, AWriterKilledMidRunLeavesEveryEarlierRunWholeAndNothingOfTheKilledOne) {
  std::mt19937 random(20'261'212);  // the moment of the kill: seeded, so a failure repeats
  const int committed_before_kill = std::uniform_int_distribution<int>(2, 5)(random);
  const int extra_delay_us = std::uniform_int_distribution<int>(0, 20'000)(random);

  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t writer = fork_child([&] {
    ::close(pipe_fds[0]);
    ResultStore store(db_path());
    for (std::uint64_t number = 0; number < 1000; ++number) {
      run_.write(store, number);
      const char committed = 'c';
      if (::write(pipe_fds[1], &committed, 1) != 1) return 3;
    }
    return 0;
  });
  ASSERT_GT(writer, 0);
  ::close(pipe_fds[1]);
  char byte = 0;
  int committed = 0;
  while (committed < committed_before_kill && ::read(pipe_fds[0], &byte, 1) == 1) ++committed;
  ::usleep(static_cast<useconds_t>(extra_delay_us));  // somewhere inside the next run's transaction
  ::kill(writer, SIGKILL);
  EXPECT_EQ(exit_code_of(writer), 128 + SIGKILL);
  ::close(pipe_fds[0]);
  ASSERT_EQ(committed, committed_before_kill);

  EXPECT_EQ(integrity_check(db_path()), "ok");
  ResultStore store(db_path());  // recovers the WAL the killed writer left
  const auto seeds = store.query("SELECT seed FROM runs ORDER BY run_id");
  ASSERT_GE(seeds.size(), static_cast<std::size_t>(committed_before_kill));
  // Runs 0, 1, ... in order: an acknowledged run is never lost, and the one
  // being written when the kill came is there whole or not at all.
  for (std::size_t i = 0; i < seeds.size(); ++i) EXPECT_EQ(seeds[i].at(0), std::to_string(i));
  EXPECT_LE(seeds.size(), static_cast<std::size_t>(committed_before_kill) + 1);
  expect_only_whole_runs(store, run_);
  // The store goes on taking runs after the crash.
  run_.write(store, 999);
  EXPECT_EQ(integrity_check(db_path()), "ok");
}

TEST_F(CrashSafety, TwoProcessesWritingOneFileAtOnceBothSucceed) {
  { const ResultStore schema(db_path()); }  // the schema exists before the race starts
  int go[2];
  ASSERT_EQ(::pipe(go), 0);
  constexpr std::uint64_t kRunsEach = 6;
  std::vector<pid_t> writers;
  for (std::uint64_t first : {std::uint64_t{0}, std::uint64_t{100}}) {
    writers.push_back(fork_child([&, first] {
      ::close(go[1]);
      char start = 0;
      if (::read(go[0], &start, 1) != 0) return 3;  // released together when the pipe closes
      ResultStore store(db_path());
      for (std::uint64_t i = 0; i < kRunsEach; ++i) run_.write(store, first + i);
      return 0;
    }));
  }
  ::close(go[0]);
  ::close(go[1]);  // go
  for (const pid_t writer : writers) EXPECT_EQ(exit_code_of(writer), 0);

  EXPECT_EQ(integrity_check(db_path()), "ok");
  ResultStore store(db_path());
  EXPECT_EQ(count(store, "SELECT count(*) FROM runs"), static_cast<std::int64_t>(2 * kRunsEach));
  EXPECT_EQ(count(store, "SELECT count(*) FROM runs WHERE seed < 100"),
            static_cast<std::int64_t>(kRunsEach));
  expect_only_whole_runs(store, run_);
}

// The message of the StoreError that opening (and writing) `path` throws,
// as a user without the right to write would see it: as root, the check is
// done in a child that gives up root first, since root may write anywhere.
std::optional<std::string> store_error_without_write_rights(const std::string& path,
                                                             const PaperRun& run) {
  int message_pipe[2];
  if (::pipe(message_pipe) != 0) return "pipe failed";
  const pid_t child = fork_child([&] {
    ::close(message_pipe[0]);
    if (::geteuid() == 0 && (::setgid(kNobody) != 0 || ::setuid(kNobody) != 0)) return 4;
    std::string message;
    try {
      ResultStore store(path);
      run.write(store, 1);
    } catch (const StoreError& error) {
      message = error.what();
    }
    if (message.empty()) return 5;  // nothing thrown
    return ::write(message_pipe[1], message.data(), message.size()) ==
                   static_cast<ssize_t>(message.size())
               ? 0
               : 3;
  });
  ::close(message_pipe[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(message_pipe[0], buffer, sizeof buffer)) > 0;) {
    message.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(message_pipe[0]);
  const int code = exit_code_of(child);
  if (code == 5) return std::nullopt;
  if (code != 0) return "child failed with code " + std::to_string(code);
  return message;
}

TEST_F(CrashSafety, AReadOnlyDatabaseFileGivesAStoreErrorNamingIt) {
  {
    ResultStore store(db_path());
    run_.write(store, 0);
  }
  fs::permissions(db_path(), fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  const auto message = store_error_without_write_rights(db_path(), run_);
  ASSERT_TRUE(message.has_value()) << "a read-only file was written";
  EXPECT_EQ(message->rfind(db_path() + ": ", 0), 0u) << *message;
  EXPECT_NE(message->find("read-only"), std::string::npos) << *message;
  fs::permissions(db_path(), fs::perms::owner_all);
  EXPECT_EQ(integrity_check(db_path()), "ok");
}

TEST_F(CrashSafety, ADatabaseInAReadOnlyFolderGivesAStoreErrorNamingTheFolder) {
  const fs::path folder = dir_ / "locked";
  fs::create_directories(folder);
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  const std::string path = (folder / "results.db").string();
  const auto message = store_error_without_write_rights(path, run_);
  ASSERT_TRUE(message.has_value()) << "a database was created in a read-only folder";
  EXPECT_EQ(message->rfind(path + ": ", 0), 0u) << *message;
  EXPECT_NE(message->find("is not writable"), std::string::npos) << *message;
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(CrashSafety, AFullDiskGivesAStoreErrorAndLeavesNothingOfTheRunBehind) {
  {
    ResultStore store(db_path());
    run_.write(store, 0);
  }
  int message_pipe[2];
  ASSERT_EQ(::pipe(message_pipe), 0);
  // RLIMIT_FSIZE makes every write past the limit fail with EFBIG, as on a
  // full disk, without root or a tiny file system; SIGXFSZ is ignored so the
  // write fails instead of killing the process.
  const pid_t writer = fork_child([&] {
    ::close(message_pipe[0]);
    ResultStore store(db_path());
    std::uintmax_t largest = fs::file_size(db_path());
    const std::string wal = db_path() + "-wal";
    if (fs::exists(wal)) largest = std::max(largest, fs::file_size(wal));
    ::signal(SIGXFSZ, SIG_IGN);
    const rlim_t limit = static_cast<rlim_t>(largest + 16 * 1024);
    const rlimit file_size{limit, limit};
    if (::setrlimit(RLIMIT_FSIZE, &file_size) != 0) return 4;
    try {
      for (std::uint64_t number = 1; number < 100; ++number) run_.write(store, number);
    } catch (const StoreError& error) {
      const std::string message = error.what();
      return ::write(message_pipe[1], message.data(), message.size()) > 0 ? 0 : 3;
    }
    return 5;  // 99 runs fitted into 16 KiB: the limit did not work
  });
  ::close(message_pipe[1]);
  std::string message(1024, '\0');
  const ssize_t n = ::read(message_pipe[0], message.data(), message.size());
  message.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  ::close(message_pipe[0]);
  ASSERT_EQ(exit_code_of(writer), 0) << message;

  EXPECT_EQ(message.rfind(db_path() + ": ", 0), 0u) << message;
  EXPECT_TRUE(message.find("disk is full") != std::string::npos ||
              message.find("disk I/O error") != std::string::npos)
      << message;
  EXPECT_EQ(integrity_check(db_path()), "ok");
  ResultStore store(db_path());
  const auto seeds = store.query("SELECT seed FROM runs ORDER BY run_id");
  ASSERT_FALSE(seeds.empty());
  for (std::size_t i = 0; i < seeds.size(); ++i) EXPECT_EQ(seeds[i].at(0), std::to_string(i));
  expect_only_whole_runs(store, run_);
}

}  // namespace
}  // namespace agvsim
