// The shift comparisons of the report views (docs/sql.md, "Report views"):
// the shift KPIs of policy_comparison and the paired differences of
// paired_comparison, checked against means, sample sds and Student-t
// intervals computed here from hand-made runs; and batches that did not
// complete, which the views never pool with other runs.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "agvsim/core/student_t.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/comparison_report.hpp"
#include "support/shift_hand_run.hpp"

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using testing::ShiftHandRun;
using testing::write_shift_hand_run;
using Rows = std::vector<std::vector<std::string>>;

class ShiftComparisonViewsTest : public ::testing::Test {
 protected:
  ShiftComparisonViewsTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_shift_comparison_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    store_.emplace((dir_ / "results.db").string());
  }
  ~ShiftComparisonViewsTest() override {
    store_.reset();
    fs::remove_all(dir_);
  }
  ResultStore& store() { return *store_; }

  fs::path dir_;
  std::optional<ResultStore> store_;
};

double number(const std::string& cell) { return std::stod(cell); }

// The hand computation the views must agree with: mean, sample sd (n - 1)
// and the Student-t 95% half-width t(0.975, n - 1) * sd / sqrt(n).
struct Spread {
  double mean;
  double sd;
  double ci95;
};

Spread spread_of(const std::vector<double>& values) {
  const double n = static_cast<double>(values.size());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double squares = 0.0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  const double sd = std::sqrt(squares / (n - 1.0));
  return {mean, sd, student_t_975(values.size() - 1) * sd / std::sqrt(n)};
}

// Checks columns <name>_runs, _mean<unit>, _sd<unit>, _ci95<unit>, _outcomes of one row.
void expect_spread(ResultStore& store, const std::string& where, const std::string& name, const std::string& unit,
                   const std::vector<double>& values, std::size_t outcomes) {
  const Rows rows = store.query(fmt::format("SELECT {0}_runs, {0}_mean{1}, {0}_sd{1}, {0}_ci95{1}, {0}_outcomes "
                                            "FROM policy_comparison WHERE {2}",
                                            name, unit, where));
  ASSERT_EQ(rows.size(), 1U) << where;
  const Spread expected = spread_of(values);
  EXPECT_EQ(rows[0][0], std::to_string(values.size())) << name;
  EXPECT_NEAR(number(rows[0][1]), expected.mean, 1e-9) << name;
  EXPECT_NEAR(number(rows[0][2]), expected.sd, 1e-9) << name;
  EXPECT_NEAR(number(rows[0][3]), expected.ci95, 1e-9) << name;
  EXPECT_EQ(rows[0][4], std::to_string(outcomes)) << name;
}

// Policy A over three seeds of a one-hour shift, one AGV:
//   seed 1: leads 100, 300 s; 2000 J; moving 1000, loaded 800, servicing 200, blocked 400 s
//   seed 2: leads 200, 400, 600 s; 4500 J; moving 1200, loaded 1200, servicing 300 s
//   seed 3: lead 50 s; 800 J; moving 500, loaded 300, servicing 100, blocked 900 s
void write_policy_a(ResultStore& store) {
  write_shift_hand_run(store, {.seed = 1, .energy_j = 2000.0, .lead_s = {100.0, 300.0}, .moving_s = 1000.0,
                               .loaded_s = 800.0, .servicing_s = 200.0, .blocked_s = 400.0});
  write_shift_hand_run(store, {.seed = 2, .energy_j = 4500.0, .lead_s = {200.0, 400.0, 600.0}, .moving_s = 1200.0,
                               .loaded_s = 1200.0, .servicing_s = 300.0});
  write_shift_hand_run(store, {.seed = 3, .energy_j = 800.0, .lead_s = {50.0}, .moving_s = 500.0, .loaded_s = 300.0,
                               .servicing_s = 100.0, .blocked_s = 900.0});
}

TEST_F(ShiftComparisonViewsTest, ShiftKpisHaveMeanSampleSdAndStudentTHalfWidthPerGroup) {
  write_policy_a(store());
  const std::string a = "policy = 'A'";
  expect_spread(store(), a, "orders_per_hour", "", {2.0, 3.0, 1.0}, 3);
  // Nearest rank: p50 of 2 leads is the 1st, of 3 the 2nd; p95 the last of each.
  expect_spread(store(), a, "lead_p50", "_s", {100.0, 400.0, 50.0}, 3);
  expect_spread(store(), a, "lead_p95", "_s", {300.0, 600.0, 50.0}, 3);
  expect_spread(store(), a, "energy_per_order", "_j", {1000.0, 1500.0, 800.0}, 3);
  // Utilisation: moving + loaded + servicing over the AGV's 3600 s; blocked share: blocked over them.
  expect_spread(store(), a, "utilisation", "", {2000.0 / 3600.0, 2700.0 / 3600.0, 900.0 / 3600.0}, 3);
  expect_spread(store(), a, "blocked_share", "", {400.0 / 3600.0, 0.0, 900.0 / 3600.0}, 3);
  // Pooled runs: no batch named.
  EXPECT_EQ(store().query("SELECT batch_id, batch_status FROM policy_comparison"), (Rows{{"", ""}}));
}

