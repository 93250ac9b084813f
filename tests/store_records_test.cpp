// The store's tables described once (io/src/store_tables.hpp): the
// description is pinned to the schema a new store gets from its migrations,
// and write_run -> read_run / read_trace gives back, column by column, the
// rows a run with shifts, breakdowns, gridlocks and NULLs should hold.
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/scenario_identity.hpp"

#include "../io/src/store_tables.hpp"
#include "io_test_files.hpp"
#include "support/old_store_schemas.hpp"
#include "support/shift_run.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;
using test::kA;
using test::kC1;
using test::kD1;
using test::kP1;
using test::kP2;
using test::kR1;
using test::kW1;
using test::ScratchFolder;

// name, type, notnull, pk: what PRAGMA table_info says of a column.
template <class Table>
Rows described_schema(const Table& table) {
  Rows columns;
  int key_position = 0;
  table.for_each_column([&columns, &key_position](const auto& column) {
    const int pk = is_primary_key(column.role) ? ++key_position : 0;
    columns.push_back({std::string(column.name), std::string(column.sql_type), column.not_null() ? "1" : "0",
                       std::to_string(pk)});
  });
  return columns;
}

// Every described table of the store: the schema PRAGMA table_info reports is the description's.
void expect_described_schema(const ResultStore& store) {
  std::set<std::string> described;
  for_each_store_table([&store, &described](const auto& table) {
    const std::string name(table.name);
    described.insert(name);
    EXPECT_EQ(store.query("SELECT name, type, \"notnull\", pk FROM pragma_table_info(?1) ORDER BY cid", {name}),
              described_schema(table))
        << name;
  });
  // Every table of the versioned schema is described; student_t belongs to
  // the report views, which every open recreates.
  for (const auto& row : store.query("SELECT name FROM sqlite_schema WHERE type = 'table' AND name <> 'student_t' "
                                     "AND name NOT LIKE 'sqlite_%'")) {
    EXPECT_TRUE(described.count(row[0]) == 1) << row[0] << " is in the schema but not described";
  }
}

TEST(StoreRecords, EveryDescribedTableHasExactlyTheSchemasColumnsTypesNotNullsAndKeys) {
  ScratchFolder scratch;
  expect_described_schema(ResultStore(scratch.path("results.db")));
}

void execute_raw(const std::string& path, const std::string& sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
}

// Compares two row lists column by column through the description, so a
// difference names its table, row and column.
template <class Table>
void expect_rows(const Table& table, const std::vector<typename Table::Row>& actual,
                 const std::vector<typename Table::Row>& expected) {
  ASSERT_EQ(actual.size(), expected.size()) << table.name;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    table.for_each_column([&table, &actual, &expected, i](const auto& column) {
      EXPECT_EQ(actual[i].*column.member, expected[i].*column.member)
          << table.name << " row " << i << " column " << column.name;
    });
  }
}

