// The results store's shift tables and columns (schema version 3): a
// hand-made shift written and read back row by row, the migration of a
// version 2 file, and refused values naming table and column.
#include "agvsim/io/result_store.hpp"

#include "io_test_files.hpp"
#include "support/old_store_schemas.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <limits>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;
using test::ScratchFolder;

// P1, P2 (parks), A (waypoint), R1 (rack), D1 (door), C1 (charger), W1 (repair).
constexpr NodeIndex kP1 = 0, kP2 = 1, kA = 2, kR1 = 3, kD1 = 4, kC1 = 5, kW1 = 6;

Layout shift_layout() {
  Layout layout;
  layout.add_node({"P1", NodeKind::park, {0.0, 0.0}, {}});
  layout.add_node({"P2", NodeKind::park, {0.0, 2.0}, {}});
  layout.add_node({"A", NodeKind::waypoint, {2.0, 0.0}, {}});
  layout.add_node({"R1", NodeKind::rack, {4.0, 0.0}, {}});
  layout.add_node({"D1", NodeKind::door, {4.0, 2.0}, {}});
  layout.add_node({"C1", NodeKind::charger, {2.0, 2.0}, {}});
  layout.add_node({"W1", NodeKind::repair, {2.0, -2.0}, {}});
  for (const NodeIndex n : {kP1, kP2, kR1, kD1, kC1, kW1}) layout.add_aisle({kA, n, 2.0});
  return layout;
}

Task order(std::string id, NodeIndex load, NodeIndex unload, double release_s, std::optional<double> due_s,
           int priority) {
  Task t;
  t.id = std::move(id);
  t.load_name = "R1";
  t.unload_name = "D1";
  t.load_nodes = {load};
  t.unload_nodes = {unload};
  t.release_s = release_s;
  t.due_s = due_s;
  t.priority = priority;
  return t;
}

// O1 on time, O2 late, O3 refused, O4 cut off when AGV 2's battery ran flat.
std::vector<Task> four_orders() {
  return {order("O1", kR1, kD1, 0.0, 100.0, 2), order("O2", kR1, kD1, 10.0, 50.0, 0),
          order("O3", kR1, kD1, 20.0, std::nullopt, 1), order("O4", kR1, kD1, 30.0, std::nullopt, 0)};
}

TaskRecord served(std::size_t task, std::size_t agv, double release_s, double start_s, double complete_s) {
  TaskRecord t;
  t.task = task;
  t.agv = agv;
  t.load_node = kR1;
  t.unload_node = kD1;
  t.release_s = release_s;
  t.start_s = start_s;
  t.pickup_s = start_s + 1.0;
  t.complete_s = complete_s;
  return t;
}

void set_state(AgvRecord& agv, AgvState state, double seconds) {
  agv.state_s[static_cast<std::size_t>(state)] = seconds;
}

// A one-hour shift of two AGVs; the expected KPIs are worked out where the
// tests read them.
RunResult one_hour_shift() {
  RunResult r;
  r.status = RunStatus::shift_end;
  r.makespan_s = 80.0;
  r.end_s = 3700.0;
  r.total_energy_j = 12'000.0;
  r.tasks_completed = 2;
  r.dispatcher = "fifo-nearest";
  r.shift_s = 3600.0;
  r.orders_refused = 1;

  TaskRecord o1 = served(0, 0, 0.0, 5.0, 80.0);  // lead 80 = 5 + 20 + 30 + 5 + 15 + 5
  o1.dispatch_wait_s = 5.0;
  o1.travel_empty_s = 20.0;
  o1.travel_loaded_s = 30.0;
  o1.door_wait_s = 5.0;
  o1.service_s = 15.0;
  o1.other_s = 5.0;
  TaskRecord o2 = served(1, 1, 10.0, 10.0, 70.0);  // lead 60, due at 50: late
  o2.travel_empty_s = 15.0;
  o2.travel_loaded_s = 25.0;
  o2.service_s = 15.0;
  o2.other_s = 5.0;
  TaskRecord o3;
  o3.task = 2;
  o3.release_s = 20.0;
  o3.refused = "rack R1 is empty";
  TaskRecord o4;
  o4.task = 3;
  o4.agv = 1;
  o4.load_node = kR1;
  o4.release_s = 30.0;
  o4.start_s = 1600.0;
  o4.dispatch_wait_s = 1570.0;
  r.tasks = {o1, o2, o3, o4};

  AgvRecord a1;
  a1.home_node = kP1;
  set_state(a1, AgvState::moving, 1000.0);
  set_state(a1, AgvState::loaded, 800.0);
  set_state(a1, AgvState::servicing, 300.0);
  set_state(a1, AgvState::charging, 1200.0);
  set_state(a1, AgvState::parked, 400.0);
  a1.final_soc = 0.8;
  a1.charges = 2;
  a1.breakdowns = 1;
  AgvRecord a2;
  a2.home_node = kP2;
  set_state(a2, AgvState::moving, 500.0);
  set_state(a2, AgvState::loaded, 600.0);
  set_state(a2, AgvState::broken, 600.0);
  set_state(a2, AgvState::flat, 2000.0);
  a2.final_soc = 0.0;
  a2.breakdowns = 1;
  r.agvs = {a1, a2};

  r.charges = {{0, kC1, 1000.0, 1030.0, 2230.0, 0.25, 0.95},
               {0, kC1, 3500.0, std::nullopt, std::nullopt, 0.3, 0.3}};  // still queued at the end
  r.breakdowns = {{1, 500.0, kA, kNoNode, 1100.0}, {0, 2500.0, kR1, kW1, 2600.0}};
  r.flat_batteries = {{1, 1700.0, kD1, std::size_t{3}}};
  r.samples = {{0.0, {1.0, 0.9}, 0, 0}, {1800.0, {0.3, 0.05}, 1, 1}, {3600.0, {0.8, 0.0}, 0, 0}};
  r.rack_fill = {{0.0, kR1, 1}, {40.0, kR1, 0}};
  return r;
}