TEST_F(ShiftComparisonViewsTest, ARunWithoutACompletedOrderHasNoLeadTimeOrEnergyPerOrderInsteadOfZero) {
  write_shift_hand_run(store(), {.policy = "B", .seed = 1, .energy_j = 500.0, .lead_s = {100.0}, .moving_s = 600.0});
  write_shift_hand_run(store(), {.policy = "B", .seed = 2, .energy_j = 300.0, .lead_s = {}, .moving_s = 300.0});
  // Orders per hour is defined for both (0 for the second); the lead time and energy per order for one.
  EXPECT_EQ(store().query("SELECT orders_per_hour_runs, orders_per_hour_mean, lead_p50_runs, lead_p50_mean_s, "
                          "lead_p50_sd_s, lead_p50_ci95_s, energy_per_order_runs, energy_per_order_mean_j, "
                          "energy_per_order_outcomes, utilisation_runs FROM policy_comparison"),
            (Rows{{"2", "0.5", "1", "100", "", "", "1", "500", "1", "2"}}));
}

TEST_F(ShiftComparisonViewsTest, ScenariosWithoutAShiftHaveNullShiftKpis) {
  // A single wave: runs.orders_per_hour and agv_states have numbers, but a shift KPI is undefined.
  for (const std::uint64_t seed : {1U, 2U}) {
    write_shift_hand_run(store(), {.policy = "C", .seed = seed, .lead_s = {100.0}, .shift_s = std::nullopt,
                                   .scenario = "wave", .moving_s = 400.0});
  }
  EXPECT_EQ(store().query("SELECT orders_per_hour_runs, orders_per_hour_mean, orders_per_hour_sd, "
                          "orders_per_hour_ci95, orders_per_hour_outcomes, lead_p50_mean_s, lead_p95_mean_s, "
                          "energy_per_order_mean_j, utilisation_runs, utilisation_mean, blocked_share_mean "
                          "FROM policy_comparison"),
            (Rows{{"0", "", "", "", "0", "", "", "", "0", "", ""}}));
  const Table table = policy_comparison_table(store(), ReportFilter{});
  EXPECT_EQ(table.header.size(), 25U) << "no shift scenario: the table as before the shift KPIs";
}

TEST_F(ShiftComparisonViewsTest, IdenticalShiftsOverSeedsAreOneOutcome) {
  for (const std::uint64_t seed : {1U, 2U, 3U}) {
    write_shift_hand_run(store(), {.seed = seed, .energy_j = 900.0, .lead_s = {100.0, 200.0}, .moving_s = 900.0});
  }
  EXPECT_EQ(store().query("SELECT orders_per_hour_outcomes, orders_per_hour_sd, energy_per_order_outcomes, "
                          "energy_per_order_sd_j, utilisation_outcomes FROM policy_comparison"),
            (Rows{{"1", "0", "1", "0", "1"}}));
  const Table table = policy_comparison_table(store(), ReportFilter{});
  const auto column = [&table](const std::string& name) {
    const auto it = std::find(table.header.begin(), table.header.end(), name);
    EXPECT_NE(it, table.header.end()) << name;
    return static_cast<std::size_t>(it - table.header.begin());
  };
  ASSERT_EQ(table.rows.size(), 1U);
  const auto& row = table.rows[0];
  EXPECT_EQ(row[column("orders_per_hour")], "2.0");
  EXPECT_EQ(row[column("orders_per_hour_sd")], "0.0");
  EXPECT_EQ(row[column("orders_per_hour_ci95")], "1 outcome");
  EXPECT_EQ(row[column("kj_per_order")], "0.450");
  EXPECT_EQ(row[column("kj_per_order_ci95")], "1 outcome");
  EXPECT_EQ(row[column("utilisation_pct")], "25.0");
  EXPECT_EQ(row[column("blocked_ci95_pct")], "1 outcome");
}

