// The results store's schema as versions 1 and 2 of agvsim wrote it, frozen
// here so that migration tests start from a real old file rather than from a
// new one with parts dropped.
#pragma once

namespace agvsim::test {

// Version 1: runs and their child tables (PRAGMA user_version = 1).
inline constexpr const char* kStoreSchemaV1 = R"sql(
CREATE TABLE runs (
  run_id INTEGER PRIMARY KEY,
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  policy TEXT NOT NULL,
  scenario TEXT NOT NULL,
  seed INTEGER NOT NULL,
  layout TEXT NOT NULL,
  tasks_file TEXT NOT NULL,
  energy_preset TEXT NOT NULL,
  agvs INTEGER NOT NULL,
  tasks INTEGER NOT NULL,
  tasks_completed INTEGER NOT NULL,
  makespan_s REAL NOT NULL,
  end_s REAL NOT NULL,
  total_energy_j REAL NOT NULL,
  energy_lower_bound_j REAL NOT NULL,
  conflicts INTEGER NOT NULL,
  conflicts_vertex INTEGER NOT NULL,
  conflicts_head_on INTEGER NOT NULL,
  conflicts_following INTEGER NOT NULL,
  deadlocks INTEGER NOT NULL,
  wait_s REAL NOT NULL,
  events INTEGER NOT NULL,
  status TEXT NOT NULL,
  wall_s REAL NOT NULL
) STRICT;
CREATE TABLE run_params (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  key TEXT NOT NULL,
  value TEXT NOT NULL,
  PRIMARY KEY (run_id, key)
) STRICT;
CREATE TABLE tasks (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  task_index INTEGER NOT NULL,
  task_id TEXT NOT NULL,
  agv INTEGER,
  type TEXT NOT NULL,
  load_name TEXT NOT NULL,
  unload_name TEXT NOT NULL,
  load TEXT,
  unload TEXT,
  payload_kg REAL,
  release_s REAL NOT NULL,
  start_s REAL,
  pickup_s REAL,
  complete_s REAL,
  distance_m REAL NOT NULL,
  energy_j REAL NOT NULL,
  wait_s REAL NOT NULL,
  PRIMARY KEY (run_id, task_index)
) STRICT;
CREATE TABLE agvs (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  agv INTEGER NOT NULL,
  home_node TEXT,
  distance_m REAL NOT NULL,
  energy_j REAL NOT NULL,
  energy_to_load_j REAL NOT NULL,
  energy_loaded_j REAL NOT NULL,
  energy_returning_j REAL NOT NULL,
  energy_idle_j REAL NOT NULL,
  moving_s REAL NOT NULL,
  idle_s REAL NOT NULL,
  wait_s REAL NOT NULL,
  halt_s REAL NOT NULL,
  service_s REAL NOT NULL,
  tasks_done INTEGER NOT NULL,
  decisions INTEGER NOT NULL,
  invalid_moves INTEGER NOT NULL,
  refused_moves INTEGER NOT NULL,
  finished_s REAL,
  PRIMARY KEY (run_id, agv)
) STRICT;
CREATE TABLE conflicts (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  conflict_index INTEGER NOT NULL,
  time_s REAL NOT NULL,
  kind TEXT NOT NULL,
  agv INTEGER NOT NULL,
  blocker INTEGER NOT NULL,
  node TEXT,
  aisle INTEGER,
  duration_s REAL NOT NULL,
  PRIMARY KEY (run_id, conflict_index)
) STRICT;
CREATE TABLE deadlocks (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  deadlock_index INTEGER NOT NULL,
  time_s REAL NOT NULL,
  agvs TEXT NOT NULL,
  node TEXT,
  resolved_s REAL,
  mover INTEGER,
  resolution TEXT NOT NULL,
  PRIMARY KEY (run_id, deadlock_index)
) STRICT;
CREATE TABLE events (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  time_s REAL NOT NULL,
  kind TEXT NOT NULL,
  agv INTEGER NOT NULL,
  node TEXT,
  to_node TEXT,
  aisle INTEGER,
  value REAL NOT NULL,
  PRIMARY KEY (run_id, seq)
) STRICT;
)sql";

// What version 2 added on top of version 1: the training tables.
inline constexpr const char* kStoreSchemaV2Additions = R"sql(
CREATE TABLE training_runs (
  id INTEGER PRIMARY KEY,
  created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  policy TEXT NOT NULL,
  seed INTEGER NOT NULL,
  episodes INTEGER NOT NULL,
  epsilon REAL NOT NULL,
  layout TEXT NOT NULL,
  tasks_file TEXT NOT NULL,
  model_file TEXT,
  status TEXT NOT NULL
) STRICT;
CREATE TABLE training_episodes (
  run INTEGER NOT NULL REFERENCES training_runs(id) ON DELETE CASCADE,
  episode INTEGER NOT NULL,
  reward REAL NOT NULL,
  energy_j REAL NOT NULL,
  makespan_s REAL NOT NULL,
  tasks_completed INTEGER NOT NULL,
  conflicts INTEGER NOT NULL,
  collisions INTEGER NOT NULL,
  epsilon REAL NOT NULL,
  status TEXT NOT NULL,
  wall_s REAL NOT NULL,
  PRIMARY KEY (run, episode)
) STRICT;
)sql";

}  // namespace agvsim::test