RunInfo shift_info() {
  RunInfo info;
  info.policy = "dstar-lite";
  info.layout = "data/shift/layout";
  info.tasks_file = "data/shift/orders.csv";
  info.seed = 3;
  info.energy_preset = "physical";
  info.scenario = "shift";
  return info;
}

const std::vector<std::string> kRunTables = {"runs",       "run_params",      "tasks",          "agvs",
                                             "conflicts",  "deadlocks",       "events",         "agv_states",
                                             "charges",    "breakdowns",      "flat_batteries", "battery_samples",
                                             "charger_queue", "rack_fill"};

std::vector<std::int64_t> row_counts(const ResultStore& store) {
  std::vector<std::int64_t> counts;
  for (const std::string& table : kRunTables) {
    counts.push_back(std::stoll(store.query("SELECT count(*) FROM " + table).at(0).at(0)));
  }
  return counts;
}

std::int64_t write_shift(ResultStore& store, const RunResult& result = one_hour_shift()) {
  return store.write_run(shift_info(), result, shift_layout(), four_orders());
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

// A file as version 2 wrote it: one run with a task and an AGV, one training run.
void write_version_two_file(const std::string& path) {
  execute_raw(path, test::kStoreSchemaV1);
  execute_raw(path, test::kStoreSchemaV2Additions);
  execute_raw(path,
              "INSERT INTO runs (policy, scenario, seed, layout, tasks_file, energy_preset, agvs, tasks, "
              "tasks_completed, makespan_s, end_s, total_energy_j, energy_lower_bound_j, conflicts, "
              "conflicts_vertex, conflicts_head_on, conflicts_following, deadlocks, wait_s, events, status, "
              "wall_s) VALUES ('shortest', 'old', 1, 'l', 't', 'paper', 1, 1, 1, 40.5, 50.5, 900.5, 800.0, 0, 0, "
              "0, 0, 0, 0.0, 12, 'completed', 0.1);"
              "INSERT INTO tasks (run_id, task_index, task_id, agv, type, load_name, unload_name, load, unload, "
              "payload_kg, release_s, start_s, pickup_s, complete_s, distance_m, energy_j, wait_s) VALUES "
              "(1, 0, 'T1', 1, 'delivered', 'R1', 'D1', 'R1', 'D1', NULL, 0.0, 0.5, 12.5, 40.5, 9.5, 700.5, 0.0);"
              "INSERT INTO agvs (run_id, agv, home_node, distance_m, energy_j, energy_to_load_j, energy_loaded_j, "
              "energy_returning_j, energy_idle_j, moving_s, idle_s, wait_s, halt_s, service_s, tasks_done, "
              "decisions, invalid_moves, refused_moves, finished_s) VALUES "
              "(1, 1, 'P1', 13.5, 900.5, 300.0, 400.5, 200.0, 0.0, 30.5, 16.0, 0.0, 0.0, 4.0, 1, 21, 0, 0, 50.5);"
              "INSERT INTO training_runs (policy, seed, episodes, epsilon, layout, tasks_file, status) VALUES "
              "('qlearning', 7, 3, 0.05, 'l', 't', 'completed');"
              "PRAGMA user_version = 2;");
}

TEST(ShiftStore, AVersionTwoFileIsMigratedAndKeepsItsRows) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  write_version_two_file(path);
  ResultStore store(path);
  EXPECT_EQ(store.schema_version(), 3);
  EXPECT_EQ(store.query("SELECT run_id, policy, makespan_s, total_energy_j, events FROM runs"),
            (Rows{{"1", "shortest", "40.5", "900.5", "12"}}));
  EXPECT_EQ(store.query("SELECT task_id, complete_s, energy_j FROM tasks"), (Rows{{"T1", "40.5", "700.5"}}));
  EXPECT_EQ(store.query("SELECT agv, home_node, energy_j, tasks_done FROM agvs"), (Rows{{"1", "P1", "900.5", "1"}}));
  EXPECT_EQ(store.query("SELECT policy, status FROM training_runs"), (Rows{{"qlearning", "completed"}}));

  // What version 2 did not record is NULL; what was true then is the default.
  EXPECT_EQ(store.query("SELECT dispatcher IS NULL, shift_s IS NULL, orders_refused, late_orders, "
                        "max_charger_queue, flat_batteries, breakdowns FROM runs"),
            (Rows{{"1", "1", "0", "0", "0", "0", "0"}}));
  // The KPIs its rows allow are computed: one order of lead 40.5 s, 900.5 J, a run of 50.5 s.
  EXPECT_EQ(store.query("SELECT lead_p50_s, lead_p90_s, lead_p95_s, lead_max_s, lead_mean_s, energy_per_order_j "
                        "FROM runs"),
            (Rows{{"40.5", "40.5", "40.5", "40.5", "40.5", "900.5"}}));
  const Rows rates = store.query("SELECT orders_per_hour, energy_per_hour_j FROM runs");
  EXPECT_DOUBLE_EQ(std::stod(rates.at(0).at(0)), 1.0 / (50.5 / 3600.0));
  EXPECT_DOUBLE_EQ(std::stod(rates.at(0).at(1)), 900.5 / (50.5 / 3600.0));
  EXPECT_EQ(store.query("SELECT due_s IS NULL, priority, dispatch_wait_s IS NULL, refused IS NULL FROM tasks"),
            (Rows{{"1", "0", "1", "1"}}));
  EXPECT_EQ(store.query("SELECT final_soc, charges, breakdowns FROM agvs"), (Rows{{"1", "0", "0"}}));
  EXPECT_EQ(store.query("SELECT run_id, policy, orders, completed, refused FROM shift_kpis"),
            (Rows{{"1", "shortest", "1", "1", "0"}}));

  // The migrated file takes a shift like a new one.
  const std::int64_t run = write_shift(store);
  EXPECT_EQ(run, 2);
  EXPECT_EQ(store.query("SELECT count(*) FROM battery_samples WHERE run_id = 2"), (Rows{{"6"}}));
}

