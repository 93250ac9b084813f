// Comparing result stores table by table, for tests that check two ways of
// producing the same runs (1 or 2 workers, a local sweep or mpirun) agree.
#pragma once

#include "agvsim/io/result_store.hpp"

#include <string>
#include <vector>

namespace agvsim::testing {

using Rows = std::vector<std::vector<std::string>>;

// Every table a sweep fills; the views are computed from these.
inline constexpr const char* kResultTables[] = {
    "runs",          "run_params",     "tasks",     "agvs",           "conflicts",     "deadlocks",
    "events",        "agv_states",     "charges",   "battery_samples", "charger_queue", "rack_fill",
    "breakdowns",    "flat_batteries", "training_runs", "training_episodes", "training_evaluations",
    "sweep_jobs",    "gridlocks",      "gridlock_agvs"};

// Every row of `table` without its wall-clock and process columns
// (created_at, wall_s, worker, and the owner's pid and host: the only ones
// allowed to differ), in a fixed order.
inline Rows table_without_clock(const ResultStore& store, const std::string& table) {
  std::string columns;
  for (const auto& row : store.query("SELECT name FROM pragma_table_info(?1) ORDER BY cid", {table})) {
    const std::string& c = row[0];
    if (c == "created_at" || c == "wall_s" || c == "worker" || c == "pid" || c == "host") continue;
    columns += (columns.empty() ? "" : ", ") + ("\"" + c + "\"");
  }
  return store.query("SELECT " + columns + " FROM \"" + table + "\" ORDER BY " + columns);
}

}  // namespace agvsim::testing