// A file version 1 wrote, with a run that finished no task, migrated on
// open: the same schema as a new store, and its run reads with the NULLs
// docs/sql.md promises for what was not recorded then.
TEST(StoreRecords, AMigratedVersionOneFileHasTheDescribedSchemaAndReadsWithNullsForWhatWasNotRecorded) {
  ScratchFolder scratch;
  const std::string path = scratch.path("old.db");
  execute_raw(path, std::string(test::kStoreSchemaV1) +
                        "INSERT INTO runs (policy, scenario, seed, layout, tasks_file, energy_preset, agvs, tasks, "
                        "tasks_completed, makespan_s, end_s, total_energy_j, energy_lower_bound_j, conflicts, "
                        "conflicts_vertex, conflicts_head_on, conflicts_following, deadlocks, wait_s, events, status, "
                        "wall_s) VALUES ('shortest', 'single', 1, 'l', 't', 'paper', 1, 1, 0, 0.0, 50.5, 1000.0, "
                        "800.0, 0, 0, 0, 0, 0, 0.0, 12, 'stalled', 0.1);"
                        "INSERT INTO tasks (run_id, task_index, task_id, agv, type, load_name, unload_name, load, "
                        "unload, payload_kg, release_s, start_s, pickup_s, complete_s, distance_m, energy_j, wait_s) "
                        "VALUES (1, 0, 'T1', 1, 'delivered', 'R1', 'D1', 'R1', NULL, NULL, 0.0, 1.0, NULL, NULL, 3.0, "
                        "100.0, 0.0);"
                        "PRAGMA user_version = 1;");
  const ResultStore store(path);
  expect_described_schema(store);

  const StoredRun run = store.read_run(1);
  EXPECT_EQ(run.run.status, "stalled");
  EXPECT_EQ(run.run.makespan_s, std::nullopt);  // no task finished: NULL since version 7, not 0
  EXPECT_EQ(run.run.dispatcher, std::nullopt);
  EXPECT_EQ(run.run.shift_s, std::nullopt);
  EXPECT_EQ(run.run.orders_refused, 0);
  EXPECT_EQ(run.run.orders_per_hour, 0.0);
  EXPECT_EQ(run.run.lead_mean_s, std::nullopt);
  EXPECT_EQ(run.run.work_lower_bound_j, std::nullopt);  // cut short before version 5: not comparable
  EXPECT_EQ(run.run.energy_ratio, std::nullopt);
  EXPECT_EQ(run.run.scenario_key, std::nullopt);
  EXPECT_EQ(run.run.batch_id, std::nullopt);
  const std::int64_t run_id = 1;
  expect_rows(kTasksTable, run.tasks,
              {{run_id, 0, "T1", 1, "delivered", "R1", "D1", "R1", std::nullopt, std::nullopt, 0.0, 1.0,
                std::nullopt, std::nullopt, 3.0, 100.0, 0.0, std::nullopt, 0, std::nullopt, std::nullopt,
                std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt}});
  EXPECT_TRUE(run.agv_states.empty());
  EXPECT_TRUE(store.read_trace(1).empty());
}

