// The results store's schema and its versions (PRAGMA user_version).
#include "result_schema.hpp"
#include "result_schema_v5.hpp"
#include "result_schema_v7.hpp"
#include "result_schema_v8.hpp"
#include "result_schema_v9.hpp"
#include "result_views.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <optional>
#include <string_view>
#include <thread>

namespace agvsim {

namespace {

// Schema version 1; docs/sql.md describes every column. Child tables key on
// (run_id, position): the index of that primary key serves every lookup by
// run_id and the ON DELETE CASCADE from runs, so they need no second index.
// STRICT makes SQLite refuse a value of the wrong type instead of keeping it.
constexpr std::string_view kSchemaV1 = R"sql(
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

// Schema version 2 adds training: one row per training run of a learner and
// one per episode. Its rows stand apart from runs (an episode is not stored
// as a run); evaluation runs of a trained model go to runs as usual, with
// run_params key training_run = training_runs.id.
constexpr std::string_view kSchemaV2 = R"sql(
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

// Schema version 3 adds shifts: the runs' dispatcher, shift length and
// ShiftKpis summary, each order's due time, priority and lead-time split,
// each AGV's battery and breakdown counts, and the tables of charger visits,
// breakdowns, flat batteries, fleet samples and rack fill. Columns added to
// rows of version 2 get a default that was true then (no refusals, no
// charges, a full battery), the KPIs computed from their rows, or NULL
// where version 2 did not record it (dispatcher, the lead-time split).
// battery_samples is by far the largest table (AGVs x samples), so it is
// WITHOUT ROWID: one B-tree per row instead of a table and its key index.
constexpr std::string_view kSchemaV3 = R"sql(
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
-- Runs of version 2 get the KPIs their rows allow, as shift_kpis() computes
-- them (no shift length: rates over end_s; nearest-rank percentiles).
WITH ranked AS (
  SELECT run_id, complete_s - release_s AS lead_s,
         row_number() OVER (PARTITION BY run_id ORDER BY complete_s - release_s) AS rank,
         count(*) OVER (PARTITION BY run_id) AS n
  FROM tasks WHERE complete_s IS NOT NULL
), leads AS (
  SELECT run_id,
         max(CASE WHEN rank = (50 * n + 99) / 100 THEN lead_s END) AS p50,
         max(CASE WHEN rank = (90 * n + 99) / 100 THEN lead_s END) AS p90,
         max(CASE WHEN rank = (95 * n + 99) / 100 THEN lead_s END) AS p95,
         max(lead_s) AS lead_max, avg(lead_s) AS lead_mean
  FROM ranked GROUP BY run_id
)
UPDATE runs SET lead_p50_s = leads.p50, lead_p90_s = leads.p90, lead_p95_s = leads.p95,
                lead_max_s = leads.lead_max, lead_mean_s = leads.lead_mean
FROM leads WHERE leads.run_id = runs.run_id;
UPDATE runs SET
  orders_per_hour = CASE WHEN end_s > 0 THEN tasks_completed / (end_s / 3600.0) ELSE 0.0 END,
  energy_per_hour_j = CASE WHEN end_s > 0 THEN total_energy_j / (end_s / 3600.0) ELSE 0.0 END,
  energy_per_order_j = CASE WHEN tasks_completed > 0 THEN total_energy_j / tasks_completed END;
CREATE VIEW shift_kpis AS
SELECT run_id, policy, dispatcher, tasks AS orders, tasks_completed AS completed, orders_refused AS refused,
       orders_per_hour, lead_p50_s, lead_p90_s, lead_p95_s, lead_max_s, lead_mean_s,
       energy_per_order_j, energy_per_hour_j
FROM runs;
)sql";

// Schema version 4 adds the greedy evaluations that training runs between
// episodes (TrainingConfig::evaluate_every) and, per training run, which
// evaluation's parameters the model kept and the learner's action space and
// reward. Training runs of version 3 had no evaluations and did not record
// those, so the new columns are nullable and stay NULL for them. Of an
// evaluation only its position and best flag are NOT NULL: a learner that
// has no number for a greedy run (e.g. no reward) stores NULL, not a made-up 0.
constexpr std::string_view kSchemaV4 = R"sql(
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

// kMigrations[v] brings a file at schema version v to v + 1 (version 0 = empty file).
constexpr std::array<std::string_view, ResultStore::kSchemaVersion> kMigrations{
    kSchemaV1, kSchemaV2, kSchemaV3, kSchemaV4, kSchemaV5, kSchemaV6, kSchemaV7, kSchemaV8, kSchemaV9};

std::int64_t read_pragma(const sqlite::Database& db, std::string_view pragma) {
  sqlite::Statement statement(db, fmt::format("PRAGMA {}", pragma));
  if (!statement.step("cannot read the schema")) db.fail("cannot read the schema");
  return statement.column_integer(0);
}

// Drops runs.makespan_s's NOT NULL in place (result_schema_v7.hpp), inside
// the migration's transaction; must run before kSchemaV7 writes a NULL.
void drop_makespan_not_null(const sqlite::Database& db) {
  const std::int64_t schema_version = read_pragma(db, "schema_version");
  db.execute("PRAGMA writable_schema = ON", "cannot edit the schema");
  sqlite::Statement edit(db, "UPDATE sqlite_schema SET sql = replace(sql, ?1, ?2) WHERE type = 'table' AND name = 'runs'");
  edit.bind_text(1, kSchemaV7RunsDefinitionFrom);
  edit.bind_text(2, kSchemaV7RunsDefinitionTo);
  edit.step("cannot drop NOT NULL from runs.makespan_s");
  db.execute(fmt::format("PRAGMA schema_version = {}", schema_version + 1), "cannot edit the schema");
  db.execute("PRAGMA writable_schema = OFF", "cannot edit the schema");
}

std::int64_t count_schema_objects(const sqlite::Database& db) {
  sqlite::Statement statement(db, "SELECT count(*) FROM sqlite_schema");
  if (!statement.step("cannot read the schema")) db.fail("cannot read the schema");
  return statement.column_integer(0);
}

// Refuses what this build cannot write: a newer schema or another program's file.
void check_schema_version(const sqlite::Database& db, std::int64_t version) {
  if (version > ResultStore::kSchemaVersion) {
    throw StoreError(db.path(), fmt::format("schema version {} is newer than this agvsim understands (version {}); "
                                            "use a newer agvsim or another file",
                                            version, ResultStore::kSchemaVersion));
  }
  if (version < 0) throw StoreError(db.path(), fmt::format("unknown schema version {}", version));
  if (version == 0 && count_schema_objects(db) > 0) {
    throw StoreError(db.path(), "not an agvsim results store: it holds tables but no schema version "
                                "(PRAGMA user_version is 0)");
  }
}

void migrate(const sqlite::Database& db) {
  if (const std::int64_t version = read_schema_version(db); version >= ResultStore::kSchemaVersion) {
    check_schema_version(db, version);
    return;
  }
  sqlite::ImmediateTransaction transaction(db);
  // Read again under the write lock: another process may have migrated meanwhile.
  const std::int64_t version = read_schema_version(db);
  check_schema_version(db, version);
  for (std::int64_t v = version; v < ResultStore::kSchemaVersion; ++v) {
    if (v == 6) drop_makespan_not_null(db);
    db.execute(kMigrations[static_cast<std::size_t>(v)],
               fmt::format("cannot migrate the schema from version {} to {}", v, v + 1));
  }
  db.execute(fmt::format("PRAGMA user_version = {}", ResultStore::kSchemaVersion),
             "cannot set the schema version");
  transaction.commit();
}

}  // namespace

