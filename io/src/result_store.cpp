#include "agvsim/io/result_store.hpp"

#include "result_schema.hpp"
#include "sqlite_handle.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>

namespace agvsim {

StoreError::StoreError(std::string file, const std::string& problem)
    : std::runtime_error(file.empty() ? problem : file + ": " + problem), file_(std::move(file)) {}

namespace {

constexpr auto kIntegerMax = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

// One table's INSERT, compiled once per store and reused for every row.
struct TableInsert {
  TableInsert(const sqlite::Database& database, std::string_view table_name,
              std::vector<std::string_view> column_names)
      : db(&database),
        table(table_name),
        columns(std::move(column_names)),
        statement(database, fmt::format("INSERT INTO {} ({}) VALUES ({})", table, fmt::join(columns, ", "),
                                        fmt::join(std::vector<std::string_view>(columns.size(), "?"), ", "))) {}
  const sqlite::Database* db;
  std::string_view table;
  std::vector<std::string_view> columns;
  sqlite::Statement statement;
};

// Binds one row column by column, in the order of TableInsert::columns, so
// that a refused value can name its table and column.
class RowWriter {
 public:
  RowWriter(TableInsert& insert, const Layout& layout) : insert_(insert), layout_(&layout) {
    insert_.statement.reset();  // a failed earlier row may have left it mid-step
  }
  // For rows without nodes or aisles (training episodes).
  explicit RowWriter(TableInsert& insert) : insert_(insert) { insert_.statement.reset(); }

  RowWriter& integer(std::int64_t value) {
    insert_.statement.bind_integer(next(), value);
    return *this;
  }
  RowWriter& count(std::uint64_t value) {
    if (value > kIntegerMax) fail(fmt::format("{} is above 2^63 - 1, the largest SQLite INTEGER", value));
    return integer(static_cast<std::int64_t>(value));
  }
  RowWriter& real(double value) {
    if (std::isnan(value)) fail("the value is NaN");
    if (std::isinf(value)) fail(fmt::format("the value is infinite ({})", value));
    insert_.statement.bind_real(next(), value);
    return *this;
  }
  RowWriter& real(const std::optional<double>& value) { return value ? real(*value) : null(); }
  RowWriter& text(std::string_view value) {
    insert_.statement.bind_text(next(), value);
    return *this;
  }
  // Fleet indexes are 0-based inside agvsim; users count AGVs from 1.
  RowWriter& agv(std::size_t index) { return count(std::uint64_t{index} + 1); }
  RowWriter& agv(const std::optional<std::size_t>& index) { return index ? agv(*index) : null(); }
  RowWriter& node(NodeIndex index) {
    assert(layout_ != nullptr);
    if (index == kNoNode) return null();
    if (index >= layout_->node_count()) {
      fail(fmt::format("node index {} is not in the layout ({} nodes)", index, layout_->node_count()));
    }
    return text(layout_->node(index).id);
  }
  RowWriter& aisle(AisleIndex index) {
    assert(layout_ != nullptr);
    if (index == kNoAisle) return null();
    if (index >= layout_->aisle_count()) {
      fail(fmt::format("aisle index {} is not in the layout ({} aisles)", index, layout_->aisle_count()));
    }
    return integer(index);
  }
  RowWriter& null() {
    insert_.statement.bind_null(next());
    return *this;
  }

  void insert() {
    assert(bound_ == insert_.columns.size());
    insert_.statement.step(fmt::format("cannot insert into {}, so nothing of the run was written", insert_.table));
    insert_.statement.reset();
  }

 private:
  int next() {
    assert(bound_ < insert_.columns.size());
    return static_cast<int>(++bound_);
  }
  // Called before next(), so bound_ is the index of the refused column.
  [[noreturn]] void fail(std::string_view problem) const {
    throw StoreError(insert_.db->path(), fmt::format("{}.{}: {}; nothing of the run was written", insert_.table,
                                                     insert_.columns[bound_], problem));
  }

  TableInsert& insert_;
  const Layout* layout_ = nullptr;  // not owned; null for rows without nodes
  std::size_t bound_ = 0;
};

std::string join_agvs(const std::vector<std::size_t>& agvs) {
  std::string text;
  for (const std::size_t agv : agvs) {
    if (!text.empty()) text += ',';
    text += fmt::format("{}", agv + 1);
  }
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
                    "status", "wall_s"}};
  TableInsert run_params{db, "run_params", {"run_id", "key", "value"}};
  TableInsert tasks{db,
                    "tasks",
                    {"run_id", "task_index", "task_id", "agv", "type", "load_name", "unload_name", "load", "unload",
                     "payload_kg", "release_s", "start_s", "pickup_s", "complete_s", "distance_m", "energy_j",
                     "wait_s"}};
  TableInsert agvs{db,
                   "agvs",
                   {"run_id", "agv", "home_node", "distance_m", "energy_j", "energy_to_load_j", "energy_loaded_j",
                    "energy_returning_j", "energy_idle_j", "moving_s", "idle_s", "wait_s", "halt_s", "service_s",
                    "tasks_done", "decisions", "invalid_moves", "refused_moves", "finished_s"}};
  TableInsert conflicts{
      db, "conflicts", {"run_id", "conflict_index", "time_s", "kind", "agv", "blocker", "node", "aisle", "duration_s"}};
  TableInsert deadlocks{
      db, "deadlocks", {"run_id", "deadlock_index", "time_s", "agvs", "node", "resolved_s", "mover", "resolution"}};
  TableInsert events{
      db, "events", {"run_id", "seq", "time_s", "kind", "agv", "node", "to_node", "aisle", "value"}};
  TableInsert training_runs{
      db, "training_runs", {"policy", "seed", "episodes", "epsilon", "layout", "tasks_file", "status"}};
  TableInsert training_episodes{db,
                                "training_episodes",
                                {"run", "episode", "reward", "energy_j", "makespan_s", "tasks_completed",
                                 "conflicts", "collisions", "epsilon", "status", "wall_s"}};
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
  sqlite::ImmediateTransaction transaction(c.db);

  const auto& by_kind = result.conflicts_by_kind;
  RowWriter(c.runs, layout)
      .text(info.policy).text(info.scenario).count(info.seed).text(info.layout).text(info.tasks_file)
      .text(info.energy_preset).count(result.agvs.size()).count(tasks.size()).count(result.tasks_completed)
      .real(result.makespan_s).real(result.end_s).real(result.total_energy_j).real(result.energy_lower_bound_j)
      .count(result.conflict_count())
      .count(by_kind[static_cast<std::size_t>(ConflictKind::vertex)])
      .count(by_kind[static_cast<std::size_t>(ConflictKind::head_on)])
      .count(by_kind[static_cast<std::size_t>(ConflictKind::following)])
      .count(result.deadlocks.size()).real(result.wait_s).count(result.events).text(to_string(result.status))
      .real(result.wall_s)
      .insert();
  const std::int64_t run_id = sqlite3_last_insert_rowid(c.db.get());

  for (const auto& [key, value] : info.params) {
    RowWriter(c.run_params, layout).integer(run_id).text(key).text(value).insert();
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
        .real(rec.distance_m).real(rec.energy_j).real(rec.wait_s)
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
        .count(rec.refused_moves).real(rec.finished_s)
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
      .text(info.tasks_file).text("running")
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
