// `mpirun -np 2 agvsim sweep` (built only with MPI): the same result tables as
// a local sweep, a failing job recorded while the rest complete, a bad sweep
// file stopping every rank, and a rank that dies losing only its running job.
#include "agvsim/io/result_store.hpp"
#include "support/cli_runner.hpp"
#include "support/store_tables.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace agvsim::testing {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
const std::string kHeader = "job,layout,tasks,policy,seed,episodes,params\n";

std::string paper_row(const std::string& job, const std::string& policy, int seed, const std::string& episodes = "") {
  return job + "," + kPaper + "," + kPaper + "/tasks.csv," + policy + "," + std::to_string(seed) + "," + episodes +
         ",\n";
}

// OpenMPI refuses root unless told, and a CI machine may have fewer cores
// than ranks. Under the sanitize preset the ranks keep ASan's checks but not
// its leak check: OpenMPI keeps ~3,000 allocations until exit in plugins it
// has unloaded by then, which no suppression can name.
std::string mpirun(int ranks, const std::string& extra = "") {
  std::string command = std::string(AGVSIM_MPIEXEC) + " --oversubscribe";
  if (::geteuid() == 0) command += " --allow-run-as-root";
  if (const char* asan = std::getenv("ASAN_OPTIONS")) {
    command += " -x " + quoted(std::string("ASAN_OPTIONS=") + asan + ":detect_leaks=0");
  }
  return command + " " + extra + " -np " + std::to_string(ranks) + " " + quoted(AGVSIM_CLI_PATH);
}

// mpirun may swallow a rank's exit code (--enable-recovery), so a sanitizer
// report is looked for in the output too.
void expect_no_sanitizer_report(const CliRun& run) {
  EXPECT_EQ(run.err.find("Sanitizer"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("runtime error"), std::string::npos) << run.err;
}

using CliSweepMpi = CliTest;

TEST_F(CliSweepMpi, TwoRanksGiveTheSameTablesAsALocalSweepAndRecordTheFailingJob) {
  const std::string sweep =
      write("sweep.csv", kHeader + paper_row("short1", "shortest", 1) + paper_row("q", "qlearning", 4, "3") +
                             paper_row("dstar1", "dstar-lite", 1) + paper_row("nopolicy", "teleport", 1) +
                             paper_row("reserve2", "reserve", 2) + paper_row("short3", "shortest", 3));
  const CliRun local = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("local.sqlite")) + " --jobs 2");
  EXPECT_EQ(local.exit_code, 1) << local.err;  // the failing job
  const CliRun mpi = shell(mpirun(2) + " sweep " + quoted(sweep) + " --db " + quoted(path("mpi.sqlite")));
  EXPECT_NE(mpi.exit_code, 0) << mpi.err;
  EXPECT_NE(mpi.out.find("6 jobs: 5 completed, 1 failed; 5 runs merged"), std::string::npos) << mpi.out;
  EXPECT_NE(mpi.err.find(sweep + ":5: job nopolicy failed: unknown policy 'teleport'"), std::string::npos)
      << mpi.err;
  EXPECT_FALSE(std::filesystem::exists(path("mpi.sqlite.shards")));
  expect_no_sanitizer_report(mpi);

  const ResultStore a(path("local.sqlite")), b(path("mpi.sqlite"));
  EXPECT_EQ(b.query("SELECT run_id, policy, seed FROM runs ORDER BY run_id"),
            (Rows{{"1", "shortest", "1"}, {"2", "qlearning", "4"}, {"3", "dstar-lite", "1"},
                  {"4", "reserve", "2"}, {"5", "shortest", "3"}}));
  for (const char* table : kResultTables) {
    EXPECT_EQ(table_without_clock(a, table), table_without_clock(b, table)) << table;
  }
  EXPECT_EQ(b.query("SELECT job, status FROM sweep_jobs ORDER BY rowid"),
            (Rows{{"short1", "completed"}, {"q", "completed"}, {"dstar1", "completed"}, {"nopolicy", "failed"},
                  {"reserve2", "completed"}, {"short3", "completed"}}));
  // Both ranks ran jobs, so shards did travel from rank 1 to rank 0.
  EXPECT_EQ(b.query("SELECT count(DISTINCT worker), min(worker), max(worker) FROM sweep_jobs"),
            (Rows{{"2", "1", "2"}}));
}

