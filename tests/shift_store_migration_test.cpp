// Schema version 3's migration: a file as version 2 wrote it keeps its rows,
// gets the defaults and KPIs its rows allow, and takes shifts afterwards.
#include "agvsim/io/result_store.hpp"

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
using test::write_shift;

void execute_raw(const std::string& path, const char* sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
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

TEST(ShiftStoreMigration, AVersionTwoFileIsMigratedAndKeepsItsRows) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  write_version_two_file(path);
  ResultStore store(path);
  EXPECT_EQ(store.schema_version(), ResultStore::kSchemaVersion);  // through version 3 to the latest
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

TEST(ShiftStoreMigration, MigrationComputesNearestRankLeadTimesOfOldRuns) {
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

TEST(ShiftStoreMigration, AMigratedFileHasTheSchemaOfANewOne) {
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
