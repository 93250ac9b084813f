#include "agvsim/io/result_store.hpp"

#include "agvsim/io/process_owner.hpp"

#include "result_schema.hpp"
#include "row_writer.hpp"
#include "run_rows.hpp"
#include "shift_rows.hpp"
#include "sqlite_handle.hpp"
#include "store_tables.hpp"
#include "table_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>


#include <algorithm>
#include <iterator>
#include <optional>
#include <string_view>

namespace agvsim {

StoreError::StoreError(std::string file, const std::string& problem)
    : std::runtime_error(file.empty() ? problem : file + ": " + problem), file_(std::move(file)) {}

namespace {

// Optional text the caller leaves empty when it did not record it: NULL in
// the store, as docs/sql.md promises for "not recorded".
std::optional<std::string> empty_as_null(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return text;
}

}  // namespace

struct ResultStore::Connection {
  Connection(const std::string& path, StoreAccess access) : db(open_result_store(path, access)) {}

  sqlite::Database db;  // first: the statements below are finalised before it closes
  TableWriter<decltype(kRunsTable)> runs{db, kRunsTable};
  TableWriter<decltype(kRunParamsTable)> run_params{db, kRunParamsTable};
  TableWriter<decltype(kTasksTable)> tasks{db, kTasksTable};
  TableWriter<decltype(kAgvsTable)> agvs{db, kAgvsTable};
  TableWriter<decltype(kConflictsTable)> conflicts{db, kConflictsTable};
  TableWriter<decltype(kDeadlocksTable)> deadlocks{db, kDeadlocksTable};
  TableWriter<decltype(kEventsTable)> events{db, kEventsTable};
  TableWriter<decltype(kTrainingRunsTable)> training_runs{db, kTrainingRunsTable};
  TableWriter<decltype(kTrainingEpisodesTable)> training_episodes{db, kTrainingEpisodesTable};
  TableWriter<decltype(kTrainingEvaluationsTable)> training_evaluations{db, kTrainingEvaluationsTable};
  TableWriter<decltype(kBatchesTable)> batches{db, kBatchesTable};
  ShiftWriters shift{db};
};

ResultStore::ResultStore(const std::string& path) : ResultStore(path, StoreAccess::read_write) {}
ResultStore::ResultStore(const std::string& path, StoreAccess access)
    : connection_(std::make_unique<Connection>(path, access)) {}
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
  c.runs.insert(make_run_row(path(), info, result, layout, tasks));
  const std::int64_t run_id = c.runs.last_row_id();
  const RunRowsSource source{path(), layout, run_id};

  for (const RunParamRow& row : make_run_param_rows(run_id, info)) c.run_params.insert(row);
  for (const TaskRecord& rec : result.tasks) c.tasks.insert(make_task_row(source, rec, tasks));
  for (std::size_t i = 0; i < result.agvs.size(); ++i) c.agvs.insert(make_agv_row(source, i, result.agvs[i]));
  for (std::size_t i = 0; i < result.conflicts.size(); ++i) {
    c.conflicts.insert(make_conflict_row(source, i, result.conflicts[i]));
  }
  for (std::size_t i = 0; i < result.deadlocks.size(); ++i) {
    c.deadlocks.insert(make_deadlock_row(source, i, result.deadlocks[i]));
  }
  write_shift_rows(c.shift, path(), run_id, result, layout, tasks);
  if (events != nullptr) {
    for (std::size_t i = 0; i < events->size(); ++i) c.events.insert(make_event_row(source, i, (*events)[i]));
  }

  transaction.commit();
  return run_id;
}

std::int64_t ResultStore::begin_training_run(const TrainingRunInfo& info) {
  Connection& c = *connection_;
  const RowConversion to(kTrainingRunsTable, path());
  using R = TrainingRunRow;
  const ProcessOwner owner = this_process();
  const TrainingRunRow row{
      .policy = info.policy,
      .seed = to.count(&R::seed, info.seed),
      .episodes = to.count(&R::episodes, info.episodes),
      .epsilon = info.epsilon,
      .layout = info.layout,
      .tasks_file = info.tasks_file,
      .status = "running",
      .actions = empty_as_null(info.actions),
      .reward_kind = empty_as_null(info.reward_kind),
      .pid = owner.pid,
      .host = owner.host,
  };
  sqlite::ImmediateTransaction transaction(c.db);
  c.training_runs.insert(row);
  const std::int64_t id = c.training_runs.last_row_id();
  transaction.commit();
  return id;
}