TEST(ShiftStore, MigrationComputesNearestRankLeadTimesOfOldRuns) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  write_version_two_file(path);
  // Run 1 gets five more completed orders and one never completed: leads 2, 3, 5, 7, 11 and 40.5 s.
  execute_raw(path,
              "INSERT INTO tasks (run_id, task_index, task_id, type, load_name, unload_name, release_s, "
              "complete_s, distance_m, energy_j, wait_s) VALUES "
              "(1, 1, 'T2', 'delivered', 'R1', 'D1', 10.0, 17.0, 0, 0, 0),"
              "(1, 2, 'T3', 'delivered', 'R1', 'D1', 10.0, 13.0, 0, 0, 0),"
              "(1, 3, 'T4', 'delivered', 'R1', 'D1', 10.0, 15.0, 0, 0, 0),"
              "(1, 4, 'T5', 'delivered', 'R1', 'D1', 10.0, 21.0, 0, 0, 0),"
              "(1, 5, 'T6', 'delivered', 'R1', 'D1', 10.0, 12.0, 0, 0, 0),"
              "(1, 6, 'T7', 'delivered', 'R1', 'D1', 10.0, NULL, 0, 0, 0);");
  const ResultStore store(path);
  // Sorted 2, 3, 5, 7, 11, 40.5: ranks ceil(3) = 3, ceil(5.4) = 6, ceil(5.7) = 6.
  EXPECT_EQ(store.query("SELECT lead_p50_s, lead_p90_s, lead_p95_s, lead_max_s, lead_mean_s FROM runs"),
            (Rows{{"5", "40.5", "40.5", "40.5", "11.416666666666666"}}));
}

TEST(ShiftStore, AMigratedFileHasTheSchemaOfANewOne) {
  ScratchFolder scratch;
  const std::string old_path = scratch.path("old.db");
  write_version_two_file(old_path);
  const std::string schema_sql =
      "SELECT type, name, tbl_name, sql FROM sqlite_schema WHERE name NOT LIKE 'sqlite_%' ORDER BY name";
  const ResultStore migrated(old_path);
  const ResultStore fresh(scratch.path("new.db"));
  EXPECT_EQ(migrated.query(schema_sql), fresh.query(schema_sql));
}

}  // namespace
}  // namespace agvsim
