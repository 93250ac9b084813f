// `agvsim sweep` and `agvsim merge` end to end: results that do not depend on
// the number of workers, failing jobs recorded while the rest complete, and
// shards merged with remapped ids.
#include "agvsim/io/result_store.hpp"
#include "support/cli_runner.hpp"
#include "support/store_tables.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

namespace agvsim::testing {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

std::string paper_row(const std::string& job, const std::string& policy, int seed) {
  return job + "," + kPaper + "," + kPaper + "/tasks.csv," + policy + "," + std::to_string(seed) + ",,\n";
}

const std::string kHeader = "job,layout,tasks,policy,seed,episodes,params\n";

using CliSweep = CliTest;

TEST_F(CliSweep, OneAndTwoWorkersGiveTheSameResultTables) {
  const std::string sweep = write("sweep.csv", kHeader + paper_row("short1", "shortest", 1) +
                                                   paper_row("short2", "shortest", 2) +
                                                   paper_row("dstar1", "dstar-lite", 1) +
                                                   paper_row("reserve1", "reserve", 1));
  const CliRun one = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("one.sqlite")) + " --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CliRun two = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("two.sqlite")) + " --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(one.out.find("4 jobs: 4 completed, 0 failed; 4 runs merged"), std::string::npos) << one.out;
  EXPECT_NE(two.err.find("sweep: 4/4 done, 0 running, 0 failed"), std::string::npos) << two.err;
  EXPECT_FALSE(std::filesystem::exists(path("two.sqlite.shards")));  // the scratch folder is gone

  const ResultStore a(path("one.sqlite")), b(path("two.sqlite"));
  EXPECT_EQ(a.query("SELECT run_id, policy, seed FROM runs ORDER BY run_id"),
            (Rows{{"1", "shortest", "1"}, {"2", "shortest", "2"}, {"3", "dstar-lite", "1"}, {"4", "reserve", "1"}}));
  EXPECT_EQ(a.query("SELECT count(*) FROM tasks"), (Rows{{"120"}}));  // 30 tasks per run
  for (const char* table : kResultTables) {
    EXPECT_EQ(table_without_clock(a, table), table_without_clock(b, table)) << table;
  }
  EXPECT_EQ(b.query("SELECT job, status, error FROM sweep_jobs ORDER BY rowid"),
            (Rows{{"short1", "completed", ""}, {"short2", "completed", ""}, {"dstar1", "completed", ""},
                  {"reserve1", "completed", ""}}));
  EXPECT_EQ(b.query("SELECT count(*) FROM sweep_jobs WHERE worker NOT IN (1, 2)"), (Rows{{"0"}}));
}

TEST_F(CliSweep, AFailingJobIsRecordedWithItsErrorAndTheOthersComplete) {
  const std::string sweep =
      write("sweep.csv", kHeader + paper_row("good1", "shortest", 1) +
                             "nolayout," + path("no-such-layout") + "," + kPaper + "/tasks.csv,shortest,1,,\n" +
                             paper_row("nopolicy", "teleport", 1) + paper_row("good2", "reserve", 3));
  const CliRun run = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("out.sqlite")) + " --jobs 2");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find(sweep + ":3: job nolayout failed: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(sweep + ":4: job nopolicy failed: unknown policy 'teleport'"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("4 jobs: 2 completed, 2 failed; 2 runs merged"), std::string::npos) << run.out;

  const ResultStore store(path("out.sqlite"));
  EXPECT_EQ(store.query("SELECT policy, seed, status FROM runs ORDER BY run_id"),
            (Rows{{"shortest", "1", "completed"}, {"reserve", "3", "completed"}}));
  const Rows jobs = store.query("SELECT job, status, error <> '' FROM sweep_jobs ORDER BY rowid");
  EXPECT_EQ(jobs, (Rows{{"good1", "completed", "0"}, {"nolayout", "failed", "1"}, {"nopolicy", "failed", "1"},
                        {"good2", "completed", "0"}}));
  EXPECT_EQ(store.query("SELECT error LIKE '%no-such-layout%' FROM sweep_jobs WHERE job = 'nolayout'"), (Rows{{"1"}}));
}