// The one-hour shift with every per-run table filled, NULLs included:
// conflicts, deadlocks (one unresolved), a second flat battery without an
// order, two gridlocks (one never freed) and a trace.
RunResult full_run() {
  RunResult r = test::one_hour_shift();
  r.status = RunStatus::gridlock;
  r.energy_lower_bound_j = 9'000.0;
  r.wait_s = 3.5;
  r.events = 321;
  r.wall_s = 0.25;
  r.conflicts_by_kind = {1, 1, 0};
  r.conflicts = {{12.5, ConflictKind::head_on, 0, 1, kA, 2, 3.5},
                 {40.0, ConflictKind::vertex, 1, 0, kNoNode, kNoAisle, 0.0}};
  r.deadlocks = {{50.0, {0, 1}, kA, 55.0, std::size_t{1}, "back-off to halt A"},
                 {60.0, {1, 0}, kNoNode, std::nullopt, std::nullopt, "none"}};
  r.agvs[0].distance_m = 120.5;
  r.agvs[0].energy_j = 7'000.0;
  r.agvs[0].energy_by_phase_j = {100.0, 2'000.0, 3'000.0, 1'900.0};  // idle, to_load, loaded, returning
  r.agvs[0].moving_s = 1'000.0;
  r.agvs[0].tasks_done = 1;
  r.agvs[0].decisions = 17;
  r.agvs[0].finished_s = 3'650.0;
  r.agvs[1].broken_s = 600.0;
  r.agvs[1].refused_moves = 4;
  r.flat_batteries.push_back({0, 3'650.0, kP1, std::nullopt});
  GridlockRecord freed{1500.0, 900.0, {0, 1}, {kA, kR1}, 2, 1600.0};
  GridlockRecord stuck{3000.0, 2400.0, {1}, {kD1}, 1, std::nullopt};
  r.gridlocks = {freed, stuck};
  return r;
}

const std::vector<TraceEvent> kTrace = {{0.0, TraceKind::place, 0, kP1, kNoNode, kNoAisle, 0.0},
                                        {1.0, TraceKind::depart, 0, kP1, kA, 0, 0.0},
                                        {2.0, TraceKind::turn, 1, kP2, kNoNode, kNoAisle, 1.5}};

RunInfo full_info() {
  RunInfo info = test::shift_info();
  info.params = {{"speed_mps", "1.5"}, {"energy", "physical"}};
  info.scenario_settings = {{"agv_count", "2"}, {"speed_mps", "9"}};  // speed_mps: params win
  info.work_done_lower_bound_j = 8'000.0;
  return info;
}

TEST(StoreRecords, ReadRunGivesBackEveryRowOfARunWithShiftsBreakdownsGridlocksAndNulls) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  test::write_shift(store);  // another run first: the reader keeps to its run
  const RunInfo info = full_info();
  const std::vector<Task> tasks = test::four_orders();
  const std::int64_t id = store.write_run(info, full_run(), test::shift_layout(), tasks, &kTrace);
  const StoredRun run = store.read_run(id);

  RunRow expected_run{
      .run_id = id, .created_at = run.run.created_at, .policy = "dstar-lite", .scenario = "shift", .seed = 3,
      .layout = "data/shift/layout", .tasks_file = "data/shift/orders.csv", .energy_preset = "physical",
      .agvs = 2, .tasks = 4, .tasks_completed = 2, .makespan_s = 80.0, .end_s = 3700.0, .total_energy_j = 12'000.0,
      .energy_lower_bound_j = 9'000.0, .conflicts = 2, .conflicts_vertex = 1, .conflicts_head_on = 1,
      .conflicts_following = 0, .deadlocks = 2, .wait_s = 3.5, .events = 321, .status = "gridlock", .wall_s = 0.25,
      .dispatcher = "fifo-nearest", .shift_s = 3600.0, .orders_refused = 1,
      // Leads 60 and 80 s: p50 = rank 1, p90 = p95 = rank 2; 2 orders and 12 kJ in a one-hour shift.
      .orders_per_hour = 2.0, .lead_p50_s = 60.0, .lead_p90_s = 80.0, .lead_p95_s = 80.0, .lead_max_s = 80.0,
      .lead_mean_s = 70.0, .energy_per_order_j = 6'000.0, .energy_per_hour_j = 12'000.0, .late_orders = 1,
      .max_charger_queue = 1, .flat_batteries = 2, .breakdowns = 2, .gridlocks = 2,
      .gridlock_s = 700.0 + 1300.0,  // freed after 700 s; the second held from 2400 s to the end at 3700 s
      .work_lower_bound_j = 8'000.0, .energy_ratio = 1.5,
      .scenario_key = scenario_fingerprint(test::shift_layout(), tasks, "physical", info.scenario_settings, ""),
      .batch_id = std::nullopt};
  expect_rows(kRunsTable, {run.run}, {expected_run});
  EXPECT_EQ(run.run.created_at.size(), std::string("2024-05-01T12:00:00.000Z").size()) << run.run.created_at;

  expect_rows(kRunParamsTable, run.params,
              {{id, "agv_count", "2"}, {id, "energy", "physical"}, {id, "speed_mps", "1.5"}});

  const auto none = std::nullopt;
  expect_rows(kTasksTable, run.tasks,
              {{id, 0, "O1", 1, "delivered", "R1", "D1", "R1", "D1", none, 0.0, 5.0, 6.0, 80.0, 0.0, 0.0, 0.0, 100.0,
                2, 5.0, 20.0, 30.0, 5.0, 15.0, 5.0, none},
               {id, 1, "O2", 2, "delivered", "R1", "D1", "R1", "D1", none, 10.0, 10.0, 11.0, 70.0, 0.0, 0.0, 0.0,
                50.0, 0, 0.0, 15.0, 25.0, 0.0, 15.0, 5.0, none},
               {id, 2, "O3", none, "delivered", "R1", "D1", none, none, none, 20.0, none, none, none, 0.0, 0.0, 0.0,
                none, 1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, "rack R1 is empty"},
               {id, 3, "O4", 2, "delivered", "R1", "D1", "R1", none, none, 30.0, 1600.0, none, none, 0.0, 0.0, 0.0,
                none, 0, 1570.0, 0.0, 0.0, 0.0, 0.0, 0.0, none}});

  expect_rows(kAgvsTable, run.agvs,
              {{id, 1, "P1", 120.5, 7'000.0, 2'000.0, 3'000.0, 1'900.0, 100.0, 1'000.0, 0.0, 0.0, 0.0, 0.0, 1, 17, 0,
                0, 3'650.0, 0.8, 2, 1, 0.0},
               {id, 2, "P2", 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0, 0, 4, none, 0.0, 0, 1,
                600.0}});

  expect_rows(kConflictsTable, run.conflicts,
              {{id, 0, 12.5, "head_on", 1, 2, "A", 2, 3.5}, {id, 1, 40.0, "vertex", 2, 1, none, none, 0.0}});
  expect_rows(kDeadlocksTable, run.deadlocks,
              {{id, 0, 50.0, "1,2", "A", 55.0, 2, "back-off to halt A"},
               {id, 1, 60.0, "2,1", none, none, none, "none"}});

  // One row per AGV and state, in the key's order: by AGV, then state name.
  std::vector<AgvStateRow> states;
  const RunResult written = full_run();
  for (std::int64_t agv = 1; agv <= 2; ++agv) {
    for (int s = 0; s < kAgvStateCount; ++s) {
      states.push_back({id, agv, std::string(to_string(static_cast<AgvState>(s))),
                        written.agvs[static_cast<std::size_t>(agv - 1)].state_s[static_cast<std::size_t>(s)]});
    }
  }
  std::sort(states.begin(), states.end(), [](const AgvStateRow& a, const AgvStateRow& b) {
    return std::tie(a.agv, a.state) < std::tie(b.agv, b.state);
  });
  expect_rows(kAgvStatesTable, run.agv_states, states);

  expect_rows(kChargesTable, run.charges,
              {{id, 0, 1, "C1", 1000.0, 1030.0, 2230.0, 30.0, 0.25, 0.95},
               {id, 1, 1, "C1", 3500.0, none, none, none, 0.3, 0.3}});
  expect_rows(kBreakdownsTable, run.breakdowns,
              {{id, 0, 2, 500.0, "A", none, 1100.0}, {id, 1, 1, 2500.0, "R1", "W1", 2600.0}});
  expect_rows(kFlatBatteriesTable, run.flat_batteries,
              {{id, 1, 3'650.0, "P1", none, none}, {id, 2, 1700.0, "D1", 3, "O4"}});
  expect_rows(kBatterySamplesTable, run.battery_samples,
              {{id, 0, 0.0, 1, 1.0}, {id, 0, 0.0, 2, 0.9}, {id, 1, 1800.0, 1, 0.3}, {id, 1, 1800.0, 2, 0.05},
               {id, 2, 3600.0, 1, 0.8}, {id, 2, 3600.0, 2, 0.0}});
  expect_rows(kChargerQueueTable, run.charger_queue,
              {{id, 0, 0.0, 0, 0}, {id, 1, 1800.0, 1, 1}, {id, 2, 3600.0, 0, 0}});
  expect_rows(kRackFillTable, run.rack_fill, {{id, 0, 0.0, "R1", 1}, {id, 1, 40.0, "R1", 0}});
  expect_rows(kGridlocksTable, run.gridlocks,
              {{id, 0, 1500.0, 900.0, 1600.0, 700.0, 2, "1,2"}, {id, 1, 3000.0, 2400.0, none, 1300.0, 1, "2"}});
  expect_rows(kGridlockAgvsTable, run.gridlock_agvs, {{id, 0, 1, "A"}, {id, 0, 2, "R1"}, {id, 1, 2, "D1"}});

  expect_rows(kEventsTable, store.read_trace(id),
              {{id, 0, 0.0, "place", 1, "P1", none, none, 0.0}, {id, 1, 1.0, "depart", 1, "P1", "A", 0, 0.0},
               {id, 2, 2.0, "turn", 2, "P2", none, none, 1.5}});
}

TEST(StoreRecords, ReadsWhatTheSqlSeesAndARunWithoutTraceHasNone) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t id = test::write_shift(store);
  const StoredRun run = store.read_run(id);
  const std::vector<std::string> run_id{std::to_string(id)};
  EXPECT_EQ(store.query("SELECT created_at, makespan_s FROM runs WHERE run_id = ?1", run_id),
            (Rows{{run.run.created_at, "80"}}));
  EXPECT_FALSE(run.run.energy_ratio.has_value());  // a shift cut off without a bound of its work: not comparable
  EXPECT_TRUE(run.conflicts.empty());
  EXPECT_TRUE(run.gridlocks.empty());
  EXPECT_TRUE(store.read_trace(id).empty());
  EXPECT_EQ(store.read_run(id), run);
}

TEST(StoreRecords, ReadingAnUnknownRunIsAStoreError) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  test::write_shift(store);
  for (const bool trace : {false, true}) {
    try {
      if (trace) {
        store.read_trace(42);
      } else {
        store.read_run(42);
      }
      ADD_FAILURE() << "run 42 was read";
    } catch (const StoreError& e) {
      EXPECT_NE(std::string(e.what()).find("runs: no run 42"), std::string::npos) << e.what();
    }
  }
  test::write_shift(store);  // the store still writes after a refused read
  EXPECT_EQ(store.query("SELECT count(*) FROM runs"), (Rows{{"2"}}));
}

}  // namespace
}  // namespace agvsim