std::int64_t read_schema_version(const sqlite::Database& db) {
  sqlite::Statement statement(db, "PRAGMA user_version");
  if (!statement.step("cannot read the schema version")) db.fail("cannot read the schema version");
  return statement.column_integer(0);
}

namespace {

// The read-only connection: no journal switch, no migration, no views made;
// nullopt when the store needs an upgrade first (an older schema or stale
// report views). create_report_views only writes when the views are stale,
// so on a current store it reads and returns; on a stale one its write
// fails (SQLITE_READONLY).
// The version and the schema's object count read in one read transaction:
// read apart, another process's first migration could commit between the
// two reads, and a new store would look like another program's file
// (tables but version 0). Returns the version.
std::int64_t check_schema_snapshot(const sqlite::Database& db) {
  db.execute("BEGIN", "cannot start a read transaction");
  std::int64_t version = 0;
  try {
    version = read_schema_version(db);
    check_schema_version(db, version);
  } catch (...) {
    sqlite3_exec(db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  db.execute("COMMIT", "cannot end a read transaction");
  return version;
}

std::optional<sqlite::Database> open_for_reading(const std::string& path) {
  sqlite::Database db(path, sqlite::Access::read_only);
  sqlite3_busy_timeout(db.get(), ResultStore::kBusyTimeoutMs);
  const std::int64_t version = check_schema_snapshot(db);
  if (version < ResultStore::kSchemaVersion) return std::nullopt;
  try {
    create_report_views(db);
  } catch (const StoreError&) {
    return std::nullopt;
  }
  return db;
}

// WAL lets readers (reports) run while a sweep writes; the mode is stored in
// the file. Two processes opening a new store at once (two sweeps, two
// simulate --db) can both reach the switch while the other holds its lock:
// SQLite then answers SQLITE_BUSY at once, without the busy handler, so wait
// here as the busy timeout would.
void switch_to_write_ahead_log(const sqlite::Database& db) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ResultStore::kBusyTimeoutMs);
  constexpr auto kRetryPause = std::chrono::milliseconds(5);
  while (true) {
    const int rc = sqlite3_exec(db.get(), "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
    if (rc == SQLITE_OK) return;
    if ((rc & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() > deadline) {
      db.fail("cannot switch to the WAL journal");
    }
    std::this_thread::sleep_for(kRetryPause);
  }
}

}  // namespace

sqlite::Database open_result_store(const std::string& path, StoreAccess access) {
  if (access == StoreAccess::read_only) {
    if (auto db = open_for_reading(path)) return std::move(*db);
    // Upgraded once with write access, when there is any; a reader cannot go on without.
    try {
      open_result_store(path, StoreAccess::read_write);
    } catch (const StoreError& upgrade) {
      throw StoreError(path, fmt::format("the store was written by an older agvsim and needs an upgrade, "
                                         "which needs write access ({})",
                                         upgrade.what()));
    }
    if (auto db = open_for_reading(path)) return std::move(*db);
    throw StoreError(path, "the store could not be upgraded for reading");
  }
  sqlite::Database db(path);
  sqlite3_busy_timeout(db.get(), ResultStore::kBusyTimeoutMs);
  // Check before changing anything, so a refused file is left as it was.
  (void)check_schema_snapshot(db);
  switch_to_write_ahead_log(db);
  db.execute("PRAGMA foreign_keys = ON", "cannot enable foreign keys");
  migrate(db);
  create_report_views(db);
  return db;
}

}  // namespace agvsim
