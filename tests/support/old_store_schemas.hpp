// The results store's schema as versions 1, 2, 3 and 4 of agvsim wrote it,
// frozen here so that migration tests start from a real old file rather than
// from a new one with parts dropped.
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

// What version 3 added on top of version 2: the shift columns and tables and
// the view shift_kpis (without the back-fill of version 2's KPIs, which a
// file created at version 3 never needed).
inline constexpr const char* kStoreSchemaV3Additions = R"sql(
ALTER TABLE runs ADD COLUMN dispatcher TEXT;
ALTER TABLE runs ADD COLUMN shift_s REAL;
ALTER TABLE runs ADD COLUMN orders_refused INTEGER NOT NULL DEFAULT 0;
ALTER TABLE runs ADD COLUMN orders_per_hour REAL;
ALTER TABLE runs ADD COLUMN lead_p50_s REAL;
ALTER TABLE runs ADD COLUMN lead_p90_s REAL;
ALTER TABLE runs ADD COLUMN lead_p95_s REAL;
ALTER TABLE runs ADD COLUMN lead_max_s REAL;
ALTER TABLE runs ADD COLUMN lead_mean_s REAL;
ALTER TABLE runs ADD COLUMN energy_per_order_j REAL;
ALTER TABLE runs ADD COLUMN energy_per_hour_j REAL;
ALTER TABLE runs ADD COLUMN late_orders INTEGER NOT NULL DEFAULT 0;
ALTER TABLE runs ADD COLUMN max_charger_queue INTEGER NOT NULL DEFAULT 0;
ALTER TABLE runs ADD COLUMN flat_batteries INTEGER NOT NULL DEFAULT 0;
ALTER TABLE runs ADD COLUMN breakdowns INTEGER NOT NULL DEFAULT 0;
ALTER TABLE tasks ADD COLUMN due_s REAL;
ALTER TABLE tasks ADD COLUMN priority INTEGER NOT NULL DEFAULT 0;
ALTER TABLE tasks ADD COLUMN dispatch_wait_s REAL;
ALTER TABLE tasks ADD COLUMN travel_empty_s REAL;
ALTER TABLE tasks ADD COLUMN travel_loaded_s REAL;
ALTER TABLE tasks ADD COLUMN door_wait_s REAL;
ALTER TABLE tasks ADD COLUMN service_s REAL;
ALTER TABLE tasks ADD COLUMN other_s REAL;
ALTER TABLE tasks ADD COLUMN refused TEXT;
ALTER TABLE agvs ADD COLUMN final_soc REAL NOT NULL DEFAULT 1.0;
ALTER TABLE agvs ADD COLUMN charges INTEGER NOT NULL DEFAULT 0;
ALTER TABLE agvs ADD COLUMN breakdowns INTEGER NOT NULL DEFAULT 0;
CREATE TABLE agv_states (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  agv INTEGER NOT NULL,
  state TEXT NOT NULL,
  seconds REAL NOT NULL,
  PRIMARY KEY (run_id, agv, state)
) STRICT;
CREATE TABLE charges (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  charge_index INTEGER NOT NULL,
  agv INTEGER NOT NULL,
  charger TEXT,
  requested_s REAL NOT NULL,
  start_s REAL,
  end_s REAL,
  queue_s REAL,
  soc_start REAL NOT NULL,
  soc_end REAL NOT NULL,
  PRIMARY KEY (run_id, charge_index)
) STRICT;
CREATE TABLE breakdowns (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  breakdown_index INTEGER NOT NULL,
  agv INTEGER NOT NULL,
  time_s REAL NOT NULL,
  node TEXT,
  repair_node TEXT,
  repaired_s REAL,
  PRIMARY KEY (run_id, breakdown_index)
) STRICT;
CREATE TABLE flat_batteries (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  agv INTEGER NOT NULL,
  time_s REAL NOT NULL,
  node TEXT,
  task_index INTEGER,
  task_id TEXT,
  PRIMARY KEY (run_id, agv)
) STRICT;
CREATE TABLE battery_samples (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  sample INTEGER NOT NULL,
  time_s REAL NOT NULL,
  agv INTEGER NOT NULL,
  soc REAL NOT NULL,
  PRIMARY KEY (run_id, sample, agv)
) STRICT, WITHOUT ROWID;
CREATE TABLE charger_queue (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  sample INTEGER NOT NULL,
  time_s REAL NOT NULL,
  queue_length INTEGER NOT NULL,
  chargers_busy INTEGER NOT NULL,
  PRIMARY KEY (run_id, sample)
) STRICT;
CREATE TABLE rack_fill (
  run_id INTEGER NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  change_index INTEGER NOT NULL,
  time_s REAL NOT NULL,
  node TEXT NOT NULL,
  fill INTEGER NOT NULL,
  PRIMARY KEY (run_id, change_index)
) STRICT;
CREATE VIEW shift_kpis AS
SELECT run_id, policy, dispatcher, tasks AS orders, tasks_completed AS completed, orders_refused AS refused,
       orders_per_hour, lead_p50_s, lead_p90_s, lead_p95_s, lead_max_s, lead_mean_s,
       energy_per_order_j, energy_per_hour_j
FROM runs;
)sql";

// What version 4 added on top of version 3: the greedy evaluations during
// training and the training runs' kept evaluation, action space and reward.
inline constexpr const char* kStoreSchemaV4Additions = R"sql(
ALTER TABLE training_runs ADD COLUMN best_after_episodes INTEGER;
ALTER TABLE training_runs ADD COLUMN actions TEXT;
ALTER TABLE training_runs ADD COLUMN reward_kind TEXT;
CREATE TABLE training_evaluations (
  run INTEGER NOT NULL REFERENCES training_runs(id) ON DELETE CASCADE,
  after_episodes INTEGER NOT NULL,
  tasks_completed INTEGER,
  energy_j REAL,
  makespan_s REAL,
  conflicts INTEGER,
  collisions INTEGER,
  reward REAL,
  status TEXT,
  wall_s REAL,
  best INTEGER NOT NULL CHECK (best IN (0, 1)),
  PRIMARY KEY (run, after_episodes)
) STRICT;
)sql";

}  // namespace agvsim::test
