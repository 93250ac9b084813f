#include "agvsim/io/result_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;

// A fresh directory per test; the pid keeps parallel build trees apart.
class ResultStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_result_store_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string db_path() const { return (dir_ / "results.db").string(); }

  fs::path dir_;
};

// P1, P2 (parks) - A (waypoint) - R1 (rack), D1 (door).
Layout small_layout() {
  Layout layout;
  const NodeIndex p1 = layout.add_node({"P1", NodeKind::park, {0.0, 0.0}, {}});
  const NodeIndex p2 = layout.add_node({"P2", NodeKind::park, {0.0, 2.0}, {}});
  const NodeIndex a = layout.add_node({"A", NodeKind::waypoint, {2.0, 0.0}, {}});
  const NodeIndex r1 = layout.add_node({"R1", NodeKind::rack, {4.0, 0.0}, {}});
  const NodeIndex d1 = layout.add_node({"D1", NodeKind::door, {4.0, 2.0}, {"Door"}});
  layout.add_aisle({p1, a, 2.0});
  layout.add_aisle({p2, a, 2.5});
  layout.add_aisle({a, r1, 2.0});
  layout.add_aisle({a, d1, 2.5});
  return layout;
}

constexpr NodeIndex kP1 = 0, kP2 = 1, kA = 2, kR1 = 3, kD1 = 4;

std::vector<Task> two_tasks() {
  Task t1{"T1", TaskType::delivered, "R1", "Door", {kR1}, {kD1}, 0.0, 120.5, std::nullopt, std::nullopt, 0};
  Task t2{"T2", TaskType::relocated, "D1", "R1", {kD1}, {kR1}, 5.5, std::nullopt, std::size_t{1}, std::nullopt, 0};
  return {t1, t2};
}

RunInfo paper_info() {
  RunInfo info;
  info.policy = "dstar-lite";
  info.layout = "data/paper/layout";
  info.tasks_file = "data/paper/tasks.csv";
  info.seed = 42;
  info.energy_preset = "paper";
  info.params = {{"agvs", "2"}, {"speed_mps", "1.5"}};
  info.scenario = "paper";
  return info;
}

// Two AGVs, T1 finished by AGV 1, T2 started by AGV 2 but cut off by the time limit.
RunResult two_agv_result() {
  RunResult r;
  r.status = RunStatus::sim_time_limit;
  r.makespan_s = 40.25;
  r.end_s = 60.5;
  r.total_energy_j = 1234.5;
  r.energy_lower_bound_j = 800.25;
  r.tasks_completed = 1;
  r.conflicts_by_kind = {0, 1, 0};
  r.wait_s = 3.5;
  r.events = 17;
  r.wall_s = 0.125;

  TaskRecord t1;
  t1.task = 0;
  t1.agv = 0;
  t1.load_node = kR1;
  t1.unload_node = kD1;
  t1.release_s = 0.0;
  t1.start_s = 0.5;
  t1.pickup_s = 12.5;
  t1.complete_s = 40.25;
  t1.distance_m = 9.5;
  t1.energy_j = 700.5;
  t1.wait_s = 3.5;
  TaskRecord t2;
  t2.task = 1;
  t2.agv = 1;
  t2.load_node = kD1;
  t2.release_s = 5.5;
  t2.start_s = 6.5;
  t2.distance_m = 2.5;
  t2.energy_j = 100.25;
  r.tasks = {t1, t2};

  AgvRecord a1;
  a1.home_node = kP1;
  a1.distance_m = 13.5;
  a1.energy_j = 900.5;
  a1.energy_by_phase_j = {10.5, 300.25, 400.5, 189.25};  // idle, to_load, loaded, returning
  a1.moving_s = 30.5;
  a1.wait_s = 3.5;
  a1.halt_s = 1.25;
  a1.service_s = 8.5;
  a1.idle_s = 16.75;
  a1.tasks_done = 1;
  a1.decisions = 21;
  a1.invalid_moves = 2;
  a1.refused_moves = 3;
  a1.finished_s = 55.5;
  AgvRecord a2;
  a2.home_node = kP2;
  a2.distance_m = 2.5;
  a2.energy_j = 334.0;
  a2.decisions = 4;
  r.agvs = {a1, a2};

  r.conflicts = {{20.5, ConflictKind::head_on, 0, 1, kA, 2, 3.5}};
  DeadlockRecord d;
  d.time_s = 30.5;
  d.agvs = {0, 1};
  d.node = kA;
  d.resolved_s = 32.5;
  d.mover = 1;
  d.resolution = "back-off to halt P2";
  r.deadlocks = {d};
  return r;
}

std::vector<TraceEvent> three_events() {
  return {{0.0, TraceKind::place, 0, kP1, kNoNode, kNoAisle, 0.0},
          {0.5, TraceKind::depart, 0, kP1, kA, 0, 0.0},
          {5.5, TraceKind::task_release, 1, kNoNode, kNoNode, kNoAisle, 1.0}};
}

