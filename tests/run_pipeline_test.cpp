// The one run pipeline (runner/): every command runs a RunSpec the same way,
// so a sweep row and the simulate command of the same settings store the
// same rows; a seed says what it changes; a generated shift per seed is one
// scenario across its seeds; batches keep their runs together.
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/store_merge.hpp"
#include "agvsim/policies/learning/kernels.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/runner/run_pipeline.hpp"
#include "support/cli_runner.hpp"
#include "support/store_tables.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace agvsim::testing {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

RunSpec paper_spec(const std::string& policy, std::uint64_t seed = 1) {
  RunSpec spec;
  spec.layout = kPaper;
  spec.tasks = kPaper + "/tasks.csv";
  spec.policy = policy;
  spec.seed = seed;
  return spec;
}

// Every column of runs but the clock and the batch; every parameter but the sweep's job id.
Rows run_row(const ResultStore& store) {
  std::string columns;
  for (const auto& row : store.query("SELECT name FROM pragma_table_info('runs') ORDER BY cid")) {
    const std::string& c = row[0];
    if (c == "created_at" || c == "wall_s" || c == "batch_id") continue;
    columns += (columns.empty() ? "" : ", ") + ("\"" + c + "\"");
  }
  return store.query("SELECT " + columns + " FROM runs");
}

using RunPipelineCli = CliTest;

TEST_F(RunPipelineCli, SweepAndSimulateOfOneRowWriteIdenticalRows) {
  const std::string sweep =
      write("sweep.csv", "job,layout,tasks,orders,policy,dispatcher,seed,episodes,params\n"
                         "shift," + kPaper + ",," + kPaper + "/orders.csv,reserve,fifo-nearest,3,,agvs=12;mtbf_h=2;"
                         "hours=1\n");
  const CliRun swept = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("sweep.sqlite")) + " --jobs 1");
  ASSERT_EQ(swept.exit_code, 0) << swept.err;
  const CliRun simulated =
      agvsim("simulate --layout " + quoted(kPaper) + " --orders " + quoted(kPaper + "/orders.csv") +
             " --policy reserve --dispatch fifo-nearest --seed 3 --agvs 12 --mtbf-h 2 --hours 1 --db " +
             quoted(path("simulate.sqlite")));
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;

  const ResultStore a(path("sweep.sqlite")), b(path("simulate.sqlite"));
  ASSERT_EQ(a.query("SELECT count(*) FROM runs"), (Rows{{"1"}}));
  EXPECT_EQ(run_row(a), run_row(b));
  const std::string params = "SELECT key, value FROM run_params WHERE key <> 'sweep_job' ORDER BY key";
  EXPECT_EQ(a.query(params), b.query(params));
  EXPECT_EQ(a.query("SELECT value FROM run_params WHERE key = 'seed_changes'"), (Rows{{"breakdowns"}}));
  EXPECT_EQ(a.query("SELECT value FROM run_params WHERE key = 'checked'"), (Rows{{"0 violations"}}));
  for (const char* table : {"tasks", "agvs", "conflicts", "agv_states", "charges", "breakdowns", "battery_samples"}) {
    EXPECT_EQ(table_without_clock(a, table), table_without_clock(b, table)) << table;
  }
  // The sweep's run belongs to its batch; simulate's to none.
  EXPECT_EQ(a.query("SELECT r.batch_id, b.kind, b.status, b.planned_runs FROM runs r JOIN batches b USING (batch_id)"),
            (Rows{{"1", "sweep", "completed", "1"}}));
  EXPECT_EQ(b.query("SELECT batch_id FROM runs"), (Rows{{""}}));
}

TEST(RunSpec, SaysWhatASeedChanges) {
  EXPECT_EQ(seed_changes(paper_spec("reserve")), "nothing");
  RunSpec breakdowns = paper_spec("shortest");
  breakdowns.shift.mtbf_h = 4.0;
  EXPECT_EQ(seed_changes(breakdowns), "breakdowns");
  RunSpec generated = paper_spec("dstar-lite");
  generated.tasks.clear();
  generated.orders_per_seed = OrdersPerSeed{60.0, 1.0};
  EXPECT_EQ(seed_changes(generated), "orders");
  RunSpec trained = paper_spec("qlearning");
  trained.training.episodes = 2;
  EXPECT_EQ(seed_changes(trained), "training, exploration");
  EXPECT_EQ(seed_changes(paper_spec("qlearning")), "nothing");  // untrained and greedy
  // eco's neighbourhood search draws from the seed: its seeds are not one outcome.
  EXPECT_EQ(seed_changes(paper_spec("eco")), "planning search");
}

