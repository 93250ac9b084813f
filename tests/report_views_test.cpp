// The report views of the results store (docs/sql.md, "Views") and the
// report tables over them, on hand-made runs whose answers are computed
// here by hand.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "agvsim/core/student_t.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/comparison_report.hpp"
#include "support/report_store.hpp"

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using testing::hand_run;
using testing::HandRun;
using testing::write_hand_run;
using testing::write_hand_training;
using Rows = std::vector<std::vector<std::string>>;

class ReportViewsTest : public ::testing::Test {
 protected:
  ReportViewsTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_report_views_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~ReportViewsTest() override { fs::remove_all(dir_); }
  std::string db_path() const { return (dir_ / "results.db").string(); }

  fs::path dir_;
};

double number(const std::string& cell) { return std::stod(cell); }

// Column `name` of the only row `sql` returns.
std::string only_value(const ResultStore& store, const std::string& sql) {
  const Rows rows = store.query(sql);
  EXPECT_EQ(rows.size(), 1U) << sql;
  return rows.empty() || rows[0].empty() ? std::string() : rows[0][0];
}

TEST_F(ReportViewsTest, EveryStoreHasTheViewsAndTheStudentTable) {
  const ResultStore store(db_path());
  EXPECT_EQ(
      store.query("SELECT name FROM sqlite_schema WHERE type = 'view' ORDER BY name"),
      (Rows{{"paired_comparison"},
            {"policy_comparison"},
            {"shift_kpis"},
            {"task_results"},
            {"training_curves"},
            {"training_evaluation_curves"}}));
  EXPECT_EQ(only_value(store, "SELECT count(*) FROM student_t"), "200");
  for (const int df : {1, 2, 30, 31, 120, 200}) {
    EXPECT_DOUBLE_EQ(number(only_value(store, "SELECT t975 FROM student_t WHERE df = " + std::to_string(df))),
                     student_t_975(static_cast<std::size_t>(df)));
  }
}

TEST_F(ReportViewsTest, ReopeningAStoreKeepsOneCopyOfEachView) {
  { const ResultStore first(db_path()); }
  const ResultStore again(db_path());
  EXPECT_EQ(only_value(again, "SELECT count(*) FROM sqlite_schema WHERE type = 'view'"), "6");
  EXPECT_EQ(only_value(again, "SELECT count(*) FROM student_t"), "200");
}

