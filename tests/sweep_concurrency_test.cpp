// Sweeps that share an output (issue 18, finding 2): two sweeps into one OUT
// either both land whole or the second is refused, and a sweep killed with
// SIGKILL leaves no worker process behind.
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
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

extern char** environ;

namespace agvsim::testing {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
const std::string kHeader = "job,layout,tasks,policy,seed,episodes,params\n";

std::string rows_of(const std::string& prefix, const std::string& policy, int jobs, const std::string& episodes = "",
                    const std::string& params = "") {
  std::string text = kHeader;
  for (int j = 1; j <= jobs; ++j) {
    text += prefix + std::to_string(j) + "," + kPaper + "," + kPaper + "/tasks.csv," + policy + "," +
            std::to_string(j) + "," + episodes + "," + params + "\n";
  }
  return text;
}

using SweepConcurrency = CliTest;

// How many times each job of a sweep has a run in OUT.
std::vector<std::string> job_runs(const std::string& db, const std::string& prefix) {
  std::vector<std::string> jobs;
  for (const auto& row : ResultStore(db).query("SELECT p.value FROM run_params p WHERE p.key = 'sweep_job' AND "
                                                "p.value LIKE '" + prefix + "%' ORDER BY p.value")) {
    jobs.push_back(row.at(0));
  }
  return jobs;
}

TEST_F(SweepConcurrency, TwoSweepsIntoOneOutLandWholeOrTheSecondIsRefused) {
  const std::string shortest = write("a.csv", rows_of("a", "shortest", 3));
  const std::string reserve = write("b.csv", rows_of("b", "reserve", 3));
  const std::vector<std::string> expect_a{"a1", "a2", "a3"}, expect_b{"b1", "b2", "b3"};
  int refused = 0, both = 0;
  for (int round = 0; round < 20; ++round) {
    const std::string out = path("out" + std::to_string(round) + ".sqlite");
    const auto sweep = [&](const std::string& file, const std::string& name) {
      return "(" + quoted(AGVSIM_CLI_PATH) + " sweep " + quoted(file) + " --db " + quoted(out) + " --jobs 2 >" +
             quoted(path(name + ".out")) + " 2>" + quoted(path(name + ".err")) + "; echo $? >" +
             quoted(path(name + ".rc")) + ")";
    };
    ASSERT_EQ(shell(sweep(shortest, "a") + " & " + sweep(reserve, "b") + " & wait").exit_code, 0);
    int refused_here = 0;
    for (const auto& [name, expected] : {std::pair{std::string("a"), expect_a}, std::pair{std::string("b"), expect_b}}) {
      const std::string rc = read_text(path(name + ".rc"));
      const std::string err = read_text(path(name + ".err"));
      const std::vector<std::string> present = job_runs(out, name);
      if (rc == "0\n") {
        EXPECT_EQ(present, expected) << "round " << round << " sweep " << name << ": " << err;
      } else {
        ++refused_here;
        EXPECT_EQ(rc, "1\n") << err;
        EXPECT_NE(err.find(out + " is being written by another sweep or merge ("), std::string::npos)
            << "round " << round << ": " << err;
        EXPECT_TRUE(present.empty()) << "round " << round;
      }
    }
    EXPECT_LE(refused_here, 1) << "round " << round;
    refused += refused_here;
    both += refused_here == 0;
    // No scratch folder is left behind by a sweep that completed or was refused.
    for (const auto& entry : std::filesystem::directory_iterator(scratch())) {
      EXPECT_EQ(entry.path().filename().string().find(".sweep-"), std::string::npos) << entry.path();
    }
  }
  std::cout << "20 rounds: " << both << " with both sweeps merged whole, " << refused
            << " with the second refused\n";
}

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') children.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return children;
}

bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z';
}

TEST_F(SweepConcurrency, KilledSweepLeavesNoWorkerAndItsShardsAreNotReused) {
  // Learner jobs long enough to be killed while they train.
  const std::string sweep = write("slow.csv", rows_of("q", "qlearning", 2, "400", "max_sim_time=1200"));
  const std::string out = path("out.sqlite");
  std::vector<std::string> args{AGVSIM_CLI_PATH, "sweep", sweep, "--db", out, "--jobs", "2"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 2, path("slow.err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t sweep_pid = 0;
  ASSERT_EQ(posix_spawn(&sweep_pid, argv[0], &files, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);

  std::vector<pid_t> workers;
  for (int i = 0; i < 200 && workers.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    workers = children_of(sweep_pid);
  }
  ASSERT_EQ(workers.size(), 2U) << read_text(path("slow.err"));
  ASSERT_EQ(::kill(sweep_pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(sweep_pid, &status, 0), sweep_pid);
  for (const pid_t worker : workers) {
    bool gone = false;
    for (int i = 0; i < 100 && !gone; ++i) {
      gone = !alive(worker);
      if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_TRUE(gone) << "worker " << worker << " outlived its sweep";
    if (!gone) ::kill(worker, SIGKILL);
  }

  // The next sweep into OUT is not refused (the lock died with its holder),
  // names the folder the killed one left, and merges only its own runs.
  const std::string quick = write("quick.csv", rows_of("s", "shortest", 2));
  const CliRun next = agvsim("sweep " + quoted(quick) + " --db " + quoted(out) + " --jobs 2");
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_NE(next.err.find("holds the shards of a sweep into " + out + " that did not finish"), std::string::npos)
      << next.err;
  EXPECT_EQ(ResultStore(out).query("SELECT count(*) FROM runs"), (Rows{{"2"}}));
  EXPECT_EQ(job_runs(out, "s"), (std::vector<std::string>{"s1", "s2"}));
}

}  // namespace
}  // namespace agvsim::testing
