// The results store's shift tables and columns (schema version 3): a
// hand-made shift written and read back row by row, and refused values
// naming table and column. The migration is in shift_store_migration_test.
#include "agvsim/io/result_store.hpp"

#include "io_test_files.hpp"
#include "support/shift_run.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <limits>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;
using test::one_hour_shift;
using test::ScratchFolder;
using test::set_state;
using test::write_shift;

const std::vector<std::string> kRunTables = {
    "runs",       "run_params", "tasks",          "agvs",            "conflicts",     "deadlocks", "events",
    "agv_states", "charges",    "breakdowns",     "flat_batteries", "battery_samples", "charger_queue", "rack_fill"};

std::vector<std::int64_t> row_counts(const ResultStore& store) {
  std::vector<std::int64_t> counts;
  for (const std::string& table : kRunTables) {
    counts.push_back(std::stoll(store.query("SELECT count(*) FROM " + table).at(0).at(0)));
  }
  return counts;
}

std::string refusal(ResultStore& store, const RunResult& result) {
  try {
    write_shift(store, result);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "(written)";
}

void execute_raw(const std::string& path, const char* sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
}

TEST(ShiftStore, WritesTheDispatcherShiftAndKpisInTheRunsRow) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  write_shift(store);
  // Leads 60 and 80 s: p50 = rank 1, p90 = p95 = rank 2; 2 orders and 12 kJ in a one-hour shift.
  EXPECT_EQ(store.query("SELECT dispatcher, shift_s, orders_refused, orders_per_hour, lead_p50_s, lead_p90_s, "
                        "lead_p95_s, lead_max_s, lead_mean_s, energy_per_order_j, energy_per_hour_j, late_orders, "
                        "max_charger_queue, flat_batteries, breakdowns FROM runs"),
            (Rows{{"fifo-nearest", "3600", "1", "2", "60", "80", "80", "80", "70", "6000", "12000", "1", "1", "1",
                   "2"}}));
}

TEST(ShiftStore, LeavesUnsetKpisAndShiftLengthNull) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  RunResult nothing_done = one_hour_shift();
  nothing_done.shift_s.reset();
  for (TaskRecord& t : nothing_done.tasks) t.complete_s.reset();
  write_shift(store, nothing_done);
  EXPECT_EQ(store.query("SELECT shift_s IS NULL, lead_p50_s IS NULL, lead_mean_s IS NULL, "
                        "energy_per_order_j IS NULL, orders_per_hour FROM runs"),
            (Rows{{"1", "1", "1", "1", "0"}}));
}

TEST(ShiftStore, WritesEachOrdersDueTimePriorityLeadTimeSplitAndRefusal) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  write_shift(store);
  EXPECT_EQ(store.query("SELECT task_id, due_s, priority, dispatch_wait_s, travel_empty_s, travel_loaded_s, "
                        "door_wait_s, service_s, other_s, refused FROM tasks ORDER BY task_index"),
            (Rows{{"O1", "100", "2", "5", "20", "30", "5", "15", "5", ""},
                  {"O2", "50", "0", "0", "15", "25", "0", "15", "5", ""},
                  {"O3", "", "1", "0", "0", "0", "0", "0", "0", "rack R1 is empty"},
                  {"O4", "", "0", "1570", "0", "0", "0", "0", "0", ""}}));
  // The split of a completed order adds up to its lead time.
  EXPECT_EQ(store.query("SELECT task_id FROM tasks WHERE complete_s IS NOT NULL AND complete_s - release_s <> "
                        "dispatch_wait_s + travel_empty_s + travel_loaded_s + door_wait_s + service_s + other_s"),
            Rows{});
}

