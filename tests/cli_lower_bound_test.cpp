// `agvsim simulate` on a run cut short (issue 14): the energy is compared with
// the lower bound of the work done, never shown below 1, and the store keeps
// the same ratio; the exit code says the run is incomplete.
#include "support/cli_runner.hpp"

#include "agvsim/io/result_store.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace {

using agvsim::testing::quoted;

class CliLowerBound : public agvsim::testing::CliTest {};

TEST_F(CliLowerBound, ARunCutShortIsComparedWithTheWorkItDid) {
  const std::string db = path("runs.sqlite");
  // The paper scenario needs ~400 s; at 150 s a part of its tasks is done,
  // for about two thirds of the energy the bound of every task asks.
  const auto run = agvsim("simulate --policy reserve --max-sim-time 150 --db " + quoted(db));
  ASSERT_EQ(run.exit_code, 3) << run.out << run.err;
  EXPECT_NE(run.out.find("status           sim_time_limit"), std::string::npos) << run.out;
  std::smatch match;
  const std::string out = run.out;
  ASSERT_TRUE(std::regex_search(out, match, std::regex("\\(([0-9.]+) x the lower bound of the work done, ")))
      << run.out;
  EXPECT_GE(std::stod(match[1]), 1.0) << run.out;
  EXPECT_NE(run.out.find(" completed and "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("; of every task "), std::string::npos) << run.out;

  const agvsim::ResultStore store(db);
  const auto rows = store.query("SELECT energy_ratio, work_lower_bound_j < energy_lower_bound_j, "
                                "total_energy_j < energy_lower_bound_j FROM runs");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(std::stod(rows[0][0]), std::stod(match[1]), 5e-4);
  EXPECT_EQ(rows[0][1], "1");
  EXPECT_EQ(rows[0][2], "1") << "the run no longer spends less than the bound of every task: pick a shorter limit";
}

TEST_F(CliLowerBound, AFinishedRunKeepsTheBoundOfEveryTaskAndTheHelpNamesExitCodeFour) {
  const auto run = agvsim("simulate --policy reserve");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_TRUE(std::regex_search(run.out, std::regex("\\([0-9.]+ x the lower bound of [0-9.]+ kJ\\)"))) << run.out;
  EXPECT_EQ(run.out.find("gridlocks"), std::string::npos) << "no gridlock line without an episode";
  const auto help = agvsim("simulate --help");
  EXPECT_NE(help.out.find("4 gridlock"), std::string::npos) << help.out;
}

// The capacity-aware bound of fixed tasks is stored and printed beside the
// tight one, never below it; a shift (dispatched orders) has none.
TEST_F(CliLowerBound, FixedTasksStoreTheCapacityBoundBesideTheTightOneAndAShiftStoresNone) {
  const std::string db = path("bounds.sqlite");
  const auto run = agvsim("simulate --policy shortest --db " + quoted(db));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_TRUE(std::regex_search(run.out, std::regex("tighter bounds +[0-9.]+ kJ with turns \\([0-9.]+ x\\), [0-9.]+ kJ "
                                                    "with service capacity \\([0-9.]+ x\\)")))
      << run.out;
  const auto shift = agvsim("simulate --policy shortest --orders-per-seed 60,0.25 --db " + quoted(db));
  ASSERT_EQ(shift.exit_code, 0) << shift.out << shift.err;
  EXPECT_EQ(shift.out.find("tighter bounds"), std::string::npos) << shift.out;
  const agvsim::ResultStore store(db);
  const auto rows = store.query("SELECT energy_lower_bound_capacity_j > energy_lower_bound_tight_j, "
                                "energy_lower_bound_capacity_j <= total_energy_j, "
                                "energy_lower_bound_capacity_j IS NULL FROM runs ORDER BY run_id");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0][0], "1");  // the paper's doors force standing the tight bound leaves out
  EXPECT_EQ(rows[0][1], "1");
  EXPECT_EQ(rows[1][2], "1");
}

}  // namespace
