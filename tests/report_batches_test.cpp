// Batches in the report views (docs/sql.md, "Report views"): runs of an
// experiment or sweep that did not complete (interrupted, failed, still
// running) are never pooled with other runs of their scenario; the views
// name the batch and the report labels the group with it.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/comparison_report.hpp"
#include "support/shift_hand_run.hpp"

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using testing::ShiftHandRun;
using testing::write_shift_hand_run;
using Rows = std::vector<std::vector<std::string>>;

class ReportBatchesTest : public ::testing::Test {
 protected:
  ReportBatchesTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_report_batches_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    store_.emplace((dir_ / "results.db").string());
  }
  ~ReportBatchesTest() override {
    store_.reset();
    fs::remove_all(dir_);
  }
  ResultStore& store() { return *store_; }

  // A batch of `kind` that ends with `status` ("running": not finished).
  std::int64_t batch(const std::string& status, const std::string& kind = "experiment") {
    const std::int64_t id = store().begin_batch(BatchInfo{kind, "paper", 4});
    if (status != "running") store().finish_batch(id, status);
    return id;
  }
  // A run of `policy` on `seed` for `energy_j`, in `batch_id` (none: simulate).
  void run(const std::string& policy, std::uint64_t seed, double energy_j, std::optional<std::int64_t> batch_id) {
    write_shift_hand_run(store(), {.policy = policy, .seed = seed, .energy_j = energy_j, .lead_s = {100.0, 200.0},
                                   .shift_s = std::nullopt, .scenario = "paper", .batch_id = batch_id});
  }
  std::string key8() { return store().query("SELECT substr(scenario_key, 1, 8) FROM runs LIMIT 1").at(0).at(0); }

  fs::path dir_;
  std::optional<ResultStore> store_;
};

TEST_F(ReportBatchesTest, AnInterruptedBatchIsAGroupOfItsOwnAndACompletedOneIsPooled) {
  const std::int64_t completed = batch("completed");
  const std::int64_t interrupted = batch("interrupted");
  run("A", 1, 1000.0, completed);
  run("A", 2, 1200.0, completed);
  run("A", 3, 1400.0, std::nullopt);  // simulate: pooled with the completed batch
  run("A", 1, 5000.0, interrupted);
  run("A", 2, 7000.0, interrupted);

  EXPECT_EQ(store().query("SELECT policy, runs, energy_mean_j, batch_id, batch_status FROM policy_comparison"),
            (Rows{{"A", "3", "1200", "", ""}, {"A", "2", "6000", std::to_string(interrupted), "interrupted"}}));

  const Table table = policy_comparison_table(store(), ReportFilter{});
  ASSERT_EQ(table.rows.size(), 2U);
  EXPECT_EQ(table.rows[0][1], fmt::format("paper [{}]", key8()));
  EXPECT_EQ(table.rows[1][1], fmt::format("paper [{}] (interrupted batch {})", key8(), interrupted));
  EXPECT_EQ(table.rows[1][6], "6.00");  // kJ: the interrupted batch's runs alone
}

TEST_F(ReportBatchesTest, FailedAndRunningBatchesAreEachApart) {
  const std::int64_t failed = batch("failed", "sweep");
  const std::int64_t running = batch("running", "sweep");
  run("A", 1, 1000.0, failed);
  run("A", 1, 2000.0, running);
  run("A", 1, 3000.0, std::nullopt);
  EXPECT_EQ(store().query("SELECT runs, energy_mean_j, batch_id, batch_status FROM policy_comparison"),
            (Rows{{"1", "3000", "", ""},
                  {"1", "1000", std::to_string(failed), "failed"},
                  {"1", "2000", std::to_string(running), "running"}}));
}

TEST_F(ReportBatchesTest, PairsStayInsideAnInterruptedBatch) {
  const std::int64_t completed = batch("completed");
  const std::int64_t interrupted = batch("interrupted");
  run("A", 1, 1000.0, completed);
  run("B", 1, 900.0, completed);
  run("A", 2, 1100.0, completed);
  run("B", 2, 1000.0, completed);
  // The interrupted batch ran A and B on seed 1 again, and B alone on seed 2.
  run("A", 1, 3000.0, interrupted);
  run("B", 1, 2000.0, interrupted);
  run("B", 2, 9000.0, interrupted);
  EXPECT_EQ(store().query("SELECT pairs, energy_diff_mean_j, batch_id, batch_status FROM paired_comparison "
                          "WHERE policy_a = 'A' AND policy_b = 'B'"),
            (Rows{{"2", "100", "", ""}, {"1", "1000", std::to_string(interrupted), "interrupted"}}));
  const Table table = paired_comparison_table(store(), ReportFilter{});
  ASSERT_EQ(table.rows.size(), 2U);
  EXPECT_EQ(table.rows[1][0], fmt::format("paper [{}] (interrupted batch {})", key8(), interrupted));
}

TEST_F(ReportBatchesTest, RunsOfTwoCompletedBatchesArePooled) {
  const std::int64_t first = batch("completed");
  const std::int64_t second = batch("completed", "sweep");
  run("A", 1, 1000.0, first);
  run("A", 2, 3000.0, second);
  EXPECT_EQ(store().query("SELECT runs, energy_mean_j, batch_id FROM policy_comparison"), (Rows{{"2", "2000", ""}}));
}

}  // namespace
}  // namespace agvsim
