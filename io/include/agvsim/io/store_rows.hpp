// The results store's rows as C++ values: one plain struct per table, one
// member per column, named and ordered as the column. A member's type is
// the column's SQL type (std::int64_t INTEGER, double REAL, std::string
// TEXT; std::optional: NULL allowed), so the store's description of its
// tables (io/src/store_tables.hpp) derives the schema from these structs.
// Values are as stored: AGVs 1-based, nodes as the layout's node ids, the
// units in the names (docs/sql.md says what every column means).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {

struct RunRow {
  std::int64_t run_id = 0;
  std::string created_at;
  std::string policy;
  std::string scenario;
  std::int64_t seed = 0;
  std::string layout;
  std::string tasks_file;
  std::string energy_preset;
  std::int64_t agvs = 0;
  std::int64_t tasks = 0;
  std::int64_t tasks_completed = 0;
  std::optional<double> makespan_s;
  double end_s = 0.0;
  double total_energy_j = 0.0;
  double energy_lower_bound_j = 0.0;
  std::int64_t conflicts = 0;
  std::int64_t conflicts_vertex = 0;
  std::int64_t conflicts_head_on = 0;
  std::int64_t conflicts_following = 0;
  std::int64_t deadlocks = 0;
  double wait_s = 0.0;
  std::int64_t events = 0;
  std::string status;
  double wall_s = 0.0;
  std::optional<std::string> dispatcher;
  std::optional<double> shift_s;
  std::int64_t orders_refused = 0;
  std::optional<double> orders_per_hour;
  std::optional<double> lead_p50_s;
  std::optional<double> lead_p90_s;
  std::optional<double> lead_p95_s;
  std::optional<double> lead_max_s;
  std::optional<double> lead_mean_s;
  std::optional<double> energy_per_order_j;
  std::optional<double> energy_per_hour_j;
  std::int64_t late_orders = 0;
  std::int64_t max_charger_queue = 0;
  std::int64_t flat_batteries = 0;
  std::int64_t breakdowns = 0;
  std::int64_t gridlocks = 0;
  double gridlock_s = 0.0;
  std::optional<double> work_lower_bound_j;
  std::optional<double> energy_ratio;
  std::optional<std::string> scenario_key;
  std::optional<std::int64_t> batch_id;
  std::optional<double> energy_lower_bound_tight_j;  // NULL: not computed (runs before version 8)
  std::optional<double> energy_lower_bound_capacity_j;  // NULL: not computed (dynamic dispatch, before version 9)
  bool operator==(const RunRow&) const = default;
};

struct RunParamRow {
  std::int64_t run_id = 0;
  std::string key;
  std::string value;
  bool operator==(const RunParamRow&) const = default;
};

struct TaskRow {
  std::int64_t run_id = 0;
  std::int64_t task_index = 0;
  std::string task_id;
  std::optional<std::int64_t> agv;
  std::string type;
  std::string load_name;
  std::string unload_name;
  std::optional<std::string> load;
  std::optional<std::string> unload;
  std::optional<double> payload_kg;
  double release_s = 0.0;
  std::optional<double> start_s;
  std::optional<double> pickup_s;
  std::optional<double> complete_s;
  double distance_m = 0.0;
  double energy_j = 0.0;
  double wait_s = 0.0;
  std::optional<double> due_s;
  std::int64_t priority = 0;
  std::optional<double> dispatch_wait_s;
  std::optional<double> travel_empty_s;
  std::optional<double> travel_loaded_s;
  std::optional<double> door_wait_s;
  std::optional<double> service_s;
  std::optional<double> other_s;
  std::optional<std::string> refused;
  bool operator==(const TaskRow&) const = default;
};