std::int64_t count(const ResultStore& store, const std::string& table) {
  return std::stoll(store.query("SELECT count(*) FROM " + table).at(0).at(0));
}

const std::vector<std::string> kTables = {"runs",      "run_params", "tasks",    "agvs",         "conflicts",
                                          "deadlocks", "events",     "gridlocks", "gridlock_agvs"};

std::vector<std::int64_t> row_counts(const ResultStore& store) {
  std::vector<std::int64_t> counts;
  for (const std::string& table : kTables) counts.push_back(count(store, table));
  return counts;
}

TEST_F(ResultStoreTest, WritesTheRunSummary) {
  ResultStore store(db_path());
  const std::int64_t id = store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  const Rows rows = store.query(
      "SELECT policy, scenario, seed, layout, tasks_file, energy_preset, agvs, tasks, tasks_completed, makespan_s, "
      "end_s, total_energy_j, energy_lower_bound_j, conflicts, conflicts_vertex, conflicts_head_on, "
      "conflicts_following, deadlocks, wait_s, events, status, wall_s, created_at LIKE '20__-__-__T%Z' "
      "FROM runs WHERE run_id = ?",
      {std::to_string(id)});
  const Rows expected = {{"dstar-lite", "paper", "42", "data/paper/layout", "data/paper/tasks.csv", "paper", "2",
                          "2", "1", "40.25", "60.5", "1234.5", "800.25", "1", "0", "1", "0", "1", "3.5", "17",
                          "sim_time_limit", "0.125", "1"}};
  EXPECT_EQ(rows, expected);
  EXPECT_EQ(store.query("SELECT key, value FROM run_params WHERE run_id = ? ORDER BY key", {std::to_string(id)}),
            (Rows{{"agvs", "2"}, {"speed_mps", "1.5"}}));
}

TEST_F(ResultStoreTest, WritesTasksWithNodeIdsOneBasedAgvsAndNullForWhatWasNotReached) {
  ResultStore store(db_path());
  store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  const Rows rows = store.query(
      "SELECT task_index, task_id, agv, type, load_name, unload_name, load, unload, payload_kg, release_s, "
      "start_s, pickup_s, complete_s, distance_m, energy_j, wait_s, complete_s IS NULL, unload IS NULL "
      "FROM tasks ORDER BY task_index");
  const Rows expected = {
      {"0", "T1", "1", "delivered", "R1", "Door", "R1", "D1", "120.5", "0", "0.5", "12.5", "40.25", "9.5", "700.5",
       "3.5", "0", "0"},
      {"1", "T2", "2", "relocated", "D1", "R1", "D1", "", "", "5.5", "6.5", "", "", "2.5", "100.25", "0", "1",
       "1"}};
  EXPECT_EQ(rows, expected);
}

TEST_F(ResultStoreTest, WritesAgvsWithEnergyByPhase) {
  ResultStore store(db_path());
  store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  const Rows rows = store.query(
      "SELECT agv, home_node, distance_m, energy_j, energy_to_load_j, energy_loaded_j, energy_returning_j, "
      "energy_idle_j, moving_s, idle_s, wait_s, halt_s, service_s, tasks_done, decisions, invalid_moves, "
      "refused_moves, finished_s, finished_s IS NULL FROM agvs ORDER BY agv");
  const Rows expected = {
      {"1", "P1", "13.5", "900.5", "300.25", "400.5", "189.25", "10.5", "30.5", "16.75", "3.5", "1.25", "8.5", "1",
       "21", "2", "3", "55.5", "0"},
      {"2", "P2", "2.5", "334", "0", "0", "0", "0", "0", "0", "0", "0", "0", "0", "4", "0", "0", "", "1"}};
  EXPECT_EQ(rows, expected);
}

TEST_F(ResultStoreTest, WritesConflictsAndDeadlocksWithOneBasedAgvs) {
  ResultStore store(db_path());
  store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  EXPECT_EQ(store.query("SELECT conflict_index, time_s, kind, agv, blocker, node, aisle, duration_s FROM conflicts"),
            (Rows{{"0", "20.5", "head_on", "1", "2", "A", "2", "3.5"}}));
  EXPECT_EQ(
      store.query("SELECT deadlock_index, time_s, agvs, node, resolved_s, mover, resolution FROM deadlocks"),
      (Rows{{"0", "30.5", "1,2", "A", "32.5", "2", "back-off to halt P2"}}));
}

TEST_F(ResultStoreTest, KeepsDoublesExactly) {
  ResultStore store(db_path());
  RunResult result = two_agv_result();
  result.total_energy_j = 0.1 + 0.2;
  store.write_run(paper_info(), result, small_layout(), two_tasks());
  EXPECT_EQ(std::stod(store.query("SELECT total_energy_j FROM runs").at(0).at(0)), 0.1 + 0.2);
}