void ResultStore::write_training_episode(std::int64_t training_run, const TrainingEpisodeRow& episode) {
  Connection& c = *connection_;
  const RowConversion to(kTrainingEpisodesTable, path());
  using R = StoredEpisodeRow;
  const StoredEpisodeRow row{
      .run = training_run,
      .episode = to.count(&R::episode, episode.episode),
      .reward = episode.reward,
      .energy_j = episode.energy_j,
      .makespan_s = episode.makespan_s,
      .tasks_completed = to.count(&R::tasks_completed, episode.tasks_completed),
      .conflicts = to.count(&R::conflicts, episode.conflicts),
      .collisions = to.count(&R::collisions, episode.collisions),
      .epsilon = episode.epsilon,
      .status = episode.status,
      .wall_s = episode.wall_s,
  };
  sqlite::ImmediateTransaction transaction(c.db);
  c.training_episodes.insert(row);
  transaction.commit();
}

void ResultStore::write_training_evaluation(std::int64_t training_run, const TrainingEvaluationRow& evaluation) {
  Connection& c = *connection_;
  const RowConversion to(kTrainingEvaluationsTable, path());
  using R = StoredEvaluationRow;
  const StoredEvaluationRow row{
      .run = training_run,
      .after_episodes = to.count(&R::after_episodes, evaluation.after_episodes),
      .tasks_completed = to.count(&R::tasks_completed, std::optional<std::uint64_t>(evaluation.tasks_completed)),
      .energy_j = evaluation.energy_j,
      .makespan_s = evaluation.makespan_s,
      .conflicts = to.count(&R::conflicts, std::optional<std::uint64_t>(evaluation.conflicts)),
      .collisions = to.count(&R::collisions, std::optional<std::uint64_t>(evaluation.collisions)),
      .reward = evaluation.reward,
      .status = evaluation.status,
      .wall_s = evaluation.wall_s,
      .best = evaluation.best ? 1 : 0,
  };
  sqlite::ImmediateTransaction transaction(c.db);
  c.training_evaluations.insert(row);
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
  const RowConversion to(kBatchesTable, path());
  const ProcessOwner owner = this_process();
  const BatchRow row{
      .kind = info.kind,
      .name = info.name,
      .status = "running",
      .planned_runs = to.count(&BatchRow::planned_runs, info.planned_runs),
      .pid = owner.pid,
      .host = owner.host,
  };
  sqlite::ImmediateTransaction transaction(c.db);
  c.batches.insert(row);
  const std::int64_t id = c.batches.last_row_id();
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

namespace {

// A read transaction: every SELECT inside it sees the same state of the
// file, so a run deleted meanwhile is never read half. Rolled back (nothing
// to commit) when it ends.
class ReadSnapshot {
 public:
  explicit ReadSnapshot(const sqlite::Database& db) : db_(db) { db_.execute("BEGIN", "cannot start reading"); }
  ReadSnapshot(const ReadSnapshot&) = delete;
  ReadSnapshot& operator=(const ReadSnapshot&) = delete;
  ~ReadSnapshot() { sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr); }

 private:
  const sqlite::Database& db_;
};

void require_run(const sqlite::Database& db, std::int64_t run_id) {
  sqlite::Statement exists(db, "SELECT count(*) FROM runs WHERE run_id = ?1");
  exists.bind_integer(1, run_id);
  if (!exists.step("cannot read runs") || exists.column_integer(0) != 1) {
    throw StoreError(db.path(), fmt::format("runs: no run {}", run_id));
  }
}

}  // namespace

StoredRun ResultStore::read_run(std::int64_t run_id) const {
  const sqlite::Database& db = connection_->db;
  const ReadSnapshot snapshot(db);
  std::vector<RunRow> runs = read_rows(db, kRunsTable, run_id);
  if (runs.empty()) throw StoreError(path(), fmt::format("runs: no run {}", run_id));
  StoredRun run;
  run.run = std::move(runs.front());
  run.params = read_rows(db, kRunParamsTable, run_id);
  run.tasks = read_rows(db, kTasksTable, run_id);
  run.agvs = read_rows(db, kAgvsTable, run_id);
  run.conflicts = read_rows(db, kConflictsTable, run_id);
  run.deadlocks = read_rows(db, kDeadlocksTable, run_id);
  run.agv_states = read_rows(db, kAgvStatesTable, run_id);
  run.charges = read_rows(db, kChargesTable, run_id);
  run.breakdowns = read_rows(db, kBreakdownsTable, run_id);
  run.flat_batteries = read_rows(db, kFlatBatteriesTable, run_id);
  run.battery_samples = read_rows(db, kBatterySamplesTable, run_id);
  run.charger_queue = read_rows(db, kChargerQueueTable, run_id);
  run.rack_fill = read_rows(db, kRackFillTable, run_id);
  run.gridlocks = read_rows(db, kGridlocksTable, run_id);
  run.gridlock_agvs = read_rows(db, kGridlockAgvsTable, run_id);
  return run;
}