TEST(ShiftStore, WritesEachAgvsBatteryAndOneRowPerState) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  write_shift(store);
  EXPECT_EQ(store.query("SELECT agv, final_soc, charges, breakdowns FROM agvs ORDER BY agv"),
            (Rows{{"1", "0.8", "2", "1"}, {"2", "0", "0", "1"}}));
  EXPECT_EQ(store.query("SELECT agv, count(*), sum(seconds) FROM agv_states GROUP BY agv ORDER BY agv"),
            (Rows{{"1", "10", "3700"}, {"2", "10", "3700"}}));
  EXPECT_EQ(store.query("SELECT seconds FROM agv_states WHERE agv = 2 AND state = 'flat'"), (Rows{{"2000"}}));
  // Utilisation is a GROUP BY: 7400 AGV-seconds, 1500 of them moving empty.
  const Rows shares = store.query(
      "SELECT state, sum(seconds) / (SELECT sum(seconds) FROM agv_states) FROM agv_states "
      "WHERE state IN ('moving', 'flat', 'halted') GROUP BY state ORDER BY state");
  ASSERT_EQ(shares.size(), 3U);
  EXPECT_EQ(shares[0][0], "flat");
  EXPECT_DOUBLE_EQ(std::stod(shares[0][1]), 2000.0 / 7400.0);
  EXPECT_EQ(shares[1], (std::vector<std::string>{"halted", "0"}));
  EXPECT_EQ(shares[2][0], "moving");
  EXPECT_DOUBLE_EQ(std::stod(shares[2][1]), 1500.0 / 7400.0);
}

TEST(ShiftStore, WritesChargerVisitsWithTheirQueueTime) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  write_shift(store);
  EXPECT_EQ(store.query("SELECT charge_index, agv, charger, requested_s, start_s, end_s, queue_s, soc_start, "
                        "soc_end FROM charges ORDER BY charge_index"),
            (Rows{{"0", "1", "C1", "1000", "1030", "2230", "30", "0.25", "0.95"},
                  {"1", "1", "C1", "3500", "", "", "", "0.3", "0.3"}}));
}

TEST(ShiftStore, WritesBreakdownsAndFlatBatteries) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  write_shift(store);
  EXPECT_EQ(store.query("SELECT breakdown_index, agv, time_s, node, repair_node, repaired_s FROM breakdowns "
                        "ORDER BY breakdown_index"),
            (Rows{{"0", "2", "500", "A", "", "1100"}, {"1", "1", "2500", "R1", "W1", "2600"}}));
  EXPECT_EQ(store.query("SELECT agv, time_s, node, task_index, task_id FROM flat_batteries"),
            (Rows{{"2", "1700", "D1", "3", "O4"}}));
}

TEST(ShiftStore, WritesFleetSamplesAndRackFill) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  write_shift(store);
  EXPECT_EQ(store.query("SELECT sample, time_s, agv, soc FROM battery_samples ORDER BY sample, agv"),
            (Rows{{"0", "0", "1", "1"},
                  {"0", "0", "2", "0.9"},
                  {"1", "1800", "1", "0.3"},
                  {"1", "1800", "2", "0.05"},
                  {"2", "3600", "1", "0.8"},
                  {"2", "3600", "2", "0"}}));
  EXPECT_EQ(store.query("SELECT sample, time_s, queue_length, chargers_busy FROM charger_queue ORDER BY sample"),
            (Rows{{"0", "0", "0", "0"}, {"1", "1800", "1", "1"}, {"2", "3600", "0", "0"}}));
  EXPECT_EQ(store.query("SELECT change_index, time_s, node, fill FROM rack_fill ORDER BY change_index"),
            (Rows{{"0", "0", "R1", "1"}, {"1", "40", "R1", "0"}}));
}

TEST(ShiftStore, TheShiftKpisViewSummarisesEachRun) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t run = write_shift(store);
  EXPECT_EQ(store.query("SELECT * FROM shift_kpis"),
            (Rows{{std::to_string(run), "dstar-lite", "fifo-nearest", "4", "2", "1", "2", "60", "80", "80", "80",
                   "70", "6000", "12000"}}));
}

TEST(ShiftStore, ARunWithoutShiftRecordsWritesNoShiftRows) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  RunResult paper_wave = one_hour_shift();
  paper_wave.agvs.clear();
  paper_wave.charges.clear();
  paper_wave.breakdowns.clear();
  paper_wave.flat_batteries.clear();
  paper_wave.samples.clear();
  paper_wave.rack_fill.clear();
  write_shift(store, paper_wave);
  const std::vector<std::int64_t> counts = row_counts(store);
  EXPECT_EQ(std::vector<std::int64_t>(counts.begin() + 7, counts.end()), std::vector<std::int64_t>(7, 0));
}