TEST_F(ShiftComparisonViewsTest, ReportTableShowsShiftKpisWithTheirIntervals) {
  write_policy_a(store());
  const Table table = policy_comparison_table(store(), ReportFilter{});
  ASSERT_EQ(table.rows.size(), 1U);
  const std::vector<std::string> shift_headers(table.header.begin() + 25, table.header.end());
  EXPECT_EQ(shift_headers,
            (std::vector<std::string>{"orders_per_hour", "orders_per_hour_sd", "orders_per_hour_ci95", "lead_p50_s",
                                      "lead_p50_sd_s", "lead_p50_ci95_s", "lead_p95_s", "lead_p95_sd_s",
                                      "lead_p95_ci95_s", "kj_per_order", "kj_per_order_sd", "kj_per_order_ci95",
                                      "utilisation_pct", "utilisation_sd_pct", "utilisation_ci95_pct", "blocked_pct",
                                      "blocked_sd_pct", "blocked_ci95_pct"}));
  const std::vector<std::string> cells(table.rows[0].begin() + 25, table.rows[0].end());
  const Spread energy = spread_of({1.0, 1.5, 0.8});  // kJ per order
  const Spread utilisation = spread_of({2000.0 / 36.0, 2700.0 / 36.0, 900.0 / 36.0});  // %
  EXPECT_EQ(cells[0], "2.0");
  EXPECT_EQ(cells[1], "1.0");
  EXPECT_EQ(cells[2], fmt::format("{:.1f}", student_t_975(2) / std::sqrt(3.0)));
  EXPECT_EQ(cells[9], fmt::format("{:.3f}", energy.mean));
  EXPECT_EQ(cells[11], fmt::format("{:.3f}", energy.ci95));
  EXPECT_EQ(cells[12], fmt::format("{:.1f}", utilisation.mean));
  EXPECT_EQ(cells[14], fmt::format("{:.1f}", utilisation.ci95));
}

TEST_F(ShiftComparisonViewsTest, PairedDifferencesOfEnergyPerOrderAndOrdersPerHourOnEqualSeeds) {
  write_policy_a(store());
  // B on seeds 1..3: 1 order for 600 J, 2 orders for 1000 J, 2 orders for 1200 J.
  write_shift_hand_run(store(), {.policy = "B", .seed = 1, .energy_j = 600.0, .lead_s = {100.0}});
  write_shift_hand_run(store(), {.policy = "B", .seed = 2, .energy_j = 1000.0, .lead_s = {100.0, 200.0}});
  write_shift_hand_run(store(), {.policy = "B", .seed = 3, .energy_j = 1200.0, .lead_s = {100.0, 200.0}});
  // A - B per seed: energy per order 1000 - 600, 1500 - 500, 800 - 600; orders per hour 2 - 1, 3 - 2, 1 - 2.
  const std::vector<double> energy_diffs{400.0, 1000.0, 200.0};
  const std::vector<double> order_diffs{1.0, 1.0, -1.0};
  const Rows rows = store().query(
      "SELECT energy_per_order_diff_pairs, energy_per_order_diff_mean_j, energy_per_order_diff_sd_j, "
      "energy_per_order_diff_ci95_j, energy_per_order_diff_outcomes, orders_per_hour_diff_pairs, "
      "orders_per_hour_diff_mean, orders_per_hour_diff_sd, orders_per_hour_diff_ci95, orders_per_hour_diff_outcomes "
      "FROM paired_comparison WHERE policy_a = 'A' AND policy_b = 'B'");
  ASSERT_EQ(rows.size(), 1U);
  const auto& r = rows[0];
  const Spread energy = spread_of(energy_diffs);
  const Spread orders = spread_of(order_diffs);
  EXPECT_EQ(r[0], "3");
  EXPECT_NEAR(number(r[1]), energy.mean, 1e-9);
  EXPECT_NEAR(number(r[2]), energy.sd, 1e-9);
  EXPECT_NEAR(number(r[3]), energy.ci95, 1e-9);
  EXPECT_EQ(r[4], "3");
  EXPECT_EQ(r[5], "3");
  EXPECT_NEAR(number(r[6]), orders.mean, 1e-9);
  EXPECT_NEAR(number(r[7]), orders.sd, 1e-9);
  EXPECT_NEAR(number(r[8]), orders.ci95, 1e-9);
  EXPECT_EQ(r[9], "2") << "differences 1, 1, -1: two distinct outcomes";

  const Table paired = paired_comparison_table(store(), ReportFilter{});
  ASSERT_EQ(paired.rows.size(), 1U);
  ASSERT_EQ(paired.header.size(), 19U);
  EXPECT_EQ(paired.header[13], "kj_per_order_diff");
  EXPECT_EQ(paired.rows[0][13], fmt::format("{:.3f}", energy.mean / 1e3));
  EXPECT_EQ(paired.rows[0][18], fmt::format("{:.2f}", orders.ci95));
}

TEST_F(ShiftComparisonViewsTest, PairsWithoutAShiftHaveNullShiftDifferences) {
  for (const char* policy : {"A", "B"}) {
    write_shift_hand_run(store(), {.policy = policy, .lead_s = {100.0}, .shift_s = std::nullopt});
  }
  EXPECT_EQ(store().query("SELECT pairs, energy_per_order_diff_pairs, energy_per_order_diff_mean_j, "
                          "orders_per_hour_diff_mean, orders_per_hour_diff_outcomes FROM paired_comparison "
                          "WHERE policy_a = 'A'"),
            (Rows{{"1", "0", "", "", "0"}}));
  EXPECT_EQ(paired_comparison_table(store(), ReportFilter{}).header.size(), 13U);
}

}  // namespace
}  // namespace agvsim