struct AgvRow {
  std::int64_t run_id = 0;
  std::int64_t agv = 0;
  std::optional<std::string> home_node;
  double distance_m = 0.0;
  double energy_j = 0.0;
  double energy_to_load_j = 0.0;
  double energy_loaded_j = 0.0;
  double energy_returning_j = 0.0;
  double energy_idle_j = 0.0;
  double moving_s = 0.0;
  double idle_s = 0.0;
  double wait_s = 0.0;
  double halt_s = 0.0;
  double service_s = 0.0;
  std::int64_t tasks_done = 0;
  std::int64_t decisions = 0;
  std::int64_t invalid_moves = 0;
  std::int64_t refused_moves = 0;
  std::optional<double> finished_s;
  double final_soc = 1.0;
  std::int64_t charges = 0;
  std::int64_t breakdowns = 0;
  std::optional<double> broken_s;
  bool operator==(const AgvRow&) const = default;
};

struct ConflictRow {
  std::int64_t run_id = 0;
  std::int64_t conflict_index = 0;
  double time_s = 0.0;
  std::string kind;
  std::int64_t agv = 0;
  std::int64_t blocker = 0;
  std::optional<std::string> node;
  std::optional<std::int64_t> aisle;
  double duration_s = 0.0;
  bool operator==(const ConflictRow&) const = default;
};

struct DeadlockRow {
  std::int64_t run_id = 0;
  std::int64_t deadlock_index = 0;
  double time_s = 0.0;
  std::string agvs;  // the cycle, "2,5"
  std::optional<std::string> node;
  std::optional<double> resolved_s;
  std::optional<std::int64_t> mover;
  std::string resolution;
  bool operator==(const DeadlockRow&) const = default;
};

struct EventRow {
  std::int64_t run_id = 0;
  std::int64_t seq = 0;
  double time_s = 0.0;
  std::string kind;
  std::int64_t agv = 0;
  std::optional<std::string> node;
  std::optional<std::string> to_node;
  std::optional<std::int64_t> aisle;
  double value = 0.0;
  bool operator==(const EventRow&) const = default;
};

struct AgvStateRow {
  std::int64_t run_id = 0;
  std::int64_t agv = 0;
  std::string state;
  double seconds = 0.0;
  bool operator==(const AgvStateRow&) const = default;
};

struct ChargeRow {
  std::int64_t run_id = 0;
  std::int64_t charge_index = 0;
  std::int64_t agv = 0;
  std::optional<std::string> charger;
  double requested_s = 0.0;
  std::optional<double> start_s;
  std::optional<double> end_s;
  std::optional<double> queue_s;
  double soc_start = 0.0;
  double soc_end = 0.0;
  bool operator==(const ChargeRow&) const = default;
};

struct BreakdownRow {
  std::int64_t run_id = 0;
  std::int64_t breakdown_index = 0;
  std::int64_t agv = 0;
  double time_s = 0.0;
  std::optional<std::string> node;
  std::optional<std::string> repair_node;
  std::optional<double> repaired_s;
  bool operator==(const BreakdownRow&) const = default;
};

struct FlatBatteryRow {
  std::int64_t run_id = 0;
  std::int64_t agv = 0;
  double time_s = 0.0;
  std::optional<std::string> node;
  std::optional<std::int64_t> task_index;
  std::optional<std::string> task_id;
  bool operator==(const FlatBatteryRow&) const = default;
};

struct BatterySampleRow {
  std::int64_t run_id = 0;
  std::int64_t sample = 0;
  double time_s = 0.0;
  std::int64_t agv = 0;
  double soc = 0.0;
  bool operator==(const BatterySampleRow&) const = default;
};

struct ChargerQueueRow {
  std::int64_t run_id = 0;
  std::int64_t sample = 0;
  double time_s = 0.0;
  std::int64_t queue_length = 0;
  std::int64_t chargers_busy = 0;
  bool operator==(const ChargerQueueRow&) const = default;
};

struct RackFillRow {
  std::int64_t run_id = 0;
  std::int64_t change_index = 0;
  double time_s = 0.0;
  std::string node;
  std::int64_t fill = 0;
  bool operator==(const RackFillRow&) const = default;
};

