// Schema versions 5 and 6 of the results store (docs/sql.md): gridlocks, an
// energy ratio that is never below 1, and the scenario fingerprint. Private
// to the io library; kept apart
// from result_schema.cpp only so that file stays readable.
#pragma once

#include <string_view>

namespace agvsim {

// Version 5 adds the progress watchdog's gridlock episodes (RunResult::
// gridlocks): one row per episode in `gridlocks`, with its AGVs also as a
// text list (quick to read, like deadlocks.agvs), and one row per AGV and
// episode in `gridlock_agvs` with the node it stood at (to join and group
// by: "which nodes gridlock most"). runs gets the episode count and the time
// blocked, and the energy ratio the run is honestly compared by: over the
// bound of every task when it finished, over the bound of the work it did
// when it did not (core/lower_bound.hpp), NULL when not comparable. Runs of
// version 4 had no watchdog (0 episodes, 0 s) and only their finished runs
// get a ratio: their work-done bound cannot be computed in SQL.
inline constexpr std::string_view kSchemaV5 = R"sql(
ALTER TABLE runs ADD COLUMN gridlocks INTEGER NOT NULL DEFAULT 0;
ALTER TABLE runs ADD COLUMN gridlock_s REAL NOT NULL DEFAULT 0.0;
ALTER TABLE runs ADD COLUMN work_lower_bound_j REAL;
ALTER TABLE runs ADD COLUMN energy_ratio REAL;
CREATE TABLE gridlocks (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  gridlock_index INTEGER NOT NULL,
  time_s REAL NOT NULL,
  since_s REAL NOT NULL,
  freed_s REAL,
  blocked_s REAL NOT NULL,
  orders_affected INTEGER NOT NULL,
  agvs TEXT NOT NULL,
  PRIMARY KEY (run_id, gridlock_index)
) STRICT;
CREATE TABLE gridlock_agvs (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  gridlock_index INTEGER NOT NULL,
  agv INTEGER NOT NULL,
  node TEXT,
  PRIMARY KEY (run_id, gridlock_index, agv),
  FOREIGN KEY (run_id, gridlock_index) REFERENCES gridlocks(run_id, gridlock_index) ON DELETE CASCADE
) STRICT;
UPDATE runs SET work_lower_bound_j = energy_lower_bound_j
WHERE status = 'completed' AND tasks_completed >= tasks AND orders_refused = 0;
UPDATE runs SET energy_ratio = total_energy_j / work_lower_bound_j
WHERE work_lower_bound_j > 0 AND total_energy_j >= work_lower_bound_j;
)sql";

// Version 6 adds the scenario's identity (io/scenario_identity.hpp): the
// fingerprint of layout, tasks, fleet and settings, by which every view
// groups and pairs runs; runs.scenario becomes its readable name. Runs of
// version 5 have none (NULL) and are grouped by their label as before.
inline constexpr std::string_view kSchemaV6 = R"sql(
ALTER TABLE runs ADD COLUMN scenario_key TEXT;
CREATE INDEX runs_scenario_key ON runs(scenario_key);
)sql";

}  // namespace agvsim