TEST_F(ResultStoreTest, GivesTwoRunsDistinctIds) {
  ResultStore store(db_path());
  const std::int64_t first = store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  const std::int64_t second = store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  EXPECT_NE(first, second);
  EXPECT_EQ(store.query("SELECT run_id, count(*) FROM tasks GROUP BY run_id ORDER BY run_id"),
            (Rows{{std::to_string(first), "2"}, {std::to_string(second), "2"}}));
}

TEST_F(ResultStoreTest, RefusesNaNInTheSummaryAndWritesNothingOfTheRun) {
  ResultStore store(db_path());
  RunResult result = two_agv_result();
  result.total_energy_j = std::numeric_limits<double>::quiet_NaN();
  try {
    store.write_run(paper_info(), result, small_layout(), two_tasks(), nullptr);
    FAIL() << "a NaN energy was stored";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(db_path()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("runs.total_energy_j"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos) << e.what();
  }
  EXPECT_EQ(row_counts(store), std::vector<std::int64_t>(kTables.size(), 0));
}

TEST_F(ResultStoreTest, RollsBackTheWholeRunWhenALaterRowIsRefused) {
  ResultStore store(db_path());
  const auto events = three_events();
  store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks(), &events);
  const std::vector<std::int64_t> after_first = row_counts(store);

  RunResult infinite_task = two_agv_result();
  infinite_task.tasks[1].energy_j = std::numeric_limits<double>::infinity();
  EXPECT_THROW(store.write_run(paper_info(), infinite_task, small_layout(), two_tasks(), &events), StoreError);
  auto nan_event = events;
  nan_event.back().value = std::nan("");
  EXPECT_THROW(store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks(), &nan_event), StoreError);
  EXPECT_EQ(row_counts(store), after_first);

  // The store stays usable after a refused run.
  store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks(), &events);
  EXPECT_EQ(count(store, "runs"), 2);
  EXPECT_EQ(count(store, "events"), 6);
}

TEST_F(ResultStoreTest, NamesTheTableAndColumnOfARefusedValue) {
  ResultStore store(db_path());
  RunResult bad_node = two_agv_result();
  bad_node.conflicts[0].node = 99;
  EXPECT_THROW(
      {
        try {
          store.write_run(paper_info(), bad_node, small_layout(), two_tasks());
        } catch (const StoreError& e) {
          EXPECT_NE(std::string(e.what()).find("conflicts.node: node index 99"), std::string::npos) << e.what();
          throw;
        }
      },
      StoreError);
  RunInfo huge_seed = paper_info();
  huge_seed.seed = std::numeric_limits<std::uint64_t>::max();
  EXPECT_THROW(store.write_run(huge_seed, two_agv_result(), small_layout(), two_tasks()), StoreError);
  RunInfo repeated_key = paper_info();
  repeated_key.params.emplace_back("agvs", "3");
  EXPECT_THROW(store.write_run(repeated_key, two_agv_result(), small_layout(), two_tasks()), StoreError);
  EXPECT_THROW(store.write_run(paper_info(), two_agv_result(), small_layout(), {two_tasks()[0]}), StoreError);
  EXPECT_EQ(row_counts(store), std::vector<std::int64_t>(kTables.size(), 0));
}

TEST_F(ResultStoreTest, WritesTraceEventsOnlyWhenAsked) {
  ResultStore store(db_path());
  const auto events = three_events();
  const std::int64_t without = store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  const std::int64_t with = store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks(), &events);
  EXPECT_EQ(store.query("SELECT count(*) FROM events WHERE run_id = ?", {std::to_string(without)}),
            (Rows{{"0"}}));
  EXPECT_EQ(store.query("SELECT seq, time_s, kind, agv, node, to_node, aisle, value FROM events WHERE run_id = ? "
                        "ORDER BY seq",
                        {std::to_string(with)}),
            (Rows{{"0", "0", "place", "1", "P1", "", "", "0"},
                  {"1", "0.5", "depart", "1", "P1", "A", "0", "0"},
                  {"2", "5.5", "task_release", "2", "", "", "", "1"}}));
}

TEST_F(ResultStoreTest, ReopeningKeepsTheDataAndTheSchemaVersion) {
  std::int64_t first = 0;
  {
    ResultStore store(db_path());
    EXPECT_EQ(store.schema_version(), ResultStore::kSchemaVersion);
    first = store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  }
  ResultStore reopened(db_path());
  EXPECT_EQ(reopened.schema_version(), ResultStore::kSchemaVersion);
  EXPECT_EQ(reopened.query("SELECT run_id, policy, total_energy_j FROM runs"),
            (Rows{{std::to_string(first), "dstar-lite", "1234.5"}}));
  EXPECT_EQ(count(reopened, "tasks"), 2);
  EXPECT_GT(reopened.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks()), first);
}