struct GridlockRow {
  std::int64_t run_id = 0;
  std::int64_t gridlock_index = 0;
  double time_s = 0.0;
  double since_s = 0.0;
  std::optional<double> freed_s;
  double blocked_s = 0.0;
  std::int64_t orders_affected = 0;
  std::string agvs;  // "2,5"
  bool operator==(const GridlockRow&) const = default;
};

struct GridlockAgvRow {
  std::int64_t run_id = 0;
  std::int64_t gridlock_index = 0;
  std::int64_t agv = 0;
  std::optional<std::string> node;
  bool operator==(const GridlockAgvRow&) const = default;
};

struct BatchRow {
  std::int64_t batch_id = 0;
  std::string kind;
  std::string name;
  std::string status;
  std::int64_t planned_runs = 0;
  std::string started_at;
  std::optional<std::string> finished_at;
  std::optional<std::int64_t> pid;
  std::optional<std::string> host;  // of the process pid; NULL before version 8
  bool operator==(const BatchRow&) const = default;
};

struct TrainingRunRow {
  std::int64_t id = 0;
  std::string created_at;
  std::string policy;
  std::int64_t seed = 0;
  std::int64_t episodes = 0;
  double epsilon = 0.0;
  std::string layout;
  std::string tasks_file;
  std::optional<std::string> model_file;
  std::string status;
  std::optional<std::int64_t> best_after_episodes;
  std::optional<std::string> actions;
  std::optional<std::string> reward_kind;
  std::optional<std::int64_t> pid;   // the training process; NULL before version 8
  std::optional<std::string> host;
  bool operator==(const TrainingRunRow&) const = default;
};

// A training_episodes row as stored (TrainingEpisodeRow, in result_store.hpp,
// is what a trainer hands to write_training_episode).
struct StoredEpisodeRow {
  std::int64_t run = 0;
  std::int64_t episode = 0;
  double reward = 0.0;
  double energy_j = 0.0;
  double makespan_s = 0.0;
  std::int64_t tasks_completed = 0;
  std::int64_t conflicts = 0;
  std::int64_t collisions = 0;
  double epsilon = 0.0;
  std::string status;
  double wall_s = 0.0;
  bool operator==(const StoredEpisodeRow&) const = default;
};

// A training_evaluations row as stored; version 4 created its columns
// without NOT NULL, so they are optional here although agvsim always sets them.
struct StoredEvaluationRow {
  std::int64_t run = 0;
  std::int64_t after_episodes = 0;
  std::optional<std::int64_t> tasks_completed;
  std::optional<double> energy_j;
  std::optional<double> makespan_s;
  std::optional<std::int64_t> conflicts;
  std::optional<std::int64_t> collisions;
  std::optional<double> reward;
  std::optional<std::string> status;
  std::optional<double> wall_s;
  std::int64_t best = 0;  // 1: the best evaluation so far of its training run
  bool operator==(const StoredEvaluationRow&) const = default;
};

// One run as ResultStore::read_run returns it: its runs row and every row of
// the per-run tables, each table in the order of its primary key (run_params
// by key, agv_states by AGV then state name, the others by their index).
// The trace (events) is read on its own: ResultStore::read_trace.
struct StoredRun {
  RunRow run;
  std::vector<RunParamRow> params;
  std::vector<TaskRow> tasks;
  std::vector<AgvRow> agvs;
  std::vector<ConflictRow> conflicts;
  std::vector<DeadlockRow> deadlocks;
  std::vector<AgvStateRow> agv_states;
  std::vector<ChargeRow> charges;
  std::vector<BreakdownRow> breakdowns;
  std::vector<FlatBatteryRow> flat_batteries;
  std::vector<BatterySampleRow> battery_samples;
  std::vector<ChargerQueueRow> charger_queue;
  std::vector<RackFillRow> rack_fill;
  std::vector<GridlockRow> gridlocks;
  std::vector<GridlockAgvRow> gridlock_agvs;
  bool operator==(const StoredRun&) const = default;
};

}  // namespace agvsim
