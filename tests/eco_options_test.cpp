// eco's planner options, --time-weight and --plan-budget (sweep params
// time_weight, plan_budget; runner/planner_options.hpp): taken by every
// command that runs eco, refused for a policy that does not read them and for
// a bad value with the option's name, recorded in run_params, and kept apart
// in the reports: eco under other options is another policy row,
// "eco(time_weight=100)", never an average over unlike runs.
#include "agvsim/io/result_store.hpp"
#include "agvsim/runner/planner_options.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim::testing {
namespace {

using Rows = std::vector<std::vector<std::string>>;

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

// The planner options a run stored, in key order.
Rows planner_params(const ResultStore& store, int run_id) {
  return store.query("SELECT key, value FROM run_params WHERE run_id = ? AND key IN "
                     "('time_weight', 'plan_budget', 'policy_options') ORDER BY key",
                     {std::to_string(run_id)});
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

using EcoOptions = CliTest;

TEST_F(EcoOptions, SimulateRecordsTheOptionsEcoRanWithAndNamesTheRunByThoseOffItsDefaults) {
  const std::string db = quoted(path("runs.sqlite"));
  const CliRun plain = agvsim("simulate --policy eco --db " + db);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_TRUE(contains(plain.out, "policy eco | ")) << plain.out;
  const CliRun tuned = agvsim("simulate --policy eco --time-weight 100 --plan-budget 8 --db " + db);
  ASSERT_EQ(tuned.exit_code, 0) << tuned.err;
  EXPECT_TRUE(contains(tuned.out, "policy eco(time_weight=100,plan_budget=8) | ")) << tuned.out;

  const ResultStore store(path("runs.sqlite"));
  // The defaults are written out, so a query never has to know them.
  EXPECT_EQ(planner_params(store, 1), (Rows{{"plan_budget", "64"}, {"time_weight", "0"}}));
  EXPECT_EQ(planner_params(store, 2),
            (Rows{{"plan_budget", "8"}, {"policy_options", "time_weight=100,plan_budget=8"}, {"time_weight", "100"}}));
}

TEST_F(EcoOptions, AShiftRunTakesThemToo) {
  const CliRun run = agvsim("simulate --policy eco --orders-per-seed 60,0.25 --agvs 4 --time-weight 10 --db " +
                            quoted(path("runs.sqlite")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const ResultStore store(path("runs.sqlite"));
  EXPECT_EQ(planner_params(store, 1),
            (Rows{{"plan_budget", "64"}, {"policy_options", "time_weight=10"}, {"time_weight", "10"}}));
}

TEST_F(EcoOptions, APolicyThatDoesNotReadThemRefusesThemByName) {
  const CliRun weight = agvsim("simulate --policy reserve --time-weight 100");
  EXPECT_EQ(weight.exit_code, 2);
  EXPECT_TRUE(contains(weight.err, "--time-weight (time_weight) is an option of eco only; policy 'reserve' "
                                   "does not read it"))
      << weight.err;
  const CliRun budget = agvsim("simulate --policy shortest --plan-budget 8");
  EXPECT_EQ(budget.exit_code, 2);
  EXPECT_TRUE(contains(budget.err, "--plan-budget (plan_budget) is an option of eco only; policy 'shortest'"))
      << budget.err;
  // train runs only learners, so it has no planner options at all.
  const CliRun train = agvsim("train --policy qlearning --episodes 1 --time-weight 100");
  EXPECT_EQ(train.exit_code, 2);
  EXPECT_TRUE(contains(train.err, "--time-weight")) << train.err;
}

TEST_F(EcoOptions, BadValuesAreRefusedNamingTheOption) {
  const struct {
    const char* arguments;
    const char* message;
  } cases[] = {
      {"--time-weight -1", "--time-weight: '-1' is not >= 0"},
      {"--time-weight nan", "--time-weight: 'nan' is not a finite number"},
      {"--plan-budget -3", "--plan-budget: '-3' is negative"},
      {"--plan-budget 2.5", "--plan-budget"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.arguments);
    const CliRun run = agvsim(std::string("simulate --policy eco ") + c.arguments);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_TRUE(contains(run.err, c.message)) << run.err;
  }
}

TEST_F(EcoOptions, TheLibraryRefusesWhatTheCommandLineWould) {
  EXPECT_THROW(check_planner_options("eco", PlannerOptions{-1.0, std::nullopt}), std::invalid_argument);
  EXPECT_THROW(check_planner_options("reserve", PlannerOptions{std::nullopt, std::size_t{0}}), std::invalid_argument);
  EXPECT_NO_THROW(check_planner_options("eco", PlannerOptions{0.0, std::size_t{0}}));
  EXPECT_NO_THROW(check_planner_options("reserve", PlannerOptions{}));
}

TEST_F(EcoOptions, TwoTimeWeightsInOneStoreAreTwoPolicyRowsAndAnExplicitDefaultPoolsWithTheDefault) {
  const std::string db = quoted(path("runs.sqlite"));
  for (const char* options : {"", "--time-weight 0", "--time-weight 100"}) {
    const CliRun run = agvsim(std::string("simulate --policy eco ") + options + " --db " + db);
    ASSERT_EQ(run.exit_code, 0) << options << run.err;
  }
  const ResultStore store(path("runs.sqlite"));
  const Rows rows = store.query("SELECT policy, runs FROM policy_comparison ORDER BY policy");
  EXPECT_EQ(rows, (Rows{{"eco", "2"}, {"eco(time_weight=100)", "1"}}));
  // The rows are the runs they name: the time weight reached the planner.
  EXPECT_EQ(store.query("SELECT count(DISTINCT energy_mean_j) FROM policy_comparison"), (Rows{{"2"}}));
  EXPECT_EQ(store.query("SELECT policy, count(*) FROM task_results GROUP BY policy ORDER BY policy"),
            (Rows{{"eco", "60"}, {"eco(time_weight=100)", "30"}}));
  EXPECT_EQ(store.query("SELECT policy_a, policy_b FROM paired_comparison ORDER BY policy_a"),
            (Rows{{"eco", "eco(time_weight=100)"}, {"eco(time_weight=100)", "eco"}}));

  const CliRun report = agvsim("report --db " + db);
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_TRUE(contains(report.out, "\neco(time_weight=100) ")) << report.out;
  EXPECT_TRUE(contains(report.out, "\neco ")) << report.out;
}

TEST_F(EcoOptions, ExperimentRunsEcoAmongTheClassicalPoliciesAndGivesItTheOptions) {
  // The default list is every policy of the registry: eco is among them.
  const CliRun unknown = agvsim("experiment --policies teleport");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_TRUE(contains(unknown.err, "shortest, dstar-lite, reserve, eco)")) << unknown.err;

  const std::string db = quoted(path("runs.sqlite"));
  ASSERT_EQ(agvsim("simulate --policy eco --db " + db).exit_code, 0);
  const CliRun run = agvsim("experiment --policies reserve,eco --time-weight 100 --seeds 1 --db " + db);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(contains(run.out, "\neco(time_weight=100) ")) << run.out;
  EXPECT_TRUE(contains(run.out, "\nreserve ")) << run.out;

  const ResultStore store(path("runs.sqlite"));
  // reserve ran as ever: no planner options recorded for it.
  EXPECT_EQ(store.query("SELECT count(*) FROM run_params p JOIN runs r ON r.run_id = p.run_id "
                        "WHERE r.policy = 'reserve' AND p.key IN ('time_weight', 'plan_budget', 'policy_options')"),
            (Rows{{"0"}}));
  EXPECT_EQ(store.query("SELECT policy, runs FROM policy_comparison ORDER BY policy"),
            (Rows{{"eco", "1"}, {"eco(time_weight=100)", "1"}, {"reserve", "1"}}));

  const CliRun none_reads = agvsim("experiment --policies reserve,shortest --time-weight 100 --seeds 1");
  EXPECT_EQ(none_reads.exit_code, 2);
  EXPECT_TRUE(contains(none_reads.err, "--time-weight (time_weight) is an option of eco only")) << none_reads.err;
}

const std::string kSweepHeader = "job,layout,tasks,policy,seed,episodes,params\n";

std::string sweep_row(const std::string& job, const std::string& policy, const std::string& params) {
  return job + "," + kPaper + "," + kPaper + "/tasks.csv," + policy + ",1,," + params + "\n";
}

TEST_F(EcoOptions, ASweepRowStoresItsTimeWeightAndPlanBudget) {
  const std::string sweep = write("sweep.csv", kSweepHeader + sweep_row("plain", "eco", "") +
                                                   sweep_row("tuned", "eco", "time_weight=50;plan_budget=8"));
  const CliRun run = agvsim("sweep " + quoted(sweep) + " --db " + quoted(path("runs.sqlite")) + " --jobs 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const ResultStore store(path("runs.sqlite"));
  const Rows tuned = store.query("SELECT run_id FROM run_params WHERE key = 'sweep_job' AND value = 'tuned'");
  ASSERT_EQ(tuned.size(), 1U);
  EXPECT_EQ(planner_params(store, std::stoi(tuned[0][0])),
            (Rows{{"plan_budget", "8"}, {"policy_options", "time_weight=50,plan_budget=8"}, {"time_weight", "50"}}));
  EXPECT_EQ(store.query("SELECT policy FROM policy_comparison ORDER BY policy"),
            (Rows{{"eco"}, {"eco(time_weight=50,plan_budget=8)"}}));
}

TEST_F(EcoOptions, ASweepRefusesBadValuesAtOnceAndTheOptionsOnAnotherPolicyWhenTheRowRuns) {
  const std::string bad = write("bad.csv", kSweepHeader + sweep_row("a", "eco", "time_weight=-1") +
                                               sweep_row("b", "eco", "plan_budget=1.5"));
  const CliRun refused = agvsim("sweep " + quoted(bad) + " --db " + quoted(path("bad.sqlite")));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_TRUE(contains(refused.err, "params: time_weight='-1' is not a number >= 0")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "params: plan_budget='1.5' is not a whole number >= 0")) << refused.err;

  const std::string other = write("other.csv", kSweepHeader + sweep_row("r", "reserve", "time_weight=5"));
  const CliRun failed = agvsim("sweep " + quoted(other) + " --db " + quoted(path("other.sqlite")) + " --jobs 1");
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_TRUE(contains(failed.err, "job r failed: --time-weight (time_weight) is an option of eco only")) << failed.err;
}

}  // namespace
}  // namespace agvsim::testing
