#include "agvsim/io/result_store.hpp"

#include "agvsim/core/gridlock_time.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/shift_kpis.hpp"

#include "result_schema.hpp"
#include "row_writer.hpp"
#include "shift_rows.hpp"
#include "sqlite_handle.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <optional>
#include <string_view>

namespace agvsim {

StoreError::StoreError(std::string file, const std::string& problem)
    : std::runtime_error(file.empty() ? problem : file + ": " + problem), file_(std::move(file)) {}

namespace {

std::string join_agvs(const std::vector<std::size_t>& agvs) {
  std::string text;
  for (const std::size_t agv : agvs) {
    if (!text.empty()) text += ',';
    text += fmt::format("{}", agv + 1);
  }
  return text;
}

// Optional text the caller leaves empty when it did not record it: NULL in
// the store, as docs/sql.md promises for "not recorded".
std::optional<std::string> empty_as_null(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return text;
}

}  // namespace

struct ResultStore::Connection {
  explicit Connection(const std::string& path) : db(open_result_store(path)) {}

  sqlite::Database db;  // first: the statements below are finalised before it closes
  TableInsert runs{db,
                   "runs",
                   {"policy", "scenario", "seed", "layout", "tasks_file", "energy_preset", "agvs", "tasks",
                    "tasks_completed", "makespan_s", "end_s", "total_energy_j", "energy_lower_bound_j", "conflicts",
                    "conflicts_vertex", "conflicts_head_on", "conflicts_following", "deadlocks", "wait_s", "events",
                    "status", "wall_s", "dispatcher", "shift_s", "orders_refused", "orders_per_hour", "lead_p50_s",
                    "lead_p90_s", "lead_p95_s", "lead_max_s", "lead_mean_s", "energy_per_order_j",
                    "energy_per_hour_j", "late_orders", "max_charger_queue", "flat_batteries", "breakdowns",
                    "gridlocks", "gridlock_s", "work_lower_bound_j", "energy_ratio", "scenario_key", "batch_id"}};
  TableInsert run_params{db, "run_params", {"run_id", "key", "value"}};
  TableInsert tasks{db,
                    "tasks",
                    {"run_id", "task_index", "task_id", "agv", "type", "load_name", "unload_name", "load", "unload",
                     "payload_kg", "release_s", "start_s", "pickup_s", "complete_s", "distance_m", "energy_j",
                     "wait_s", "due_s", "priority", "dispatch_wait_s", "travel_empty_s", "travel_loaded_s",
                     "door_wait_s", "service_s", "other_s", "refused"}};
  TableInsert agvs{db,
                   "agvs",
                   {"run_id", "agv", "home_node", "distance_m", "energy_j", "energy_to_load_j", "energy_loaded_j",
                    "energy_returning_j", "energy_idle_j", "moving_s", "idle_s", "wait_s", "halt_s", "service_s",
                    "tasks_done", "decisions", "invalid_moves", "refused_moves", "finished_s", "final_soc",
                    "charges", "breakdowns", "broken_s"}};
  TableInsert conflicts{
      db, "conflicts", {"run_id", "conflict_index", "time_s", "kind", "agv", "blocker", "node", "aisle", "duration_s"}};
  TableInsert deadlocks{
      db, "deadlocks", {"run_id", "deadlock_index", "time_s", "agvs", "node", "resolved_s", "mover", "resolution"}};
  TableInsert events{
      db, "events", {"run_id", "seq", "time_s", "kind", "agv", "node", "to_node", "aisle", "value"}};
  TableInsert training_runs{db,
                            "training_runs",
                            {"policy", "seed", "episodes", "epsilon", "layout", "tasks_file", "status", "actions",
                             "reward_kind"}};
  TableInsert training_episodes{db,
                                "training_episodes",
                                {"run", "episode", "reward", "energy_j", "makespan_s", "tasks_completed",
                                 "conflicts", "collisions", "epsilon", "status", "wall_s"}};
  TableInsert training_evaluations{db,
                                   "training_evaluations",
                                   {"run", "after_episodes", "tasks_completed", "energy_j", "makespan_s",
                                    "conflicts", "collisions", "reward", "status", "wall_s", "best"}};
  ShiftInserts shift{db};
};

ResultStore::ResultStore(const std::string& path) : connection_(std::make_unique<Connection>(path)) {}
ResultStore::~ResultStore() = default;
ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;

const std::string& ResultStore::path() const { return connection_->db.path(); }

std::int64_t ResultStore::schema_version() const { return read_schema_version(connection_->db); }

std::int64_t ResultStore::write_run(const RunInfo& info, const RunResult& result, const Layout& layout,
                                    const std::vector<Task>& tasks, const std::vector<TraceEvent>* events) {
  Connection& c = *connection_;
  if (result.tasks.size() != tasks.size()) {
    throw StoreError(path(), fmt::format("tasks: the run has {} task records but the task list has {} tasks; "
                                         "nothing of the run was written",
                                         result.tasks.size(), tasks.size()));
  }
  // Due times in the order of the task records (an index outside the task
  // list is refused below, when its tasks row is written).
  std::vector<std::optional<double>> due_s;
  due_s.reserve(result.tasks.size());
  for (const TaskRecord& rec : result.tasks) {
    due_s.push_back(rec.task < tasks.size() ? tasks[rec.task].due_s : std::nullopt);
  }
  const ShiftKpis kpis = shift_kpis(result, due_s);
  // A run that did not finish is held against the bound of its work, or
  // stored as not comparable (NULL): never a ratio below 1.
  const LowerBoundComparison bound = compare_with_lower_bound(result, tasks.size(), info.work_done_lower_bound_j);

  sqlite::ImmediateTransaction transaction(c.db);

  const auto& by_kind = result.conflicts_by_kind;
  RowWriter runs_row(c.runs, layout);
  runs_row
      .text(info.policy).text(info.scenario).count(info.seed).text(info.layout).text(info.tasks_file)
      .text(info.energy_preset).count(result.agvs.size()).count(tasks.size()).count(result.tasks_completed)
      .real(result.tasks_completed > 0 ? std::optional<double>(result.makespan_s) : std::nullopt).real(result.end_s).real(result.total_energy_j).real(result.energy_lower_bound_j)
      .count(result.conflict_count())
      .count(by_kind[static_cast<std::size_t>(ConflictKind::vertex)])
      .count(by_kind[static_cast<std::size_t>(ConflictKind::head_on)])
      .count(by_kind[static_cast<std::size_t>(ConflictKind::following)])
      .count(result.deadlocks.size()).real(result.wait_s).count(result.events).text(to_string(result.status))
      .real(result.wall_s).text(result.dispatcher).real(result.shift_s).count(result.orders_refused)
      .real(kpis.orders_per_hour).real(kpis.lead_p50_s).real(kpis.lead_p90_s).real(kpis.lead_p95_s)
      .real(kpis.lead_max_s).real(kpis.lead_mean_s).real(kpis.energy_per_order_j).real(kpis.energy_per_hour_j)
      .count(kpis.late).count(kpis.max_charger_queue).count(kpis.flat_batteries).count(kpis.breakdowns)
      .count(result.gridlocks.size()).real(gridlock_blocked_s(result));
  // work_lower_bound_j and energy_ratio: NULL when not comparable.
  if (bound.basis == BoundBasis::not_comparable) {
    runs_row.null();
  } else {
    runs_row.real(bound.bound_j);
  }
  if (bound.ratio) {
    runs_row.real(*bound.ratio);
  } else {
    runs_row.null();
  }
  runs_row.text(scenario_fingerprint(layout, tasks, info.energy_preset, info.scenario_settings, info.tasks_generator));
  if (info.batch_id) {
    runs_row.integer(*info.batch_id);
  } else {
    runs_row.null();
  }
  runs_row.insert();
  const std::int64_t run_id = sqlite3_last_insert_rowid(c.db.get());

  for (const auto& [key, value] : info.params) {
    RowWriter(c.run_params, layout).integer(run_id).text(key).text(value).insert();
  }
  for (const auto& setting : info.scenario_settings) {
    const bool given = std::any_of(info.params.begin(), info.params.end(),
                                   [&setting](const auto& p) { return p.first == setting.first; });
    if (!given) RowWriter(c.run_params, layout).integer(run_id).text(setting.first).text(setting.second).insert();
  }

  for (const TaskRecord& rec : result.tasks) {
    if (rec.task >= tasks.size()) {
      throw StoreError(path(), fmt::format("tasks.task_index: task record {} is outside the task list ({} tasks); "
                                           "nothing of the run was written",
                                           rec.task, tasks.size()));
    }
    const Task& task = tasks[rec.task];
    RowWriter(c.tasks, layout)
        .integer(run_id).count(rec.task).text(task.id).agv(rec.agv).text(to_string(task.type))
        .text(task.load_name).text(task.unload_name).node(rec.load_node).node(rec.unload_node)
        .real(task.payload_kg).real(rec.release_s).real(rec.start_s).real(rec.pickup_s).real(rec.complete_s)
        .real(rec.distance_m).real(rec.energy_j).real(rec.wait_s).real(task.due_s).integer(task.priority)
        .real(rec.dispatch_wait_s).real(rec.travel_empty_s).real(rec.travel_loaded_s).real(rec.door_wait_s)
        .real(rec.service_s).real(rec.other_s)
        .text_or_null(rec.refused)
        .insert();
  }

  for (std::size_t i = 0; i < result.agvs.size(); ++i) {
    const AgvRecord& rec = result.agvs[i];
    const auto phase_j = [&rec](TaskPhase phase) { return rec.energy_by_phase_j[static_cast<std::size_t>(phase)]; };
    RowWriter(c.agvs, layout)
        .integer(run_id).agv(i).node(rec.home_node).real(rec.distance_m).real(rec.energy_j)
        .real(phase_j(TaskPhase::to_load)).real(phase_j(TaskPhase::loaded)).real(phase_j(TaskPhase::returning))
        .real(phase_j(TaskPhase::idle)).real(rec.moving_s).real(rec.idle_s).real(rec.wait_s).real(rec.halt_s)
        .real(rec.service_s).count(rec.tasks_done).count(rec.decisions).count(rec.invalid_moves)
        .count(rec.refused_moves).real(rec.finished_s).real(rec.final_soc).count(rec.charges)
        .count(rec.breakdowns).real(rec.broken_s)
        .insert();
  }

  for (std::size_t i = 0; i < result.conflicts.size(); ++i) {
    const ConflictRecord& rec = result.conflicts[i];
    RowWriter(c.conflicts, layout)
        .integer(run_id).count(i).real(rec.time_s).text(to_string(rec.kind)).agv(rec.agv).agv(rec.blocker)
        .node(rec.node).aisle(rec.aisle).real(rec.duration_s)
        .insert();
  }

  for (std::size_t i = 0; i < result.deadlocks.size(); ++i) {
    const DeadlockRecord& rec = result.deadlocks[i];
    RowWriter(c.deadlocks, layout)
        .integer(run_id).count(i).real(rec.time_s).text(join_agvs(rec.agvs)).node(rec.node).real(rec.resolved_s)
        .agv(rec.mover).text(rec.resolution)
        .insert();
  }

  write_shift_rows(c.shift, run_id, result, layout, tasks);

  if (events != nullptr) {
    for (std::size_t i = 0; i < events->size(); ++i) {
      const TraceEvent& e = (*events)[i];
      RowWriter(c.events, layout)
          .integer(run_id).count(i).real(e.time_s).text(to_string(e.kind)).agv(e.agv).node(e.node)
          .node(e.to_node).aisle(e.aisle).real(e.value)
          .insert();
    }
  }

  transaction.commit();
  return run_id;
}

std::int64_t ResultStore::begin_training_run(const TrainingRunInfo& info) {
  Connection& c = *connection_;
  sqlite::ImmediateTransaction transaction(c.db);
  RowWriter(c.training_runs)
      .text(info.policy).count(info.seed).count(info.episodes).real(info.epsilon).text(info.layout)
      .text(info.tasks_file).text("running").text_or_null(empty_as_null(info.actions))
      .text_or_null(empty_as_null(info.reward_kind))
      .insert();
  const std::int64_t id = sqlite3_last_insert_rowid(c.db.get());
  transaction.commit();
  return id;
}

void ResultStore::write_training_episode(std::int64_t training_run, const TrainingEpisodeRow& row) {
  Connection& c = *connection_;
  sqlite::ImmediateTransaction transaction(c.db);
  RowWriter(c.training_episodes)
      .integer(training_run).count(row.episode).real(row.reward).real(row.energy_j).real(row.makespan_s)
      .count(row.tasks_completed).count(row.conflicts).count(row.collisions).real(row.epsilon).text(row.status)
      .real(row.wall_s)
      .insert();
  transaction.commit();
}

void ResultStore::write_training_evaluation(std::int64_t training_run, const TrainingEvaluationRow& row) {
  Connection& c = *connection_;
  sqlite::ImmediateTransaction transaction(c.db);
  RowWriter(c.training_evaluations)
      .integer(training_run).count(row.after_episodes).count(row.tasks_completed).real(row.energy_j)
      .real(row.makespan_s).count(row.conflicts).count(row.collisions).real(row.reward).text(row.status)
      .real(row.wall_s).integer(row.best ? 1 : 0)
      .insert();
  transaction.commit();
}

void ResultStore::set_training_best(std::int64_t training_run, std::size_t after_episodes) {
  Connection& c = *connection_;
  if (after_episodes > kIntegerMax) {
    throw StoreError(path(), fmt::format("training_runs.best_after_episodes: {} is above 2^63 - 1", after_episodes));
  }
  const auto after = static_cast<std::int64_t>(after_episodes);
  sqlite::ImmediateTransaction transaction(c.db);
  // The column names an evaluation; SQLite cannot add a composite foreign key
  // to an existing table, so the evaluation's existence is checked here.
  sqlite::Statement exists(c.db, "SELECT count(*) FROM training_evaluations WHERE run = ?1 AND after_episodes = ?2");
  exists.bind_integer(1, training_run);
  exists.bind_integer(2, after);
  if (!exists.step("cannot read training_evaluations") || exists.column_integer(0) != 1) {
    throw StoreError(path(), fmt::format("training_runs.best_after_episodes: training run {} has no evaluation "
                                         "after {} episodes",
                                         training_run, after_episodes));
  }
  sqlite::Statement update(c.db, "UPDATE training_runs SET best_after_episodes = ?1 WHERE id = ?2");
  update.bind_integer(1, after);
  update.bind_integer(2, training_run);
  update.step("cannot update training_runs");
  transaction.commit();
}

void ResultStore::finish_training_run(std::int64_t training_run, const std::string& status,
                                      const std::string& model_file) {
  Connection& c = *connection_;
  sqlite::ImmediateTransaction transaction(c.db);
  sqlite::Statement update(c.db, "UPDATE training_runs SET status = ?1, model_file = ?2 WHERE id = ?3");
  update.bind_text(1, status);
  if (model_file.empty()) {
    update.bind_null(2);
  } else {
    update.bind_text(2, model_file);
  }
  update.bind_integer(3, training_run);
  update.step("cannot update training_runs");
  if (sqlite3_changes(c.db.get()) != 1) {
    throw StoreError(path(), fmt::format("training_runs: no training run {}", training_run));
  }
  transaction.commit();
}

std::int64_t ResultStore::begin_batch(const BatchInfo& info) {
  Connection& c = *connection_;
  if (info.planned_runs > kIntegerMax) {
    throw StoreError(path(), fmt::format("batches.planned_runs: {} is above 2^63 - 1", info.planned_runs));
  }
  sqlite::ImmediateTransaction transaction(c.db);
  sqlite::Statement insert(c.db, "INSERT INTO batches (kind, name, status, planned_runs, pid) "
                                 "VALUES (?1, ?2, 'running', ?3, ?4)");
  insert.bind_text(1, info.kind);
  insert.bind_text(2, info.name);
  insert.bind_integer(3, static_cast<std::int64_t>(info.planned_runs));
  insert.bind_integer(4, static_cast<std::int64_t>(::getpid()));
  insert.step("cannot write batches");
  const std::int64_t id = sqlite3_last_insert_rowid(c.db.get());
  transaction.commit();
  return id;
}

void ResultStore::finish_batch(std::int64_t batch_id, const std::string& status) {
  Connection& c = *connection_;
  sqlite::ImmediateTransaction transaction(c.db);
  sqlite::Statement update(c.db, "UPDATE batches SET status = ?1, "
                                 "finished_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') WHERE batch_id = ?2");
  update.bind_text(1, status);
  update.bind_integer(2, batch_id);
  update.step("cannot update batches");
  if (sqlite3_changes(c.db.get()) != 1) throw StoreError(path(), fmt::format("batches: no batch {}", batch_id));
  transaction.commit();
}

std::vector<std::vector<std::string>> ResultStore::query(const std::string& sql,
                                                         const std::vector<std::string>& params) const {
  const sqlite::Database& db = connection_->db;
  sqlite::Statement statement(db, sql);
  if (!statement.is_read_only()) {
    throw StoreError(path(), fmt::format("query() only reads; refused '{}'", sql));
  }
  if (params.size() != static_cast<std::size_t>(statement.parameter_count())) {
    throw StoreError(path(), fmt::format("'{}' takes {} parameter(s) but {} were given", sql,
                                         statement.parameter_count(), params.size()));
  }
  for (std::size_t i = 0; i < params.size(); ++i) statement.bind_text(static_cast<int>(i) + 1, params[i]);

  std::vector<std::vector<std::string>> rows;
  while (statement.step(fmt::format("cannot run '{}'", sql))) {
    std::vector<std::string>& row = rows.emplace_back();
    for (int column = 0; column < statement.column_count(); ++column) {
      switch (statement.column_type(column)) {
        case SQLITE_NULL: row.emplace_back(); break;
        case SQLITE_INTEGER: row.push_back(fmt::format("{}", statement.column_integer(column))); break;
        case SQLITE_FLOAT: row.push_back(fmt::format("{}", statement.column_real(column))); break;
        default: row.push_back(statement.column_text(column)); break;
      }
    }
  }
  // BEGIN counts as read-only to SQLite, but an open transaction would block every later write_run.
  if (sqlite3_get_autocommit(db.get()) == 0) {
    db.execute("ROLLBACK", "cannot roll back");
    throw StoreError(path(), fmt::format("query() may not open a transaction; refused '{}'", sql));
  }
  return rows;
}

}  // namespace agvsim
