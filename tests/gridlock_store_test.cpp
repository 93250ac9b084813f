// Schema version 5: gridlock episodes in the store (gridlocks, gridlock_agvs,
// runs.gridlocks and gridlock_s), the energy ratio that is never below 1,
// the migration from version 4, merging, and the report views' count of
// unfinished runs.
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/store_merge.hpp"

#include "io_test_files.hpp"
#include "support/old_store_schemas.hpp"
#include "support/shift_run.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;
using test::ScratchFolder;

void execute_raw(const std::string& path, const char* sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
}

// The one-hour shift, stuck twice: freed once, then for good.
RunResult gridlocked_shift() {
  RunResult r = test::one_hour_shift();
  r.status = RunStatus::gridlock;
  GridlockRecord freed;
  freed.time_s = 1500.0;
  freed.since_s = 900.0;
  freed.agvs = {0, 1};
  freed.nodes = {test::kA, test::kR1};
  freed.orders_affected = 2;
  freed.freed_s = 1600.0;
  GridlockRecord stuck;
  stuck.time_s = 3000.0;
  stuck.since_s = 2400.0;
  stuck.agvs = {1};
  stuck.nodes = {test::kD1};
  stuck.orders_affected = 1;
  r.gridlocks = {freed, stuck};
  return r;
}

TEST(GridlockStore, WritesEachEpisodeWithItsAgvsAndNodes) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  EXPECT_EQ(store.schema_version(), ResultStore::kSchemaVersion);
  const std::int64_t run = test::write_shift(store, gridlocked_shift());
  const std::vector<std::string> id{std::to_string(run)};
  // blocked_s: 900 -> 1600 freed; 2400 -> the run's end at 3700, never freed.
  EXPECT_EQ(store.query("SELECT gridlock_index, time_s, since_s, freed_s, blocked_s, orders_affected, agvs "
                        "FROM gridlocks WHERE run_id = ?1 ORDER BY gridlock_index",
                        id),
            (Rows{{"0", "1500", "900", "1600", "700", "2", "1,2"}, {"1", "3000", "2400", "", "1300", "1", "2"}}));
  EXPECT_EQ(store.query("SELECT gridlock_index, agv, node FROM gridlock_agvs WHERE run_id = ?1 "
                        "ORDER BY gridlock_index, agv",
                        id),
            (Rows{{"0", "1", "A"}, {"0", "2", "R1"}, {"1", "2", "D1"}}));
  EXPECT_EQ(store.query("SELECT status, gridlocks, gridlock_s FROM runs WHERE run_id = ?1", id),
            (Rows{{"gridlock", "2", "2000"}}));
}

