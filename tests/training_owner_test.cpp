// A training run or a batch whose process was killed (issue 18, finding 4):
// nobody is left to set its status, so the report tells from the owner it
// recorded (pid, host) that it was interrupted instead of showing it
// `running` for ever. One check (io/process_owner.hpp) serves both.
#include "agvsim/io/process_owner.hpp"
#include "agvsim/io/result_store.hpp"
#include "support/cli_runner.hpp"
#include "support/store_tables.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace agvsim::testing {
namespace {

const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";

TEST(ProcessOwner, ARunningRowOfALiveOrUncheckableOwnerIsShownAsStored) {
  const ProcessOwner me = this_process();
  ASSERT_TRUE(me.pid && me.host);
  EXPECT_EQ(shown_status("running", me), "running");
  EXPECT_EQ(shown_status("running", {me.pid, std::string("another-host")}), "running");
  EXPECT_EQ(shown_status("running", {std::nullopt, me.host}), "running");  // a row of schema version 7
}

TEST(ProcessOwner, ARunningRowWhoseProcessIsGoneIsShownInterrupted) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);  // reaped: no process has its pid now
  const ProcessOwner gone{child, this_process().host};
  EXPECT_TRUE(owner_is_gone(gone));
  EXPECT_EQ(shown_status("running", gone), "running (process " + std::to_string(child) + " on " + *gone.host + " gone)");
  EXPECT_EQ(shown_status("completed", gone), "completed");
}

using TrainingOwner = CliTest;

TEST_F(TrainingOwner, ATrainKilledBySigkillIsListedAsInterrupted) {
  const std::string db = path("train.db");
  std::vector<std::string> args{AGVSIM_CLI_PATH, "train",   "--policy", "qlearning", "--episodes", "100000",
                                "--layout",      kTiny,     "--tasks",  kTiny + "/tasks.csv",   "--db", db};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, path("train.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t train = 0;
  ASSERT_EQ(posix_spawn(&train, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);

  // Killed once it has stored an episode (the listing shows runs with episodes).
  bool stored = false;
  for (int i = 0; i < 600 && !stored; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!std::filesystem::exists(db)) continue;
    try {
      stored = ResultStore(db, StoreAccess::read_only).query("SELECT count(*) FROM training_episodes") != Rows{{"0"}};
    } catch (const StoreError&) {
      // not created or migrated yet
    }
  }
  ASSERT_EQ(::kill(train, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(train, &status, 0), train);
  ASSERT_TRUE(stored) << read_text(path("train.err"));

  const ResultStore store(db);
  EXPECT_EQ(store.query("SELECT status, pid FROM training_runs"), (Rows{{"running", std::to_string(train)}}));
  const CliRun report = agvsim("report --db " + quoted(db) + " --section training_runs");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(report.out.find("running (process " + std::to_string(train) + " on " + *this_process().host + " gone)"),
            std::string::npos)
      << report.out;
}

TEST_F(TrainingOwner, AnExperimentKilledBySigkillIsLabelledAsABatchWhoseProcessIsGone) {
  const std::string db = path("experiment.db");
  const std::string paper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
  std::vector<std::string> args{AGVSIM_CLI_PATH, "experiment", "--policies", "shortest", "--seeds", "1000",
                                "--layout",      paper,        "--tasks",    paper + "/tasks.csv", "--db", db};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, path("experiment.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t experiment = 0;
  ASSERT_EQ(posix_spawn(&experiment, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  bool stored = false;
  for (int i = 0; i < 600 && !stored; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!std::filesystem::exists(db)) continue;
    try {
      stored = ResultStore(db, StoreAccess::read_only).query("SELECT count(*) FROM runs") != Rows{{"0"}};
    } catch (const StoreError&) {
      // not created or migrated yet
    }
  }
  ASSERT_EQ(::kill(experiment, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(experiment, &status, 0), experiment);
  ASSERT_TRUE(stored) << read_text(path("experiment.err"));

  EXPECT_EQ(ResultStore(db).query("SELECT status, pid FROM batches"), (Rows{{"running", std::to_string(experiment)}}));
  const CliRun report = agvsim("report --db " + quoted(db) + " --section policy_comparison --columns scenario");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_NE(report.out.find("(running (process " + std::to_string(experiment) + " on " + *this_process().host +
                            " gone) batch 1)"),
            std::string::npos)
      << report.out;
}

}  // namespace
}  // namespace agvsim::testing