TEST_F(CliSweep, ALearnerIsTrainedThenEvaluatedAndItsRunNamesItsTrainingRun) {
  const std::string sweep = write("sweep.csv", kHeader + "q," + kPaper + "," + kPaper +
                                                   "/tasks.csv,qlearning,5,3,epsilon=0.2;max_sim_time=300\n");
  const CliRun run = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("out.sqlite")) + " --jobs 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const ResultStore store(path("out.sqlite"));
  EXPECT_EQ(store.query("SELECT id, policy, seed, episodes, status, (SELECT count(*) FROM training_episodes "
                        "WHERE run = id) FROM training_runs"),
            (Rows{{"1", "qlearning", "5", "3", "completed", "3"}}));
  EXPECT_EQ(store.query("SELECT key, value FROM run_params WHERE key IN ('training_run', 'episodes', 'epsilon', "
                        "'sweep_job') ORDER BY key"),
            (Rows{{"episodes", "3"}, {"epsilon", "0.2"}, {"sweep_job", "q"}, {"training_run", "1"}}));
}

TEST_F(CliSweep, ABadSweepFileNamesItsLineAndRunsNothing) {
  const std::string sweep = write("sweep.csv", kHeader + paper_row("a", "shortest", 1) + paper_row("a", "reserve", 2));
  const CliRun run = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("out.sqlite")));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(sweep + ":3: job 'a' already on line 2"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(path("out.sqlite")));
}

TEST_F(CliSweep, MergeRemapsTheIdsOfEachStore) {
  const std::string sweep = write("sweep.csv", kHeader + paper_row("s", "shortest", 1) + paper_row("r", "reserve", 1));
  ASSERT_EQ(agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("a.sqlite")) + " --jobs 1").exit_code, 0);
  ASSERT_EQ(agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("b.sqlite")) + " --jobs 2").exit_code, 0);
  const CliRun run = agvsim("merge " + quoted(path("all.sqlite")) + " " + quoted(path("a.sqlite")) + " " +
                            quoted(path("b.sqlite")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("merged 4 runs and 0 training runs from 2 stores"), std::string::npos) << run.out;
  const ResultStore all(path("all.sqlite"));
  EXPECT_EQ(all.query("SELECT run_id, policy FROM runs ORDER BY run_id"),
            (Rows{{"1", "shortest"}, {"2", "reserve"}, {"3", "shortest"}, {"4", "reserve"}}));
  EXPECT_EQ(all.query("SELECT run_id, count(*) FROM tasks GROUP BY run_id ORDER BY run_id"),
            (Rows{{"1", "30"}, {"2", "30"}, {"3", "30"}, {"4", "30"}}));
  EXPECT_EQ(all.query("SELECT count(*) FROM sweep_jobs"), (Rows{{"4"}}));
  EXPECT_EQ(agvsim("merge " + quoted(path("all.sqlite")) + " " + quoted(path("missing.sqlite"))).exit_code, 1);
}

TEST_F(CliSweep, MergingTheSameStoreTwiceCopiesItsRunsOnce) {
  // Issue 18: merge of one shard twice duplicated its runs.
  const std::string sweep = write("sweep.csv", kHeader + paper_row("s", "shortest", 1) + paper_row("r", "reserve", 1));
  ASSERT_EQ(agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("a.sqlite")) + " --jobs 1").exit_code, 0);
  std::filesystem::copy_file(path("a.sqlite"), path("copy.sqlite"));
  const CliRun run = agvsim("merge " + quoted(path("all.sqlite")) + " " + quoted(path("a.sqlite")) + " " +
                            quoted(path("a.sqlite")) + " " + quoted(path("copy.sqlite")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("merged 2 runs"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find(path("copy.sqlite") + ": skipped, its content (hash "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("was merged already from " + path("a.sqlite")), std::string::npos) << run.err;
  const CliRun again = agvsim("merge " + quoted(path("all.sqlite")) + " " + quoted(path("a.sqlite")));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  const ResultStore all(path("all.sqlite"));
  EXPECT_EQ(all.query("SELECT count(*) FROM runs"), (Rows{{"2"}}));
  // a.sqlite itself, and the two shards its sweep merged into it.
  EXPECT_EQ(all.query("SELECT count(*) FROM merged_stores"), (Rows{{"3"}}));

  // A merged store holding a store the output has already is refused whole.
  ASSERT_EQ(agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("b.sqlite")) + " --jobs 1").exit_code, 0);
  ASSERT_EQ(agvsim("merge " + quoted(path("other.sqlite")) + " " + quoted(path("a.sqlite")) + " " +
                   quoted(path("b.sqlite")))
                .exit_code,
            0);
  const CliRun nested = agvsim("merge " + quoted(path("all.sqlite")) + " " + quoted(path("other.sqlite")));
  EXPECT_EQ(nested.exit_code, 1);
  EXPECT_NE(nested.err.find("merging it would copy them twice"), std::string::npos) << nested.err;
  EXPECT_EQ(ResultStore(path("all.sqlite")).query("SELECT count(*) FROM runs"), (Rows{{"2"}}));
}

}  // namespace
}  // namespace agvsim::testing
