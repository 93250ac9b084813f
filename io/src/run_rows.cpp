#include "run_rows.hpp"

#include "agvsim/core/gridlock_time.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/shift_kpis.hpp"
#include "agvsim/io/scenario_identity.hpp"

#include "row_writer.hpp"
#include "store_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

namespace agvsim {

std::string agv_list(const std::vector<std::size_t>& agvs) {
  std::string text;
  for (const std::size_t agv : agvs) text += fmt::format("{}{}", text.empty() ? "" : ",", agv + 1);
  return text;
}

RunRow make_run_row(const std::string& store_path, const RunInfo& info, const RunResult& result, const Layout& layout,
                    const std::vector<Task>& tasks) {
  // Due times in the order of the task records (an index outside the task
  // list is refused when its tasks row is made).
  std::vector<std::optional<double>> due_s;
  due_s.reserve(result.tasks.size());
  for (const TaskRecord& rec : result.tasks) {
    due_s.push_back(rec.task < tasks.size() ? tasks[rec.task].due_s : std::nullopt);
  }
  const ShiftKpis kpis = shift_kpis(result, due_s);
  // A run that did not finish is held against the bound of its work, or
  // stored as not comparable (NULL): never a ratio below 1.
  const LowerBoundComparison bound = compare_with_lower_bound(result, tasks.size(), info.work_done_lower_bound_j);
  const auto conflicts_of = [&result](ConflictKind kind) {
    return result.conflicts_by_kind[static_cast<std::size_t>(kind)];
  };

  const RowConversion to(kRunsTable, store_path, &layout);
  using R = RunRow;
  return RunRow{
      .policy = info.policy,
      .scenario = info.scenario,
      .seed = to.count(&R::seed, info.seed),
      .layout = info.layout,
      .tasks_file = info.tasks_file,
      .energy_preset = info.energy_preset,
      .agvs = to.count(&R::agvs, result.agvs.size()),
      .tasks = to.count(&R::tasks, tasks.size()),
      .tasks_completed = to.count(&R::tasks_completed, result.tasks_completed),
      // 0 in a RunResult without a finished task: no makespan, not a makespan of 0.
      .makespan_s = result.tasks_completed > 0 ? std::optional<double>(result.makespan_s) : std::nullopt,
      .end_s = result.end_s,
      .total_energy_j = result.total_energy_j,
      .energy_lower_bound_j = result.energy_lower_bound_j,
      .conflicts = to.count(&R::conflicts, result.conflict_count()),
      .conflicts_vertex = to.count(&R::conflicts_vertex, conflicts_of(ConflictKind::vertex)),
      .conflicts_head_on = to.count(&R::conflicts_head_on, conflicts_of(ConflictKind::head_on)),
      .conflicts_following = to.count(&R::conflicts_following, conflicts_of(ConflictKind::following)),
      .deadlocks = to.count(&R::deadlocks, result.deadlocks.size()),
      .wait_s = result.wait_s,
      .events = to.count(&R::events, result.events),
      .status = std::string(to_string(result.status)),
      .wall_s = result.wall_s,
      .dispatcher = result.dispatcher,
      .shift_s = result.shift_s,
      .orders_refused = to.count(&R::orders_refused, result.orders_refused),
      .orders_per_hour = kpis.orders_per_hour,
      .lead_p50_s = kpis.lead_p50_s,
      .lead_p90_s = kpis.lead_p90_s,
      .lead_p95_s = kpis.lead_p95_s,
      .lead_max_s = kpis.lead_max_s,
      .lead_mean_s = kpis.lead_mean_s,
      .energy_per_order_j = kpis.energy_per_order_j,
      .energy_per_hour_j = kpis.energy_per_hour_j,
      .late_orders = to.count(&R::late_orders, kpis.late),
      .max_charger_queue = to.count(&R::max_charger_queue, kpis.max_charger_queue),
      .flat_batteries = to.count(&R::flat_batteries, kpis.flat_batteries),
      .breakdowns = to.count(&R::breakdowns, kpis.breakdowns),
      .gridlocks = to.count(&R::gridlocks, result.gridlocks.size()),
      .gridlock_s = gridlock_blocked_s(result),
      .work_lower_bound_j =
          bound.basis == BoundBasis::not_comparable ? std::nullopt : std::optional<double>(bound.bound_j),
      .energy_ratio = bound.ratio,
      .scenario_key =
          scenario_fingerprint(layout, tasks, info.energy_preset, info.scenario_settings, info.tasks_generator),
      .batch_id = info.batch_id,
      .energy_lower_bound_tight_j = result.energy_lower_bound_tight_j,
      .energy_lower_bound_capacity_j = result.energy_lower_bound_capacity_j,
  };
}

std::vector<RunParamRow> make_run_param_rows(std::int64_t run_id, const RunInfo& info) {
  std::vector<RunParamRow> rows;
  for (const auto& [key, value] : info.params) rows.push_back({run_id, key, value});
  for (const auto& setting : info.scenario_settings) {
    const bool given = std::any_of(info.params.begin(), info.params.end(),
                                   [&setting](const auto& p) { return p.first == setting.first; });
    if (!given) rows.push_back({run_id, setting.first, setting.second});
  }
  return rows;
}

TaskRow make_task_row(const RunRowsSource& source, const TaskRecord& rec, const std::vector<Task>& tasks) {
  const RowConversion to(kTasksTable, source.store_path, &source.layout);
  using R = TaskRow;
  if (rec.task >= tasks.size()) {
    to.refuse(&R::task_index,
              fmt::format("task record {} is outside the task list ({} tasks)", rec.task, tasks.size()));
  }
  const Task& task = tasks[rec.task];
  return TaskRow{
      .run_id = source.run_id,
      .task_index = to.count(&R::task_index, rec.task),
      .task_id = task.id,
      .agv = to.agv(&R::agv, rec.agv),
      .type = std::string(to_string(task.type)),
      .load_name = task.load_name,
      .unload_name = task.unload_name,
      .load = to.node(&R::load, rec.load_node),
      .unload = to.node(&R::unload, rec.unload_node),
      .payload_kg = task.payload_kg,
      .release_s = rec.release_s,
      .start_s = rec.start_s,
      .pickup_s = rec.pickup_s,
      .complete_s = rec.complete_s,
      .distance_m = rec.distance_m,
      .energy_j = rec.energy_j,
      .wait_s = rec.wait_s,
      .due_s = task.due_s,
      .priority = task.priority,
      .dispatch_wait_s = rec.dispatch_wait_s,
      .travel_empty_s = rec.travel_empty_s,
      .travel_loaded_s = rec.travel_loaded_s,
      .door_wait_s = rec.door_wait_s,
      .service_s = rec.service_s,
      .other_s = rec.other_s,
      .refused = rec.refused,
  };
}

AgvRow make_agv_row(const RunRowsSource& source, std::size_t agv, const AgvRecord& rec) {
  const RowConversion to(kAgvsTable, source.store_path, &source.layout);
  using R = AgvRow;
  const auto phase_j = [&rec](TaskPhase phase) { return rec.energy_by_phase_j[static_cast<std::size_t>(phase)]; };
  return AgvRow{
      .run_id = source.run_id,
      .agv = to.agv(&R::agv, agv),
      .home_node = to.node(&R::home_node, rec.home_node),
      .distance_m = rec.distance_m,
      .energy_j = rec.energy_j,
      .energy_to_load_j = phase_j(TaskPhase::to_load),
      .energy_loaded_j = phase_j(TaskPhase::loaded),
      .energy_returning_j = phase_j(TaskPhase::returning),
      .energy_idle_j = phase_j(TaskPhase::idle),
      .moving_s = rec.moving_s,
      .idle_s = rec.idle_s,
      .wait_s = rec.wait_s,
      .halt_s = rec.halt_s,
      .service_s = rec.service_s,
      .tasks_done = to.count(&R::tasks_done, rec.tasks_done),
      .decisions = to.count(&R::decisions, rec.decisions),
      .invalid_moves = to.count(&R::invalid_moves, rec.invalid_moves),
      .refused_moves = to.count(&R::refused_moves, rec.refused_moves),
      .finished_s = rec.finished_s,
      .final_soc = rec.final_soc,
      .charges = to.count(&R::charges, rec.charges),
      .breakdowns = to.count(&R::breakdowns, rec.breakdowns),
      .broken_s = rec.broken_s,
  };
}

ConflictRow make_conflict_row(const RunRowsSource& source, std::size_t index, const ConflictRecord& rec) {
  const RowConversion to(kConflictsTable, source.store_path, &source.layout);
  using R = ConflictRow;
  return ConflictRow{
      .run_id = source.run_id,
      .conflict_index = to.count(&R::conflict_index, index),
      .time_s = rec.time_s,
      .kind = std::string(to_string(rec.kind)),
      .agv = to.agv(&R::agv, rec.agv),
      .blocker = to.agv(&R::blocker, rec.blocker),
      .node = to.node(&R::node, rec.node),
      .aisle = to.aisle(&R::aisle, rec.aisle),
      .duration_s = rec.duration_s,
  };
}

DeadlockRow make_deadlock_row(const RunRowsSource& source, std::size_t index, const DeadlockRecord& rec) {
  const RowConversion to(kDeadlocksTable, source.store_path, &source.layout);
  using R = DeadlockRow;
  return DeadlockRow{
      .run_id = source.run_id,
      .deadlock_index = to.count(&R::deadlock_index, index),
      .time_s = rec.time_s,
      .agvs = agv_list(rec.agvs),
      .node = to.node(&R::node, rec.node),
      .resolved_s = rec.resolved_s,
      .mover = to.agv(&R::mover, rec.mover),
      .resolution = rec.resolution,
  };
}

EventRow make_event_row(const RunRowsSource& source, std::size_t seq, const TraceEvent& event) {
  const RowConversion to(kEventsTable, source.store_path, &source.layout);
  using R = EventRow;
  return EventRow{
      .run_id = source.run_id,
      .seq = to.count(&R::seq, seq),
      .time_s = event.time_s,
      .kind = std::string(to_string(event.kind)),
      .agv = to.agv(&R::agv, event.agv),
      .node = to.node(&R::node, event.node),
      .to_node = to.node(&R::to_node, event.to_node),
      .aisle = to.aisle(&R::aisle, event.aisle),
      .value = event.value,
  };
}

}  // namespace agvsim