std::vector<EventRow> ResultStore::read_trace(std::int64_t run_id) const {
  const sqlite::Database& db = connection_->db;
  const ReadSnapshot snapshot(db);
  require_run(db, run_id);
  return read_rows(db, kEventsTable, run_id);
}

namespace {

// Runs one read-only statement for query() and query_table(), `function`
// naming the caller in the refusals, and hands each row to `on_row`.
template <typename OnRow>
void run_read_only(const sqlite::Database& db, std::string_view function, const std::string& sql,
                   const std::vector<std::string>& params, OnRow&& on_row) {
  sqlite::Statement statement(db, sql);
  if (!statement.is_read_only()) {
    throw StoreError(db.path(), fmt::format("{} only reads; refused '{}'", function, sql));
  }
  if (params.size() != static_cast<std::size_t>(statement.parameter_count())) {
    throw StoreError(db.path(), fmt::format("'{}' takes {} parameter(s) but {} were given", sql,
                                            statement.parameter_count(), params.size()));
  }
  for (std::size_t i = 0; i < params.size(); ++i) statement.bind_text(static_cast<int>(i) + 1, params[i]);
  while (statement.step(fmt::format("cannot run '{}'", sql))) on_row(statement);
  // BEGIN counts as read-only to SQLite, but an open transaction would block every later write_run.
  if (sqlite3_get_autocommit(db.get()) == 0) {
    db.execute("ROLLBACK", "cannot roll back");
    throw StoreError(db.path(), fmt::format("{} may not open a transaction; refused '{}'", function, sql));
  }
}

// A cell as text: NULL as std::nullopt, REAL in the shortest form that reads back exactly.
std::optional<std::string> cell_text(const sqlite::Statement& statement, int column) {
  switch (statement.column_type(column)) {
    case SQLITE_NULL: return std::nullopt;
    case SQLITE_INTEGER: return fmt::format("{}", statement.column_integer(column));
    case SQLITE_FLOAT: return fmt::format("{}", statement.column_real(column));
    default: return statement.column_text(column);
  }
}

// The names SQLite gives the statement's result columns: the AS alias, else
// the column's name. sqlite::Statement keeps its handle to itself, so the
// names come from a second compile of a text it has already accepted.
std::vector<std::string> result_column_names(const sqlite::Database& db, const std::string& sql) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db.get(), sql.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
    sqlite3_finalize(raw);
    db.fail(fmt::format("cannot prepare '{}'", sql));
  }
  std::vector<std::string> names;
  for (int column = 0; column < sqlite3_column_count(raw); ++column) {
    const char* name = sqlite3_column_name(raw, column);
    names.emplace_back(name == nullptr ? "" : name);
  }
  sqlite3_finalize(raw);
  return names;
}

}  // namespace

std::vector<std::vector<std::string>> ResultStore::query(const std::string& sql,
                                                         const std::vector<std::string>& params) const {
  std::vector<std::vector<std::string>> rows;
  run_read_only(connection_->db, "query()", sql, params, [&rows](const sqlite::Statement& statement) {
    std::vector<std::string>& row = rows.emplace_back();
    for (int column = 0; column < statement.column_count(); ++column) {
      row.push_back(cell_text(statement, column).value_or(""));
    }
  });
  return rows;
}

QueryResult ResultStore::query_table(const std::string& sql, const std::vector<std::string>& params) const {
  QueryResult result;
  result.file = path();
  result.sql = sql;
  run_read_only(connection_->db, "query_table()", sql, params, [&result](const sqlite::Statement& statement) {
    std::vector<QueryResult::Cell>& row = result.rows.emplace_back();
    for (int column = 0; column < statement.column_count(); ++column) row.push_back(cell_text(statement, column));
  });
  result.columns = result_column_names(connection_->db, sql);
  return result;
}

std::size_t QueryResult::column(std::string_view name) const {
  const auto found = std::find(columns.begin(), columns.end(), name);
  if (found == columns.end()) {
    throw StoreError(file, fmt::format("no column '{}' in the result of '{}' (its columns: {})", name, sql,
                                       fmt::join(columns, ", ")));
  }
  // Two columns of one name (a join's SELECT *) would make the answer a guess.
  if (std::find(std::next(found), columns.end(), name) != columns.end()) {
    throw StoreError(file, fmt::format("two columns named '{}' in the result of '{}'", name, sql));
  }
  return static_cast<std::size_t>(found - columns.begin());
}

}  // namespace agvsim
