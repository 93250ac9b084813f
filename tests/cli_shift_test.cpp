// `agvsim simulate --orders` as a user runs a shift: the summary on the
// terminal, the rows in SQLite, reproducibility, and bad input.
#include "agvsim/io/result_store.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace {

const std::string kSource = AGVSIM_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper";

using agvsim::testing::quoted;

class ShiftCli : public agvsim::testing::CliTest {
 protected:
  // A two-hour shift of the paper's warehouse at 120 orders per hour.
  std::string orders() const {
    const auto run = agvsim("orders generate --hours 2 --rate 120 --seed 4 -o " + quoted(path("orders.csv")));
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return path("orders.csv");
  }
};

TEST_F(ShiftCli, RunsAShiftAndSummarisesIt) {
  const auto run = agvsim("simulate --orders " + quoted(orders()) +
                          " --agvs 12 --dispatch energy --battery-kwh 0.1 --idle nearest-park");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("status           shift_end"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("dispatch energy"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("throughput"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("lead time        p50"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("no collisions"), std::string::npos) << run.out;
  // A 0.1 kWh battery does not last two hours: the chargers are used.
  EXPECT_EQ(run.out.find("charging         0 charges"), std::string::npos) << run.out;
}

TEST_F(ShiftCli, StoresTheShiftsRowsAndTheSameSeedGivesTheSameRun) {
  const std::string file = orders();
  const std::string db = path("shift.sqlite");
  const std::string args = "simulate --orders " + quoted(file) + " --agvs 10 --battery-kwh 0.1 --mtbf-h 2 --db " + quoted(db);
  ASSERT_EQ(agvsim(args).exit_code, 0);
  ASSERT_EQ(agvsim(args).exit_code, 0);
  const agvsim::ResultStore store(db);
  const auto kpis = store.query(
      "SELECT dispatcher, orders, completed, orders_per_hour, lead_p50_s, energy_per_order_j FROM shift_kpis "
      "ORDER BY run_id");
  ASSERT_EQ(kpis.size(), 2u);
  EXPECT_EQ(kpis[0], kpis[1]);
  EXPECT_EQ(kpis[0][0], "fifo-nearest");
  EXPECT_GT(std::stod(kpis[0][2]), 100.0);
  const auto counts = store.query(
      "SELECT (SELECT count(*) FROM battery_samples WHERE run_id = 1), (SELECT count(*) FROM charges WHERE run_id = 1),"
      " (SELECT count(*) FROM breakdowns WHERE run_id = 1), (SELECT count(*) FROM agv_states WHERE run_id = 1),"
      " (SELECT count(*) FROM rack_fill WHERE run_id = 1)");
  EXPECT_GT(std::stoi(counts[0][0]), 10 * 100);  // a sample a minute for two hours, 10 AGVs
  EXPECT_GT(std::stoi(counts[0][1]), 0);
  EXPECT_GT(std::stoi(counts[0][2]), 0);
  EXPECT_EQ(std::stoi(counts[0][3]), 10 * 10);  // every AGV, every state
  EXPECT_GT(std::stoi(counts[0][4]), 39);       // the initial fill of every rack slot and then changes
  const auto same = store.query(
      "SELECT count(*) FROM tasks a JOIN tasks b ON a.task_index = b.task_index AND a.run_id = 1 AND b.run_id = 2 "
      "WHERE a.complete_s IS b.complete_s AND a.energy_j = b.energy_j");
  const auto all = store.query("SELECT count(*) FROM tasks WHERE run_id = 1");
  EXPECT_EQ(same[0][0], all[0][0]);
}

TEST_F(ShiftCli, ABadStockFileNamesItsLine) {
  {
    std::ofstream stock(path("stock.csv"));
    stock << "node,capacity,fill\nA01,5,2\nA02,3,9\n";
  }
  const auto run = agvsim("simulate --orders " + quoted(orders()) + " --stock " + quoted(path("stock.csv")));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("stock.csv:3"), std::string::npos) << run.err;
}

TEST_F(ShiftCli, OrdersAndTasksExcludeEachOther) {
  const auto run = agvsim("simulate --orders " + quoted(orders()) + " --tasks " + quoted(kPaper + "/tasks.csv"));
  EXPECT_EQ(run.exit_code, 2) << run.err;
}

}  // namespace