TEST_F(ReportViewsTest, PolicyComparisonGivesMeanSampleSdAndStudentTHalfWidth) {
  ResultStore store(db_path());
  // Energies 10, 12, 14 J: mean 12, sd sqrt((4 + 0 + 4) / 2) = 2, CI t(2) * 2 / sqrt(3).
  // Two tasks each: 5, 6, 7 J per task, mean 6, sd 1. Lower bound 5 J: ratios 2, 2.4, 2.8.
  write_hand_run(store, hand_run("A", 1, 10.0, 2, [](HandRun& r) {
                   r.lower_bound_j = 5.0;
                   r.vertex_conflicts = 3;
                   r.deadlocks = 1;
                 }));
  write_hand_run(store, hand_run("A", 2, 12.0, 2, [](HandRun& r) {
                   r.lower_bound_j = 5.0;
                   r.makespan_s = 110.0;
                 }));
  write_hand_run(store, hand_run("A", 3, 14.0, 2, [](HandRun& r) {
                   r.lower_bound_j = 5.0;
                   r.makespan_s = 120.0;
                   r.deadlocks = 2;
                 }));
  write_hand_run(store, hand_run("B", 1, 20.0, 0, [](HandRun& r) { r.lower_bound_j = 10.0; }));

  const Rows a = store.query(
      "SELECT runs, seeds, tasks_completed_mean, energy_mean_j, energy_sd_j, energy_ci95_j, energy_per_task_runs, "
      "energy_per_task_mean_j, energy_per_task_sd_j, energy_per_task_ci95_j, makespan_mean_s, lead_mean_s, "
      "conflicts_vertex_mean, deadlocks_mean, energy_ratio_mean, dispatcher "
      "FROM policy_comparison WHERE policy = 'A' AND scenario = 'paper'");
  ASSERT_EQ(a.size(), 1U);
  const auto& r = a[0];
  EXPECT_EQ(r[0], "3");
  EXPECT_EQ(r[1], "3");
  EXPECT_DOUBLE_EQ(number(r[2]), 2.0);
  EXPECT_DOUBLE_EQ(number(r[3]), 12.0);
  EXPECT_DOUBLE_EQ(number(r[4]), 2.0);
  EXPECT_DOUBLE_EQ(number(r[5]), 4.303 * 2.0 / std::sqrt(3.0));
  EXPECT_EQ(r[6], "3");
  EXPECT_DOUBLE_EQ(number(r[7]), 6.0);
  EXPECT_DOUBLE_EQ(number(r[8]), 1.0);
  EXPECT_DOUBLE_EQ(number(r[9]), 4.303 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(number(r[10]), 110.0);
  // The task is released at 5 s and completed at the makespan: leads 95, 105, 115.
  EXPECT_DOUBLE_EQ(number(r[11]), 105.0);
  EXPECT_DOUBLE_EQ(number(r[12]), 1.0);
  EXPECT_DOUBLE_EQ(number(r[13]), 1.0);
  EXPECT_DOUBLE_EQ(number(r[14]), 2.4);
  EXPECT_EQ(r[15], "fixed");

  // One run: a mean but no spread; no completed task: no energy per task, no lead time, and
  // no energy ratio (a run that did none of its tasks is not comparable with their bound).
  EXPECT_EQ(store.query("SELECT runs, energy_mean_j, energy_sd_j, energy_ci95_j, energy_per_task_runs, "
                        "energy_per_task_mean_j, lead_mean_s, energy_ratio_mean FROM policy_comparison "
                        "WHERE policy = 'B'"),
            (Rows{{"1", "20", "", "", "0", "", "", ""}}));
}

TEST_F(ReportViewsTest, PolicyComparisonKeepsScenariosApart) {
  ResultStore store(db_path());
  write_hand_run(store, hand_run("A", 1, 10.0, 1));
  write_hand_run(store, hand_run("A", 1, 30.0, 1, [](HandRun& r) { r.scenario = "sweep"; }));
  EXPECT_EQ(store.query("SELECT scenario, runs, energy_mean_j FROM policy_comparison ORDER BY scenario"),
            (Rows{{"paper", "1", "10"}, {"sweep", "1", "30"}}));
}

TEST_F(ReportViewsTest, PairedComparisonDiffersOnEqualSeedsOnly) {
  ResultStore store(db_path());
  // A - B on seeds 1, 2, 3: energy 1, 2, 0 J (mean 1, sd 1); tasks 1, 0, 0 (mean 1/3, sd sqrt(1/3)).
  write_hand_run(store, hand_run("A", 1, 10.0, 2));
  write_hand_run(store, hand_run("A", 2, 12.0, 2));
  write_hand_run(store, hand_run("A", 3, 14.0, 2));
  write_hand_run(store, hand_run("B", 1, 9.0, 1));
  write_hand_run(store, hand_run("B", 2, 10.0, 2));
  write_hand_run(store, hand_run("B", 3, 14.0, 2));
  write_hand_run(store, hand_run("B", 4, 99.0, 2));  // no A on seed 4: not a pair
  write_hand_run(store, hand_run("C", 1, 50.0, 2,
                                 [](HandRun& r) { r.scenario = "other"; }));  // another scenario: no pair with A or B

  const Rows ab = store.query(
      "SELECT pairs, energy_diff_mean_j, energy_diff_sd_j, energy_diff_ci95_j, tasks_diff_mean, tasks_diff_sd, "
      "tasks_diff_ci95 FROM paired_comparison WHERE policy_a = 'A' AND policy_b = 'B'");
  ASSERT_EQ(ab.size(), 1U);
  EXPECT_EQ(ab[0][0], "3");
  EXPECT_DOUBLE_EQ(number(ab[0][1]), 1.0);
  EXPECT_DOUBLE_EQ(number(ab[0][2]), 1.0);
  EXPECT_DOUBLE_EQ(number(ab[0][3]), 4.303 / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(number(ab[0][4]), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(number(ab[0][5]), std::sqrt(1.0 / 3.0));
  EXPECT_DOUBLE_EQ(number(ab[0][6]), 4.303 * std::sqrt(1.0 / 3.0) / std::sqrt(3.0));

  // Both orders are rows; the reverse differs in sign only.
  const Rows ba = store.query(
      "SELECT pairs, energy_diff_mean_j, energy_diff_sd_j FROM paired_comparison WHERE policy_a = 'B' AND policy_b = "
      "'A'");
  ASSERT_EQ(ba.size(), 1U);
  EXPECT_EQ(ba[0][0], "3");
  EXPECT_DOUBLE_EQ(number(ba[0][1]), -1.0);
  EXPECT_DOUBLE_EQ(number(ba[0][2]), 1.0);
  EXPECT_EQ(only_value(store, "SELECT count(*) FROM paired_comparison"), "2");
}

TEST_F(ReportViewsTest, PairedComparisonAveragesRepeatedRunsOfASeed) {
  ResultStore store(db_path());
  write_hand_run(store, hand_run("A", 1, 10.0, 1));
  write_hand_run(store, hand_run("A", 1, 20.0, 1));  // seed 1 twice: its member is 15
  write_hand_run(store, hand_run("B", 1, 5.0, 1));
  EXPECT_EQ(store.query("SELECT pairs, energy_diff_mean_j, energy_diff_sd_j FROM paired_comparison "
                        "WHERE policy_a = 'A'"),
            (Rows{{"1", "10", ""}}));
}

TEST_F(ReportViewsTest, TaskResultsHasOneRowPerTaskAndRunWithItsLeadTime) {
  ResultStore store(db_path());
  const auto first = write_hand_run(store, hand_run("A", 7, 10.0, 1, [](HandRun& r) { r.makespan_s = 45.0; }));
  const auto second = write_hand_run(store, hand_run("B", 8, 12.0, 0));
  EXPECT_EQ(store.query("SELECT run_id, policy, seed, task_id, type, agv, load, unload, release_s, complete_s, "
                        "lead_s, energy_j, distance_m, refused FROM task_results ORDER BY run_id"),
            (Rows{{std::to_string(first), "A", "7", "T1", "delivered", "1", "R1", "D1", "5", "45", "40", "10", "4", ""},
                  {std::to_string(second), "B", "8", "T1", "delivered", "1", "R1", "D1", "5", "", "", "12", "4", ""}}));
}

TEST_F(ReportViewsTest, TrainingCurvesAverageTheLastTenEpisodes) {
  ResultStore store(db_path());
  std::vector<double> rewards;
  for (int e = 0; e < 12; ++e) rewards.push_back(static_cast<double>(e));
  const auto id = write_hand_training(store, "qlearning", 3, rewards);
  write_hand_training(store, "maddpg", 4, {100.0, 200.0});  // its own window

  const Rows rows = store.query(
      "SELECT episode, reward, reward_avg10, policy, seed, epsilon, energy_j, "
      "tasks_completed FROM training_curves WHERE training_run = ?1 ORDER BY episode",
      {std::to_string(id)});
  ASSERT_EQ(rows.size(), 12U);
  EXPECT_DOUBLE_EQ(number(rows[0][2]), 0.0);
  EXPECT_DOUBLE_EQ(number(rows[3][2]), 1.5);   // (0 + 1 + 2 + 3) / 4
  EXPECT_DOUBLE_EQ(number(rows[9][2]), 4.5);   // 0..9
  EXPECT_DOUBLE_EQ(number(rows[11][2]), 6.5);  // 2..11
  EXPECT_EQ(rows[11][3], "qlearning");
  EXPECT_EQ(rows[11][4], "3");
  EXPECT_EQ(rows[11][5], "0.1");
  EXPECT_EQ(rows[11][6], "12000");
  EXPECT_EQ(rows[11][7], "11");
  EXPECT_EQ(store.query("SELECT episode, reward_avg10 FROM training_curves WHERE policy = 'maddpg' ORDER BY episode"),
            (Rows{{"0", "100"}, {"1", "150"}}));
}

TEST_F(ReportViewsTest, TrainingEvaluationCurvesGiveEachRunsEvaluationsAndTheOneItKept) {
  ResultStore store(db_path());
  const auto kept = write_hand_training(store, "qlearning", 3, {1.0});
  const auto unkept = write_hand_training(store, "maddpg", 4, {1.0});  // e.g. interrupted: none kept
  for (const auto run : {kept, unkept}) {
    for (const std::size_t after : {0U, 5U}) {
      TrainingEvaluationRow row;
      row.after_episodes = after;
      row.tasks_completed = after / 5 + static_cast<std::size_t>(run);
      row.energy_j = 100.0 * static_cast<double>(after + 1);
      row.status = "completed";
      row.best = true;
      store.write_training_evaluation(run, row);
    }
  }
  store.set_training_best(kept, 5);
  EXPECT_EQ(store.query("SELECT training_run, policy, seed, epsilon, after_episodes, tasks_completed, energy_j, "
                        "best, kept FROM training_evaluation_curves ORDER BY training_run, after_episodes"),
            (Rows{{std::to_string(kept), "qlearning", "3", "0.1", "0", "1", "100", "1", "0"},
                  {std::to_string(kept), "qlearning", "3", "0.1", "5", "2", "600", "1", "1"},
                  {std::to_string(unkept), "maddpg", "4", "0.1", "0", "2", "100", "1", "0"},
                  {std::to_string(unkept), "maddpg", "4", "0.1", "5", "3", "600", "1", "0"}}));
}

// Policy names a user may well type, and ones that would break pasted SQL.
const std::vector<std::string> kHostileNames{
    "it's", "a;b", "x -- y", "' OR 1=1 --", "plain", "\"quoted\"", "'); DROP TABLE runs; --"};

TEST_F(ReportViewsTest, PolicyFiltersMatchNamesExactlyWhateverTheyHold) {
  ResultStore store(db_path());
  for (std::size_t i = 0; i < kHostileNames.size(); ++i) {
    write_hand_run(store, hand_run(kHostileNames[i], 1, 10.0 * static_cast<double>(i + 1), 1));
  }
  const auto policies = [&store](std::vector<std::string> names) {
    std::vector<std::string> shown;
    for (const auto& row : policy_comparison_table(store, ReportFilter{std::move(names), {}, {}, {}}).rows) {
      shown.push_back(row[0]);
    }
    return shown;
  };
  EXPECT_EQ(policies({"' OR 1=1 --"}), (std::vector<std::string>{"' OR 1=1 --"}));
  EXPECT_EQ(policies({"it's", "a;b"}), (std::vector<std::string>{"a;b", "it's"}));
  EXPECT_EQ(policies({"x -- y"}), (std::vector<std::string>{"x -- y"}));
  EXPECT_EQ(policies({"'); DROP TABLE runs; --"}), (std::vector<std::string>{"'); DROP TABLE runs; --"}));
  EXPECT_TRUE(policies({"' OR '1'='1"}).empty());
  EXPECT_TRUE(policies({"PLAIN"}).empty());  // exact, case and all
  EXPECT_EQ(policies({}).size(), kHostileNames.size());
  EXPECT_EQ(only_value(store, "SELECT count(*) FROM runs"), std::to_string(kHostileNames.size()));

  // Paired rows only between selected policies.
  const Table paired = paired_comparison_table(store, ReportFilter{{"it's", "' OR 1=1 --"}, {}, {}, {}});
  ASSERT_EQ(paired.rows.size(), 1U);
  EXPECT_EQ(paired.rows[0][2], "' OR 1=1 --");
  EXPECT_EQ(paired.rows[0][3], "it's");
  EXPECT_EQ(paired.rows[0][4], "1");
  EXPECT_EQ(paired.rows[0][5], "0.03");  // 40 J - 10 J, in kJ
}

TEST_F(ReportViewsTest, RunFiltersSelectExactlyTheseRuns) {
  ResultStore store(db_path());
  const auto a1 = write_hand_run(store, hand_run("A", 1, 10000.0, 1));
  write_hand_run(store, hand_run("A", 2, 14000.0, 1));
  const auto b1 = write_hand_run(store, hand_run("B", 1, 20000.0, 1));
  const Table both = policy_comparison_table(store, ReportFilter{{}, {a1, b1}, {}, {}});
  ASSERT_EQ(both.rows.size(), 2U);
  EXPECT_EQ(both.rows[0][0], "A");
  EXPECT_EQ(both.rows[0][3], "1");      // runs
  EXPECT_EQ(both.rows[0][6], "10.00");  // energy kJ of run a1 alone
  EXPECT_EQ(both.rows[1][0], "B");
  // Policy and run filters together: both must hold.
  const Table only_b = policy_comparison_table(store, ReportFilter{{"B"}, {a1, b1}, {}, {}});
  ASSERT_EQ(only_b.rows.size(), 1U);
  EXPECT_EQ(only_b.rows[0][0], "B");
  EXPECT_TRUE(policy_comparison_table(store, ReportFilter{{"A"}, {b1}, {}, {}}).rows.empty());
  EXPECT_TRUE(policy_comparison_table(store, ReportFilter{{}, {b1 + 100}, {}, {}}).rows.empty());
}

TEST_F(ReportViewsTest, TrainingSummaryFollowsPolicyAndRunFilters) {
  ResultStore store(db_path());
  const auto hostile = write_hand_training(store, "' OR 1=1 --", 1, {1.0, 2.0, 3.0});
  const auto plain = write_hand_training(store, "qlearning", 2, {10.0, 20.0});
  const auto evaluation = write_hand_run(store, hand_run("qlearning", 2, 5.0, 1, [plain](HandRun& r) {
                                           r.params = {{"training_run", std::to_string(plain)}};
                                         }));
  const auto by_policy = training_summary_table(store, ReportFilter{{"' OR 1=1 --"}, {}, {}, {}});
  ASSERT_EQ(by_policy.rows.size(), 1U);
  // training_run, policy, seed, epsilon, episodes, reward_first10, reward_last10, last_energy_kj, last_tasks, status
  EXPECT_EQ(by_policy.rows[0], (std::vector<std::string>{std::to_string(hostile), "' OR 1=1 --", "1", "0.1", "3",
                                                         "2.00", "2.00", "3.00", "2", "completed"}));
  const auto by_run = training_summary_table(store, ReportFilter{{}, {evaluation}, {}, {}});
  ASSERT_EQ(by_run.rows.size(), 1U);
  EXPECT_EQ(by_run.rows[0][0], std::to_string(plain));
  EXPECT_EQ(training_summary_table(store, ReportFilter{}).rows.size(), 2U);
}

TEST_F(ReportViewsTest, ShiftTableHoldsOnlyRunsWithAShift) {
  ResultStore store(db_path());
  write_hand_run(store, hand_run("A", 1, 10.0, 1));
  const auto shift = write_hand_run(store, hand_run("A", 2, 7200.0, 1, [](HandRun& r) {
                                      r.scenario = "shift";
                                      r.shift_s = 3600.0;
                                    }));
  const Table table = shift_kpis_table(store, ReportFilter{});
  ASSERT_EQ(table.rows.size(), 1U);
  EXPECT_EQ(table.rows[0][0], std::to_string(shift));
  EXPECT_EQ(table.rows[0][7], "1.0");     // one order in a 1 h shift
  EXPECT_EQ(table.rows[0][11], "7.200");  // kJ per order
}

}  // namespace
}  // namespace agvsim

namespace agvsim {
namespace {

TEST(ReportViewsVariants, EpsMaddpgRunsOfEachExplorationRateAreComparedApart) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("agvsim-views-eps-" + std::to_string(::getpid()) + ".sqlite")).string();
  std::filesystem::remove(path);
  {
    ResultStore store(path);
    for (const auto& [eps, energy] : {std::pair{"0.01", 10.0}, std::pair{"0.1", 30.0}}) {
      for (std::uint64_t seed : {1, 2}) {
        write_hand_run(store, testing::hand_run("eps-maddpg", seed, energy + static_cast<double>(seed), 1,
                                                [&](testing::HandRun& r) { r.params = {{"epsilon", eps}}; }));
      }
    }
    write_hand_run(store, testing::hand_run("maddpg", 1, 50.0, 1, [](testing::HandRun& r) {
                     r.params = {{"epsilon", "0.1"}};  // maddpg's own epsilon does not split it
                   }));
    EXPECT_EQ(store.query("SELECT policy, runs, energy_mean_j FROM policy_comparison ORDER BY policy"),
              (std::vector<std::vector<std::string>>{
                  {"eps-maddpg eps=0.01", "2", "11.5"}, {"eps-maddpg eps=0.1", "2", "31.5"}, {"maddpg", "1", "50"}}));
    EXPECT_EQ(store.query("SELECT policy_a, policy_b, pairs, energy_diff_mean_j FROM paired_comparison "
                          "WHERE policy_a = 'eps-maddpg eps=0.01' AND policy_b = 'eps-maddpg eps=0.1'"),
              (std::vector<std::vector<std::string>>{{"eps-maddpg eps=0.01", "eps-maddpg eps=0.1", "2", "-20"}}));
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace agvsim