TEST_F(ResultStoreTest, UsesWalJournalAndForeignKeys) {
  ResultStore store(db_path());
  EXPECT_EQ(store.query("SELECT * FROM pragma_journal_mode"), (Rows{{"wal"}}));
  EXPECT_EQ(store.query("SELECT * FROM pragma_foreign_keys"), (Rows{{"1"}}));
  EXPECT_EQ(store.query("SELECT * FROM pragma_busy_timeout"), (Rows{{"10000"}}));
}

TEST_F(ResultStoreTest, FindsEveryChildTableRowsOfARunThroughAnIndex) {
  ResultStore store(db_path());
  for (const std::string& table : kTables) {
    if (table == "runs") continue;
    const Rows plan = store.query("EXPLAIN QUERY PLAN SELECT * FROM " + table + " WHERE run_id = ?1", {"1"});
    ASSERT_EQ(plan.size(), 1U) << table;
    const std::string& detail = plan[0].back();
    EXPECT_EQ(detail.rfind("SEARCH " + table + " USING", 0), 0U) << detail;
    EXPECT_NE(detail.find("(run_id=?)"), std::string::npos) << detail;
  }
}

TEST_F(ResultStoreTest, DeletingARunDeletesItsRows) {
  {
    ResultStore store(db_path());
    const auto events = three_events();
    store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks(), &events);
  }
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(db_path().c_str(), &raw), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(raw, "PRAGMA foreign_keys = ON; DELETE FROM runs;", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  ResultStore store(db_path());
  EXPECT_EQ(row_counts(store), std::vector<std::int64_t>(kTables.size(), 0));
}

void set_up_foreign_file(const std::string& path, const char* sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
}

std::string open_error(const std::string& path) {
  try {
    ResultStore store(path);
  } catch (const StoreError& e) {
    return e.what();
  }
  return "(opened)";
}

TEST_F(ResultStoreTest, RefusesAFileWithANewerSchemaVersion) {
  const std::int64_t newer = ResultStore::kSchemaVersion + 1;
  set_up_foreign_file(db_path(), ("PRAGMA user_version = " + std::to_string(newer)).c_str());
  const std::string message = open_error(db_path());
  EXPECT_NE(message.find(db_path()), std::string::npos) << message;
  EXPECT_NE(message.find("schema version " + std::to_string(newer) + " is newer"), std::string::npos) << message;
}

TEST_F(ResultStoreTest, RefusesADatabaseOfAnotherProgram) {
  set_up_foreign_file(db_path(), "CREATE TABLE inventory (sku TEXT)");
  const std::string message = open_error(db_path());
  EXPECT_NE(message.find("not an agvsim results store"), std::string::npos) << message;
}

TEST_F(ResultStoreTest, RefusesAFileThatIsNotADatabase) {
  std::ofstream(db_path()) << "run,energy\n1,2\n" << std::string(600, 'x');
  const std::string message = open_error(db_path());
  EXPECT_NE(message.find(db_path()), std::string::npos) << message;
  EXPECT_NE(message.find("file is not a database"), std::string::npos) << message;
}

TEST_F(ResultStoreTest, NamesAMissingDirectory) {
  const std::string path = (dir_ / "no-such-dir" / "results.db").string();
  const std::string message = open_error(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir_ / "no-such-dir"));
}

TEST_F(ResultStoreTest, QueryBindsParametersAndOnlyReads) {
  ResultStore store(db_path());
  RunInfo info = paper_info();
  info.policy = "o'brien; DROP TABLE runs";
  store.write_run(info, two_agv_result(), small_layout(), two_tasks());
  EXPECT_EQ(store.query("SELECT count(*) FROM runs WHERE policy = ?", {info.policy}), (Rows{{"1"}}));
  EXPECT_THROW(store.query("DELETE FROM runs"), StoreError);
  EXPECT_THROW(store.query("SELECT 1; DELETE FROM runs"), StoreError);
  EXPECT_THROW(store.query("SELECT ?1", {}), StoreError);
  EXPECT_THROW(store.query("BEGIN"), StoreError);
  EXPECT_EQ(count(store, "runs"), 1);
  // The refused BEGIN left no transaction open behind it.
  store.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  EXPECT_EQ(count(store, "runs"), 2);
}

TEST_F(ResultStoreTest, TwoStoresOnOneFileBothWrite) {
  ResultStore first(db_path());
  ResultStore second(db_path());
  const std::int64_t a = first.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  const std::int64_t b = second.write_run(paper_info(), two_agv_result(), small_layout(), two_tasks());
  EXPECT_NE(a, b);
  EXPECT_EQ(count(first, "runs"), 2);
}

}  // namespace
}  // namespace agvsim