// A network's kernels differ per x86-64 level (speed, last bits of a sum),
// so a MADDPG run records the one it used; a planner has none to record.
TEST(RunPipeline, RecordsTheKernelLevelOfANetworkLearnerOnly) {
  const auto value_of = [](const RunInfo& info, const std::string& key) -> std::optional<std::string> {
    for (const auto& [k, v] : info.params) {
      if (k == key) return v;
    }
    return std::nullopt;
  };
  for (const char* learner : {"maddpg", "eps-maddpg"}) {
    const PreparedRun run = prepare(paper_spec(learner));
    EXPECT_EQ(value_of(run.info, "kernel_isa"), std::string(learning::kernels::selected().name)) << learner;
  }
  EXPECT_EQ(value_of(prepare(paper_spec("qlearning")).info, "kernel_isa"), std::nullopt);
  EXPECT_EQ(value_of(prepare(paper_spec("reserve")).info, "kernel_isa"), std::nullopt);
}

TEST(RunPipeline, APreparedRunMayMoveBeforeItRuns) {
  PreparedRun first = prepare(paper_spec("reserve"));
  PreparedRun moved = std::move(first);  // the policy's layout must not move with it
  const ExecutedRun run = execute(moved, nullptr);
  EXPECT_EQ(run.result.tasks_completed, 30U);
  EXPECT_TRUE(run.violations.empty());
  EXPECT_TRUE(finished(run));
}

TEST(RunPipeline, RefusesASpecThatContradictsItself) {
  RunSpec model_for_planner = paper_spec("shortest");
  model_for_planner.model = "q.model";
  EXPECT_THROW((void)prepare(model_for_planner), std::invalid_argument);
  RunSpec training_a_planner = paper_spec("reserve");
  training_a_planner.training.episodes = 3;
  EXPECT_THROW((void)prepare(training_a_planner), std::invalid_argument);
  RunSpec two_sources = paper_spec("reserve");
  two_sources.orders = kPaper + "/orders.csv";
  EXPECT_THROW((void)prepare(two_sources), std::invalid_argument);
  EXPECT_THROW((void)prepare(paper_spec("teleport")), std::invalid_argument);
}

TEST_F(RunPipelineCli, OrdersPerSeedAreOneScenarioWithDifferentOrders) {
  ResultStore store(path("generated.sqlite"));
  for (const std::uint64_t seed : {1U, 2U}) {
    RunSpec spec = paper_spec("shortest", seed);
    spec.tasks.clear();
    spec.orders_per_seed = OrdersPerSeed{40.0, 0.5};
    PreparedRun prepared = prepare(spec);
    (void)execute(prepared, &store);
  }
  EXPECT_EQ(store.query("SELECT count(DISTINCT scenario_key), count(DISTINCT tasks_file) FROM runs"),
            (Rows{{"1", "1"}}));
  // Named and as long as generated: half an hour, not rounded up to the hour.
  EXPECT_EQ(store.query("SELECT DISTINCT scenario, shift_s FROM runs"),
            (Rows{{"paper/orders-per-seed:40:0.5", "1800"}}));
  // The orders differ: not the same first release, or not as many.
  EXPECT_EQ(store.query("SELECT count(*) FROM (SELECT DISTINCT tasks, (SELECT min(release_s) FROM tasks t "
                        "WHERE t.run_id = runs.run_id AND t.release_s > 0) FROM runs)"),
            (Rows{{"2"}}));
  EXPECT_EQ(store.query("SELECT DISTINCT value FROM run_params WHERE key = 'seed_changes'"), (Rows{{"orders"}}));
}

TEST_F(RunPipelineCli, MergedShardsJoinTheBatchTheyAreMergedInto) {
  {
    ResultStore shard(path("shard.sqlite"));
    PreparedRun prepared = prepare(paper_spec("shortest"));
    (void)execute(prepared, &shard);
  }
  std::int64_t batch = 0;
  {
    ResultStore out(path("out.sqlite"));
    batch = out.begin_batch(BatchInfo{"sweep", "s.csv", 1});
  }
  (void)merge_stores(path("out.sqlite"), {path("shard.sqlite")}, batch);
  ResultStore out(path("out.sqlite"));
  out.finish_batch(batch, "interrupted");
  EXPECT_EQ(out.query("SELECT r.batch_id, b.status FROM runs r JOIN batches b USING (batch_id)"),
            (Rows{{std::to_string(batch), "interrupted"}}));
  EXPECT_THROW(out.finish_batch(batch + 7, "completed"), StoreError);
}

TEST(PolicyRegistry, EveryRowBuildsItsPolicyAndSaysWhetherItLearns) {
  const Layout layout = prepare(paper_spec("shortest")).scenario->layout;
  for (const PolicyInfo& p : list_policies()) {
    EXPECT_EQ(find_policy(p.name), find_policy(p.name));
    EXPECT_EQ(is_learning_policy(p.name), p.learns) << p.name;
    EXPECT_NE(make_policy(p.name, layout, 1), nullptr) << p.name;
    EXPECT_FALSE(p.summary.empty());
  }
  EXPECT_EQ(find_policy("teleport"), nullptr);
  EXPECT_NE(policy_names_text().find("reserve"), std::string::npos);
  EXPECT_EQ(learning_policy_names_text(), "qlearning, maddpg, eps-maddpg");
}

}  // namespace
}  // namespace agvsim::testing