TEST(GridlockStore, ARunWithoutGridlocksHasNoneAndDeletingARunDeletesItsEpisodes) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  {
    ResultStore store(path);
    test::write_shift(store);
    test::write_shift(store, gridlocked_shift());
    EXPECT_EQ(store.query("SELECT run_id, gridlocks, gridlock_s FROM runs ORDER BY run_id"),
              (Rows{{"1", "0", "0"}, {"2", "2", "2000"}}));
  }
  execute_raw(path, "PRAGMA foreign_keys = ON; DELETE FROM runs WHERE run_id = 2;");
  const ResultStore store(path);
  EXPECT_EQ(store.query("SELECT count(*) FROM gridlocks"), (Rows{{"0"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM gridlock_agvs"), (Rows{{"0"}}));
}

TEST(GridlockStore, AGridlockWithoutOneNodePerAgvIsRefusedAndNothingIsWritten) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  RunResult bad = gridlocked_shift();
  bad.gridlocks[0].nodes.pop_back();
  try {
    test::write_shift(store, bad);
    FAIL() << "a gridlock with 2 AGVs and 1 node was stored";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("gridlocks.agvs: gridlock 0 names 2 AGVs but 1 nodes"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(store.query("SELECT count(*) FROM runs"), (Rows{{"0"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM gridlocks"), (Rows{{"0"}}));
}

TEST(GridlockStore, TheEnergyRatioOfARunCutShortIsOverItsWorkOrNull) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  RunResult cut = gridlocked_shift();  // 12 kJ spent; the bound of every order would be 20 kJ
  cut.energy_lower_bound_j = 20'000.0;
  const std::int64_t unknown = test::write_shift(store, cut);
  RunInfo info = test::shift_info();
  info.work_done_lower_bound_j = 4'000.0;
  const std::int64_t known = store.write_run(info, cut, test::shift_layout(), test::four_orders());
  info.work_done_lower_bound_j = 15'000.0;  // above the energy spent
  const std::int64_t above = store.write_run(info, cut, test::shift_layout(), test::four_orders());
  EXPECT_EQ(store.query("SELECT run_id, energy_lower_bound_j, work_lower_bound_j, energy_ratio FROM runs "
                        "ORDER BY run_id"),
            (Rows{{std::to_string(unknown), "20000", "", ""},
                  {std::to_string(known), "20000", "4000", "3"},
                  {std::to_string(above), "20000", "15000", ""}}));
}

TEST(GridlockStore, AFinishedRunsRatioIsOverTheBoundOfEveryTask) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  RunResult done = test::one_hour_shift();
  done.status = RunStatus::completed;
  done.tasks_completed = 4;
  done.orders_refused = 0;
  done.energy_lower_bound_j = 8'000.0;
  RunInfo info = test::shift_info();
  info.work_done_lower_bound_j = 1.0;  // ignored: the run finished
  store.write_run(info, done, test::shift_layout(), test::four_orders());
  EXPECT_EQ(store.query("SELECT work_lower_bound_j, energy_ratio FROM runs"), (Rows{{"8000", "1.5"}}));
}

TEST(GridlockStore, ThePolicyComparisonCountsUnfinishedAndGridlockedRuns) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  test::write_shift(store);                      // shift_end: a normal end
  test::write_shift(store, gridlocked_shift());  // gridlocked, 2000 s blocked
  RunResult limit = test::one_hour_shift();
  limit.status = RunStatus::sim_time_limit;
  test::write_shift(store, limit);
  EXPECT_EQ(store.query("SELECT runs, unfinished_runs, gridlocked_runs, gridlocks_mean, gridlock_s_mean, "
                        "energy_ratio_mean IS NULL FROM policy_comparison"),
            (Rows{{"3", "2", "1", "0.6666666666666666", "666.6666666666666", "1"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM paired_comparison"), (Rows{{"0"}}));
}

// A file as version 4 wrote it: a finished run and one cut short by the
// clock, which had finished `cut_short_tasks` tasks (version 4 wrote a
// makespan of 0 when it had none).
void write_version_four_file(const std::string& path, int cut_short_tasks = 1) {
  const std::string cut_short = cut_short_tasks > 0 ? std::to_string(cut_short_tasks) + ", 40.5" : "0, 0.0";
  execute_raw(path, test::kStoreSchemaV1);
  execute_raw(path, test::kStoreSchemaV2Additions);
  execute_raw(path, test::kStoreSchemaV3Additions);
  execute_raw(path, test::kStoreSchemaV4Additions);
  const std::string runs =
      "INSERT INTO runs (policy, scenario, seed, layout, tasks_file, energy_preset, agvs, tasks, "
      "tasks_completed, makespan_s, end_s, total_energy_j, energy_lower_bound_j, conflicts, "
      "conflicts_vertex, conflicts_head_on, conflicts_following, deadlocks, wait_s, events, status, "
      "wall_s, dispatcher) VALUES "
      "('shortest', 'old', 1, 'l', 't', 'paper', 1, 2, 2, 40.5, 50.5, 1000.0, 800.0, 0, 0, 0, 0, 0, 0.0, "
      "12, 'completed', 0.1, 'fixed'),"
      "('shortest', 'old', 2, 'l', 't', 'paper', 1, 2, " +
      cut_short +
      ", 50.5, 784.0, 1000.0, 0, 0, 0, 0, 0, 0.0, 12, 'sim_time_limit', 0.1, 'fixed');"
      "PRAGMA user_version = 4;";
  execute_raw(path, runs.c_str());
}

TEST(GridlockStoreMigration, AVersionFourFileGetsNoGridlocksAndARatioOnlyWhereItFinished) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  write_version_four_file(path);
  ResultStore store(path);
  EXPECT_EQ(store.schema_version(), ResultStore::kSchemaVersion);
  // The run cut short kept its 0.784 against the bound of every task in version 4; now it is not comparable.
  EXPECT_EQ(store.query("SELECT run_id, status, gridlocks, gridlock_s, work_lower_bound_j, energy_ratio FROM runs "
                        "ORDER BY run_id"),
            (Rows{{"1", "completed", "0", "0", "800", "1.25"}, {"2", "sim_time_limit", "0", "0", "", ""}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM gridlocks"), (Rows{{"0"}}));
  EXPECT_EQ(store.query("SELECT energy_ratio_mean FROM policy_comparison"), (Rows{{"1.25"}}));
  // It takes a gridlocked run like a new file.
  const std::int64_t run = test::write_shift(store, gridlocked_shift());
  EXPECT_EQ(run, 3);
  EXPECT_EQ(store.query("SELECT count(*) FROM gridlock_agvs WHERE run_id = 3"), (Rows{{"3"}}));
}

TEST(GridlockStoreMigration, AMigratedVersionFourFileHasTheSchemaOfANewOne) {
  ScratchFolder scratch;
  const std::string old_path = scratch.path("old.db");
  write_version_four_file(old_path);
  const std::string schema_sql =
      "SELECT type, name, tbl_name, sql FROM sqlite_schema WHERE name NOT LIKE 'sqlite_%' ORDER BY name";
  const ResultStore migrated(old_path);
  const ResultStore fresh(scratch.path("new.db"));
  EXPECT_EQ(migrated.query(schema_sql), fresh.query(schema_sql));
}

TEST(GridlockStoreMerge, CopiesTheEpisodesWithTheirRunsIdsShifted) {
  ScratchFolder scratch;
  const std::string out = scratch.path("out.db");
  const std::string shard = scratch.path("shard.db");
  {
    ResultStore a(out);
    test::write_shift(a, gridlocked_shift());
    ResultStore b(shard);
    test::write_shift(b);
    test::write_shift(b, gridlocked_shift());
  }
  const MergeCounts counts = merge_store(out, shard);
  EXPECT_EQ(counts.runs, 2u);
  const ResultStore merged(out);
  EXPECT_EQ(merged.query("SELECT run_id, count(*) FROM gridlocks GROUP BY run_id ORDER BY run_id"),
            (Rows{{"1", "2"}, {"3", "2"}}));
  EXPECT_EQ(merged.query("SELECT run_id, gridlock_index, agv, node FROM gridlock_agvs WHERE run_id = 3 "
                         "ORDER BY gridlock_index, agv"),
            (Rows{{"3", "0", "1", "A"}, {"3", "0", "2", "R1"}, {"3", "1", "2", "D1"}}));
}

}  // namespace
}  // namespace agvsim

namespace agvsim {
namespace {

// Version 7: a run of an older file where no task finished had makespan 0;
// migrated, it has none (NULL), and new runs of that kind can be written.
TEST(BatchStoreMigration, AnOlderRunWithoutAFinishedTaskHasNoMakespan) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  write_version_four_file(path, 0);
  ResultStore store(path);
  EXPECT_EQ(store.query("SELECT run_id, makespan_s, batch_id FROM runs ORDER BY run_id"),
            (Rows{{"1", "40.5", ""}, {"2", "", ""}}));
  EXPECT_EQ(store.query("SELECT makespan_mean_s FROM policy_comparison"), (Rows{{"40.5"}}));  // 0 is not averaged in
  EXPECT_EQ(store.query("SELECT \"notnull\" FROM pragma_table_info('runs') WHERE name = 'makespan_s'"),
            (Rows{{"0"}}));
  EXPECT_EQ(store.query("PRAGMA integrity_check"), (Rows{{"ok"}}));
}

}  // namespace
}  // namespace agvsim
