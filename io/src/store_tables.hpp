// The results store's tables, each described once: the columns in table
// order, each with the row member that holds it (store_rows.hpp), from
// which the INSERT and SELECT statements and their binding are generated
// (row_writer.hpp, table_reader.hpp). tests/store_records_test.cpp checks
// that a new store's schema has exactly these columns, in this order, with
// these types, NOT NULLs and primary keys.
//
// Adding a column: add the member to the row struct (store_rows.hpp; its
// type gives the SQL type and whether NULL is allowed), add it here at the
// end of its table, add a schema version that adds it (a new migration in
// result_schema.cpp, ALTER TABLE ... ADD COLUMN, and kSchemaVersion + 1: new
// stores run every migration, so never edit an old one), fill it where the
// rows are made (run_rows.cpp, shift_rows.cpp, result_store.cpp) and
// document it in docs/sql.md. Private to the io library.
#pragma once

#include "agvsim/io/store_rows.hpp"
#include "table_description.hpp"

namespace agvsim {

inline constexpr auto kRunsTable = table<RunRow>(
    "runs",
    column("run_id", &RunRow::run_id, ColumnRole::row_id),
    column("created_at", &RunRow::created_at, ColumnRole::store_clock),
    column("policy", &RunRow::policy),
    column("scenario", &RunRow::scenario),
    column("seed", &RunRow::seed),
    column("layout", &RunRow::layout),
    column("tasks_file", &RunRow::tasks_file),
    column("energy_preset", &RunRow::energy_preset),
    column("agvs", &RunRow::agvs),
    column("tasks", &RunRow::tasks),
    column("tasks_completed", &RunRow::tasks_completed),
    column("makespan_s", &RunRow::makespan_s),
    column("end_s", &RunRow::end_s),
    column("total_energy_j", &RunRow::total_energy_j),
    column("energy_lower_bound_j", &RunRow::energy_lower_bound_j),
    column("conflicts", &RunRow::conflicts),
    column("conflicts_vertex", &RunRow::conflicts_vertex),
    column("conflicts_head_on", &RunRow::conflicts_head_on),
    column("conflicts_following", &RunRow::conflicts_following),
    column("deadlocks", &RunRow::deadlocks),
    column("wait_s", &RunRow::wait_s),
    column("events", &RunRow::events),
    column("status", &RunRow::status),
    column("wall_s", &RunRow::wall_s),
    column("dispatcher", &RunRow::dispatcher),
    column("shift_s", &RunRow::shift_s),
    column("orders_refused", &RunRow::orders_refused),
    column("orders_per_hour", &RunRow::orders_per_hour),
    column("lead_p50_s", &RunRow::lead_p50_s),
    column("lead_p90_s", &RunRow::lead_p90_s),
    column("lead_p95_s", &RunRow::lead_p95_s),
    column("lead_max_s", &RunRow::lead_max_s),
    column("lead_mean_s", &RunRow::lead_mean_s),
    column("energy_per_order_j", &RunRow::energy_per_order_j),
    column("energy_per_hour_j", &RunRow::energy_per_hour_j),
    column("late_orders", &RunRow::late_orders),
    column("max_charger_queue", &RunRow::max_charger_queue),
    column("flat_batteries", &RunRow::flat_batteries),
    column("breakdowns", &RunRow::breakdowns),
    column("gridlocks", &RunRow::gridlocks),
    column("gridlock_s", &RunRow::gridlock_s),
    column("work_lower_bound_j", &RunRow::work_lower_bound_j),
    column("energy_ratio", &RunRow::energy_ratio),
    column("scenario_key", &RunRow::scenario_key),
    column("batch_id", &RunRow::batch_id),
    column("energy_lower_bound_tight_j", &RunRow::energy_lower_bound_tight_j),
    column("energy_lower_bound_capacity_j", &RunRow::energy_lower_bound_capacity_j));

inline constexpr auto kRunParamsTable = table<RunParamRow>(
    "run_params",
    column("run_id", &RunParamRow::run_id, ColumnRole::key),
    column("key", &RunParamRow::key, ColumnRole::key),
    column("value", &RunParamRow::value));

inline constexpr auto kTasksTable = table<TaskRow>(
    "tasks",
    column("run_id", &TaskRow::run_id, ColumnRole::key),
    column("task_index", &TaskRow::task_index, ColumnRole::key),
    column("task_id", &TaskRow::task_id),
    column("agv", &TaskRow::agv),
    column("type", &TaskRow::type),
    column("load_name", &TaskRow::load_name),
    column("unload_name", &TaskRow::unload_name),
    column("load", &TaskRow::load),
    column("unload", &TaskRow::unload),
    column("payload_kg", &TaskRow::payload_kg),
    column("release_s", &TaskRow::release_s),
    column("start_s", &TaskRow::start_s),
    column("pickup_s", &TaskRow::pickup_s),
    column("complete_s", &TaskRow::complete_s),
    column("distance_m", &TaskRow::distance_m),
    column("energy_j", &TaskRow::energy_j),
    column("wait_s", &TaskRow::wait_s),
    column("due_s", &TaskRow::due_s),
    column("priority", &TaskRow::priority),
    column("dispatch_wait_s", &TaskRow::dispatch_wait_s),
    column("travel_empty_s", &TaskRow::travel_empty_s),
    column("travel_loaded_s", &TaskRow::travel_loaded_s),
    column("door_wait_s", &TaskRow::door_wait_s),
    column("service_s", &TaskRow::service_s),
    column("other_s", &TaskRow::other_s),
    column("refused", &TaskRow::refused));

inline constexpr auto kAgvsTable = table<AgvRow>(
    "agvs",
    column("run_id", &AgvRow::run_id, ColumnRole::key),
    column("agv", &AgvRow::agv, ColumnRole::key),
    column("home_node", &AgvRow::home_node),
    column("distance_m", &AgvRow::distance_m),
    column("energy_j", &AgvRow::energy_j),
    column("energy_to_load_j", &AgvRow::energy_to_load_j),
    column("energy_loaded_j", &AgvRow::energy_loaded_j),
    column("energy_returning_j", &AgvRow::energy_returning_j),
    column("energy_idle_j", &AgvRow::energy_idle_j),
    column("moving_s", &AgvRow::moving_s),
    column("idle_s", &AgvRow::idle_s),
    column("wait_s", &AgvRow::wait_s),
    column("halt_s", &AgvRow::halt_s),
    column("service_s", &AgvRow::service_s),
    column("tasks_done", &AgvRow::tasks_done),
    column("decisions", &AgvRow::decisions),
    column("invalid_moves", &AgvRow::invalid_moves),
    column("refused_moves", &AgvRow::refused_moves),
    column("finished_s", &AgvRow::finished_s),
    column("final_soc", &AgvRow::final_soc),
    column("charges", &AgvRow::charges),
    column("breakdowns", &AgvRow::breakdowns),
    column("broken_s", &AgvRow::broken_s));

inline constexpr auto kConflictsTable = table<ConflictRow>(
    "conflicts",
    column("run_id", &ConflictRow::run_id, ColumnRole::key),
    column("conflict_index", &ConflictRow::conflict_index, ColumnRole::key),
    column("time_s", &ConflictRow::time_s),
    column("kind", &ConflictRow::kind),
    column("agv", &ConflictRow::agv),
    column("blocker", &ConflictRow::blocker),
    column("node", &ConflictRow::node),
    column("aisle", &ConflictRow::aisle),
    column("duration_s", &ConflictRow::duration_s));

inline constexpr auto kDeadlocksTable = table<DeadlockRow>(
    "deadlocks",
    column("run_id", &DeadlockRow::run_id, ColumnRole::key),
    column("deadlock_index", &DeadlockRow::deadlock_index, ColumnRole::key),
    column("time_s", &DeadlockRow::time_s),
    column("agvs", &DeadlockRow::agvs),
    column("node", &DeadlockRow::node),
    column("resolved_s", &DeadlockRow::resolved_s),
    column("mover", &DeadlockRow::mover),
    column("resolution", &DeadlockRow::resolution));

inline constexpr auto kEventsTable = table<EventRow>(
    "events",
    column("run_id", &EventRow::run_id, ColumnRole::key),
    column("seq", &EventRow::seq, ColumnRole::key),
    column("time_s", &EventRow::time_s),
    column("kind", &EventRow::kind),
    column("agv", &EventRow::agv),
    column("node", &EventRow::node),
    column("to_node", &EventRow::to_node),
    column("aisle", &EventRow::aisle),
    column("value", &EventRow::value));

inline constexpr auto kAgvStatesTable = table<AgvStateRow>(
    "agv_states",
    column("run_id", &AgvStateRow::run_id, ColumnRole::key),
    column("agv", &AgvStateRow::agv, ColumnRole::key),
    column("state", &AgvStateRow::state, ColumnRole::key),
    column("seconds", &AgvStateRow::seconds));

inline constexpr auto kChargesTable = table<ChargeRow>(
    "charges",
    column("run_id", &ChargeRow::run_id, ColumnRole::key),
    column("charge_index", &ChargeRow::charge_index, ColumnRole::key),
    column("agv", &ChargeRow::agv),
    column("charger", &ChargeRow::charger),
    column("requested_s", &ChargeRow::requested_s),
    column("start_s", &ChargeRow::start_s),
    column("end_s", &ChargeRow::end_s),
    column("queue_s", &ChargeRow::queue_s),
    column("soc_start", &ChargeRow::soc_start),
    column("soc_end", &ChargeRow::soc_end));

inline constexpr auto kBreakdownsTable = table<BreakdownRow>(
    "breakdowns",
    column("run_id", &BreakdownRow::run_id, ColumnRole::key),
    column("breakdown_index", &BreakdownRow::breakdown_index, ColumnRole::key),
    column("agv", &BreakdownRow::agv),
    column("time_s", &BreakdownRow::time_s),
    column("node", &BreakdownRow::node),
    column("repair_node", &BreakdownRow::repair_node),
    column("repaired_s", &BreakdownRow::repaired_s));

inline constexpr auto kFlatBatteriesTable = table<FlatBatteryRow>(
    "flat_batteries",
    column("run_id", &FlatBatteryRow::run_id, ColumnRole::key),
    column("agv", &FlatBatteryRow::agv, ColumnRole::key),
    column("time_s", &FlatBatteryRow::time_s),
    column("node", &FlatBatteryRow::node),
    column("task_index", &FlatBatteryRow::task_index),
    column("task_id", &FlatBatteryRow::task_id));

inline constexpr auto kBatterySamplesTable = table<BatterySampleRow>(
    "battery_samples",
    column("run_id", &BatterySampleRow::run_id, ColumnRole::key),
    column("sample", &BatterySampleRow::sample, ColumnRole::key),
    column("time_s", &BatterySampleRow::time_s),
    column("agv", &BatterySampleRow::agv, ColumnRole::key),
    column("soc", &BatterySampleRow::soc));

inline constexpr auto kChargerQueueTable = table<ChargerQueueRow>(
    "charger_queue",
    column("run_id", &ChargerQueueRow::run_id, ColumnRole::key),
    column("sample", &ChargerQueueRow::sample, ColumnRole::key),
    column("time_s", &ChargerQueueRow::time_s),
    column("queue_length", &ChargerQueueRow::queue_length),
    column("chargers_busy", &ChargerQueueRow::chargers_busy));

inline constexpr auto kRackFillTable = table<RackFillRow>(
    "rack_fill",
    column("run_id", &RackFillRow::run_id, ColumnRole::key),
    column("change_index", &RackFillRow::change_index, ColumnRole::key),
    column("time_s", &RackFillRow::time_s),
    column("node", &RackFillRow::node),
    column("fill", &RackFillRow::fill));

inline constexpr auto kGridlocksTable = table<GridlockRow>(
    "gridlocks",
    column("run_id", &GridlockRow::run_id, ColumnRole::key),
    column("gridlock_index", &GridlockRow::gridlock_index, ColumnRole::key),
    column("time_s", &GridlockRow::time_s),
    column("since_s", &GridlockRow::since_s),
    column("freed_s", &GridlockRow::freed_s),
    column("blocked_s", &GridlockRow::blocked_s),
    column("orders_affected", &GridlockRow::orders_affected),
    column("agvs", &GridlockRow::agvs));

inline constexpr auto kGridlockAgvsTable = table<GridlockAgvRow>(
    "gridlock_agvs",
    column("run_id", &GridlockAgvRow::run_id, ColumnRole::key),
    column("gridlock_index", &GridlockAgvRow::gridlock_index, ColumnRole::key),
    column("agv", &GridlockAgvRow::agv, ColumnRole::key),
    column("node", &GridlockAgvRow::node));

inline constexpr auto kBatchesTable = table<BatchRow>(
    "batches",
    column("batch_id", &BatchRow::batch_id, ColumnRole::row_id),
    column("kind", &BatchRow::kind),
    column("name", &BatchRow::name),
    column("status", &BatchRow::status),
    column("planned_runs", &BatchRow::planned_runs),
    column("started_at", &BatchRow::started_at, ColumnRole::store_clock),
    column("finished_at", &BatchRow::finished_at),
    column("pid", &BatchRow::pid),
    column("host", &BatchRow::host));

inline constexpr auto kTrainingRunsTable = table<TrainingRunRow>(
    "training_runs",
    column("id", &TrainingRunRow::id, ColumnRole::row_id),
    column("created_at", &TrainingRunRow::created_at, ColumnRole::store_clock),
    column("policy", &TrainingRunRow::policy),
    column("seed", &TrainingRunRow::seed),
    column("episodes", &TrainingRunRow::episodes),
    column("epsilon", &TrainingRunRow::epsilon),
    column("layout", &TrainingRunRow::layout),
    column("tasks_file", &TrainingRunRow::tasks_file),
    column("model_file", &TrainingRunRow::model_file),
    column("status", &TrainingRunRow::status),
    column("best_after_episodes", &TrainingRunRow::best_after_episodes),
    column("actions", &TrainingRunRow::actions),
    column("reward_kind", &TrainingRunRow::reward_kind),
    column("pid", &TrainingRunRow::pid),
    column("host", &TrainingRunRow::host));

inline constexpr auto kTrainingEpisodesTable = table<StoredEpisodeRow>(
    "training_episodes",
    column("run", &StoredEpisodeRow::run, ColumnRole::key),
    column("episode", &StoredEpisodeRow::episode, ColumnRole::key),
    column("reward", &StoredEpisodeRow::reward),
    column("energy_j", &StoredEpisodeRow::energy_j),
    column("makespan_s", &StoredEpisodeRow::makespan_s),
    column("tasks_completed", &StoredEpisodeRow::tasks_completed),
    column("conflicts", &StoredEpisodeRow::conflicts),
    column("collisions", &StoredEpisodeRow::collisions),
    column("epsilon", &StoredEpisodeRow::epsilon),
    column("status", &StoredEpisodeRow::status),
    column("wall_s", &StoredEpisodeRow::wall_s));

inline constexpr auto kTrainingEvaluationsTable = table<StoredEvaluationRow>(
    "training_evaluations",
    column("run", &StoredEvaluationRow::run, ColumnRole::key),
    column("after_episodes", &StoredEvaluationRow::after_episodes, ColumnRole::key),
    column("tasks_completed", &StoredEvaluationRow::tasks_completed),
    column("energy_j", &StoredEvaluationRow::energy_j),
    column("makespan_s", &StoredEvaluationRow::makespan_s),
    column("conflicts", &StoredEvaluationRow::conflicts),
    column("collisions", &StoredEvaluationRow::collisions),
    column("reward", &StoredEvaluationRow::reward),
    column("status", &StoredEvaluationRow::status),
    column("wall_s", &StoredEvaluationRow::wall_s),
    column("best", &StoredEvaluationRow::best));

// Calls visit(description) for every table above, parents before children.
template <class Visit>
void for_each_store_table(Visit&& visit) {
  visit(kBatchesTable);
  visit(kRunsTable);
  visit(kRunParamsTable);
  visit(kTasksTable);
  visit(kAgvsTable);
  visit(kConflictsTable);
  visit(kDeadlocksTable);
  visit(kEventsTable);
  visit(kAgvStatesTable);
  visit(kChargesTable);
  visit(kBreakdownsTable);
  visit(kFlatBatteriesTable);
  visit(kBatterySamplesTable);
  visit(kChargerQueueTable);
  visit(kRackFillTable);
  visit(kGridlocksTable);
  visit(kGridlockAgvsTable);
  visit(kTrainingRunsTable);
  visit(kTrainingEpisodesTable);
  visit(kTrainingEvaluationsTable);
}

}  // namespace agvsim