TEST_F(CliSweepMpi, ABadSweepFileStopsEveryRankAndRunsNothing) {
  const std::string sweep = write("sweep.csv", kHeader + paper_row("a", "shortest", 1) + paper_row("a", "reserve", 2));
  const CliRun run = shell(mpirun(2) + " sweep " + quoted(sweep) + " --db " + quoted(path("out.sqlite")));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find(sweep + ":3: job 'a' already on line 2"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(path("out.sqlite")));
  expect_no_sanitizer_report(run);
}

// /proc files report size 0, so read_text (which sizes first) cannot read them.
std::string read_proc_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The processes of this test's sweep whose environment says they are `rank`:
// the rank itself and, while it runs a job, the job's forked process.
std::vector<pid_t> processes_of_rank(int rank, const std::string& db) {
  std::vector<pid_t> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmdline = read_proc_file(entry.path() / "cmdline");
    if (cmdline.find(db) == std::string::npos || cmdline.find("sweep") == std::string::npos) continue;
    const std::string environ = read_proc_file(entry.path() / "environ");
    if (environ.find("OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + '\0') == std::string::npos) continue;
    found.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return found;
}

TEST_F(CliSweepMpi, ARankThatDiesLosesOnlyItsRunningJob) {
  // Rank 0 takes the first job itself (seconds long, so that rank 1 asks for
  // work meanwhile even on a loaded machine) and hands the second, a longer
  // training, to rank 1, which is then killed with the job's process.
  const std::string sweep =
      write("sweep.csv", kHeader + paper_row("first", "maddpg", 1, "2") + paper_row("long", "maddpg", 2, "6") +
                             paper_row("dstar1", "dstar-lite", 1) + paper_row("reserve1", "reserve", 1));
  const std::string db = path("out.sqlite");
  std::optional<CliRun> run;
  std::thread sweep_thread([&] {
    run = shell(mpirun(2, "--enable-recovery") + " sweep " + quoted(sweep) + " --db " + quoted(db) +
                " --rank-timeout 3");
  });
  // Rank 1 and its job's process: two processes with rank 1's environment.
  std::vector<pid_t> rank1;
  for (int i = 0; i < 600 && rank1.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    rank1 = processes_of_rank(1, db);
  }
  // Killed whether found or not, so that a failure does not wait out the training.
  if (rank1.size() != 2) rank1 = processes_of_rank(1, db);
  for (const pid_t pid : rank1) ::kill(pid, SIGKILL);
  sweep_thread.join();
  ASSERT_EQ(rank1.size(), 2u) << "rank 1 never started its job";

  ASSERT_TRUE(run.has_value());
  expect_no_sanitizer_report(*run);
  EXPECT_NE(run->out.find("4 jobs: 3 completed, 1 failed; 3 runs merged"), std::string::npos) << run->out << run->err;
  EXPECT_NE(run->err.find(sweep + ":3: job long failed: rank 1 on host "), std::string::npos) << run->err;
  const ResultStore store(db);
  EXPECT_EQ(store.query("SELECT job, status, worker FROM sweep_jobs ORDER BY rowid"),
            (Rows{{"first", "completed", "1"}, {"long", "failed", "2"}, {"dstar1", "completed", "1"},
                  {"reserve1", "completed", "1"}}));
  EXPECT_EQ(store.query("SELECT policy, seed FROM runs ORDER BY run_id"),
            (Rows{{"maddpg", "1"}, {"dstar-lite", "1"}, {"reserve", "1"}}));
  // Nothing of the lost job: the one training run is the first job's.
  EXPECT_EQ(store.query("SELECT policy, seed, episodes FROM training_runs"), (Rows{{"maddpg", "1", "2"}}));
}

}  // namespace
}  // namespace agvsim::testing