TEST(ShiftStore, RefusesNaNInAShiftColumnNamingTableAndColumnAndWritesNothing) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const double nan = std::numeric_limits<double>::quiet_NaN();

  RunResult nan_soc = one_hour_shift();
  nan_soc.samples[1].soc[1] = nan;
  std::string message = refusal(store, nan_soc);
  EXPECT_NE(message.find("battery_samples.soc: the value is NaN"), std::string::npos) << message;

  RunResult nan_charge = one_hour_shift();
  nan_charge.charges[0].soc_end = nan;
  message = refusal(store, nan_charge);
  EXPECT_NE(message.find("charges.soc_end: the value is NaN"), std::string::npos) << message;

  RunResult infinite_split = one_hour_shift();
  infinite_split.tasks[0].travel_loaded_s = std::numeric_limits<double>::infinity();
  message = refusal(store, infinite_split);
  EXPECT_NE(message.find("tasks.travel_loaded_s: the value is infinite"), std::string::npos) << message;

  RunResult nan_state = one_hour_shift();
  set_state(nan_state.agvs[1], AgvState::broken, nan);
  message = refusal(store, nan_state);
  EXPECT_NE(message.find("agv_states.seconds: the value is NaN"), std::string::npos) << message;

  EXPECT_EQ(row_counts(store), std::vector<std::int64_t>(kRunTables.size(), 0));
  write_shift(store);  // every statement is usable after a refused run
  EXPECT_EQ(store.query("SELECT count(*) FROM battery_samples"), (Rows{{"6"}}));
}

TEST(ShiftStore, RefusesRecordsThatDoNotMatchTheFleetTheLayoutOrTheOrders) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));

  RunResult short_sample = one_hour_shift();
  short_sample.samples[2].soc.pop_back();
  std::string message = refusal(store, short_sample);
  EXPECT_NE(message.find("battery_samples.agv: sample 2 holds 1 states of charge for a fleet of 2 AGVs"),
            std::string::npos)
      << message;

  RunResult unknown_order = one_hour_shift();
  unknown_order.flat_batteries[0].order = 9;
  message = refusal(store, unknown_order);
  EXPECT_NE(message.find("flat_batteries.task_index: order 9 is outside the task list (4 tasks)"),
            std::string::npos)
      << message;

  RunResult unknown_charger = one_hour_shift();
  unknown_charger.charges[1].charger = 42;
  message = refusal(store, unknown_charger);
  EXPECT_NE(message.find("charges.charger: node index 42 is not in the layout"), std::string::npos) << message;

  RunResult no_rack = one_hour_shift();
  no_rack.rack_fill[1].node = kNoNode;
  message = refusal(store, no_rack);
  EXPECT_NE(message.find("rack_fill.node"), std::string::npos) << message;

  EXPECT_EQ(row_counts(store), std::vector<std::int64_t>(kRunTables.size(), 0));
}

TEST(ShiftStore, FindsEveryShiftTablesRowsOfARunThroughAnIndex) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  for (const std::string table :
       {"agv_states", "charges", "breakdowns", "flat_batteries", "battery_samples", "charger_queue", "rack_fill"}) {
    const Rows plan = store.query("EXPLAIN QUERY PLAN SELECT * FROM " + table + " WHERE run_id = ?1", {"1"});
    ASSERT_EQ(plan.size(), 1U) << table;
    const std::string& detail = plan[0].back();
    EXPECT_EQ(detail.rfind("SEARCH " + table + " USING", 0), 0U) << detail;
    EXPECT_NE(detail.find("(run_id=?)"), std::string::npos) << detail;
  }
}

TEST(ShiftStore, DeletingARunDeletesItsShiftRows) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  {
    ResultStore store(path);
    write_shift(store);
  }
  execute_raw(path, "PRAGMA foreign_keys = ON; DELETE FROM runs;");
  const ResultStore store(path);
  EXPECT_EQ(row_counts(store), std::vector<std::int64_t>(kRunTables.size(), 0));
}

}  // namespace
}  // namespace agvsim
