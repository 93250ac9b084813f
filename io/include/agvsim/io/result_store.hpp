// The results store: every run's summary, tasks, AGVs, conflicts, deadlocks,
// gridlocks, shift records (KPIs, charges, breakdowns, fleet samples, rack
// fill) and (on request) its trace in one SQLite file, so sweeps can be
// compared with plain SQL. docs/sql.md lists every table and column with its unit.
#pragma once

#include "agvsim/io/scenario_identity.hpp"
#include "agvsim/io/store_rows.hpp"

#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/core/trace.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace agvsim {

// What the caller knows about a run beyond its RunResult.
struct RunInfo {
  std::string policy;         // e.g. "dstar-lite"
  std::string layout;         // path as given
  std::string tasks_file;     // path as given
  std::uint64_t seed = 0;     // stored as SQLite INTEGER: at most 2^63 - 1
  std::string energy_preset;  // "paper" | "physical"
  std::vector<std::pair<std::string, std::string>> params;  // every parameter, key=value; keys unique
  std::string scenario;       // readable name, e.g. "paper/tasks" (default_scenario_name)
  // The scenario's settings (describe_scenario_settings): stored in
  // run_params (keys not in params) and, with the layout, tasks and energy
  // preset, fingerprinted into runs.scenario_key.
  KeyValues scenario_settings;
  // Set when the tasks were drawn per seed: the generator's settings, which
  // identify the scenario instead of the tasks (scenario_fingerprint).
  std::string tasks_generator;
  // The lower bound of the work done (energy_lower_bound_done_j) of a run
  // that did not finish every task, for runs.energy_ratio; without it such a
  // run is stored as not comparable (NULL). A finished run needs none.
  std::optional<double> work_done_lower_bound_j;
  // The experiment or sweep the run belongs to (begin_batch); none for a
  // run of its own (simulate).
  std::optional<std::int64_t> batch_id;
};

// An experiment or a sweep (batches): its runs carry its id, and its status
// says whether it ran to the end.
struct BatchInfo {
  std::string kind;  // "experiment" | "sweep"
  std::string name;  // what it ran: the sweep file, the experiment's scenario
  std::size_t planned_runs = 0;
};

// A training run: one learner trained for a number of episodes (training_runs).
struct TrainingRunInfo {
  std::string policy;      // e.g. "qlearning"
  std::uint64_t seed = 0;  // seed of the learner and of episode e's simulation (seed + e)
  std::size_t episodes = 0;  // episodes asked for
  double epsilon = 0.0;      // LearnerOptions::epsilon (eps-maddpg's exploration)
  std::string layout;        // path as given
  std::string tasks_file;    // path as given
  std::string actions;       // the learner's action space, "route" | "paper"; empty: NULL (not recorded)
  std::string reward_kind;   // its reward, "energy" | "paper"; empty: NULL (not recorded)
};

// One training episode (training_episodes).
struct TrainingEpisodeRow {
  std::size_t episode = 0;  // 0-based
  double reward = 0.0;      // summed over the fleet
  double energy_j = 0.0;
  double makespan_s = 0.0;
  std::size_t tasks_completed = 0;
  std::size_t conflicts = 0;
  std::size_t collisions = 0;  // moves refused by the safety layer + invalid moves
  double epsilon = 0.0;        // exploration rate in the episode
  std::string status;          // RunStatus as text
  double wall_s = 0.0;
};

// One greedy evaluation during training (training_evaluations), taken after
// `after_episodes` training episodes (0: before the first).
struct TrainingEvaluationRow {
  std::size_t after_episodes = 0;
  std::size_t tasks_completed = 0;
  double energy_j = 0.0;
  double makespan_s = 0.0;
  std::size_t conflicts = 0;
  std::size_t collisions = 0;  // as in TrainingEpisodeRow
  double reward = 0.0;         // summed over the fleet
  std::string status;          // RunStatus as text
  double wall_s = 0.0;
  bool best = false;  // the best evaluation so far of its training run
};

// A store that cannot be opened, has an unknown schema, or refuses a value.
// what() is "<file>: <problem>", with SQLite's own message when it has one.
class StoreError : public std::runtime_error {
 public:
  StoreError(std::string file, const std::string& problem);
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// The rows of one read-only statement with its column names
// (ResultStore::query_table). Readers find a column by its name, so a column
// added to a view shifts none of them.
struct QueryResult {
  using Cell = std::optional<std::string>;  // SQL NULL is std::nullopt, never ""

  std::vector<std::string> columns;  // as SQLite names them: the AS alias, else the column's name
  std::vector<std::vector<Cell>> rows;
  std::string sql;   // the statement, for the error naming a missing column
  std::string file;  // the store's path, likewise

  // Position of the column `name` in every row. Throws StoreError naming
  // the column and the statement when no column or two columns have that name.
  std::size_t column(std::string_view name) const;
};

// How a ResultStore opens its file. A reader (report, replay) opens it
// read-only, so a store in a read-only folder or on read-only media can be
// read; every write_* and begin_* call then throws StoreError.
enum class StoreAccess { read_write, read_only };

// One SQLite file. Not thread-safe: one store per thread; several processes
// may write one file at once (WAL journal, writers wait up to busy_timeout_ms).
class ResultStore {
 public:
  // PRAGMA user_version of the schema this build writes; older files are
  // migrated on open, newer ones refused.
  static constexpr std::int64_t kSchemaVersion = 9;
  static constexpr int kBusyTimeoutMs = 10'000;

  // Opens or creates the file: WAL journal, foreign keys on, schema created
  // or migrated. Throws StoreError for a missing directory, a file that is
  // not an agvsim store, or a schema newer than kSchemaVersion.
  explicit ResultStore(const std::string& path);
  // With StoreAccess::read_only: opens an existing file without creating,
  // migrating or writing anything (no StoreError for a read-only folder).
  // A file of an older schema, or with report views of an older agvsim, is
  // upgraded first when it can be written, else refused with a message
  // saying so; a missing file is refused ("no such results store").
  ResultStore(const std::string& path, StoreAccess access);
  ~ResultStore();
  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;

  // Writes the run in one transaction and returns its run_id, with the
  // runs row's ShiftKpis computed from `result` and the tasks' due times, and
  // its energy ratio by compare_with_lower_bound (core/lower_bound.hpp).
  // Node indexes are written as the layout's node ids, AGVs 1-based. A NaN
  // or infinite value, a node index outside the layout, a duplicate
  // parameter key, task records that do not match `tasks`, a fleet sample
  // without one state of charge per AGV, a flat battery's order outside
  // `tasks` or a gridlock without one node per AGV throw StoreError (naming
  // table and column) and leave nothing of the run behind. Trace events are
  // written only when `events` is given.
  std::int64_t write_run(const RunInfo& info, const RunResult& result, const Layout& layout,
                         const std::vector<Task>& tasks, const std::vector<TraceEvent>* events = nullptr);

  // Starts a row of training_runs with status "running" and returns its id.
  std::int64_t begin_training_run(const TrainingRunInfo& info);
  // Appends one episode in its own transaction, so whatever was written
  // survives an interrupted training. Throws StoreError for NaN/infinite values.
  void write_training_episode(std::int64_t training_run, const TrainingEpisodeRow& row);
  // Appends one greedy evaluation in its own transaction, like an episode.
  // Throws StoreError for NaN/infinite values, an unknown training run or a
  // second evaluation after the same number of episodes.
  void write_training_evaluation(std::int64_t training_run, const TrainingEvaluationRow& row);
  // Records which evaluation's parameters the model kept
  // (training_runs.best_after_episodes). Throws StoreError for an unknown
  // training run or when it has no evaluation after `after_episodes` episodes.
  void set_training_best(std::int64_t training_run, std::size_t after_episodes);
  // Sets the final status ("completed", "interrupted", "failed") and the model
  // file written (empty: none).
  void finish_training_run(std::int64_t training_run, const std::string& status, const std::string& model_file);

  // Starts a batch with status "running", recording this process's id, and
  // returns its batch_id.
  std::int64_t begin_batch(const BatchInfo& info);
  // Sets the final status ("completed", "interrupted", "failed") and the end time.
  void finish_batch(std::int64_t batch_id, const std::string& status);

  // Run `run_id` as stored: its runs row and the rows of every per-run table
  // but the trace, each table in primary-key order (StoredRun), read in one
  // snapshot. Throws StoreError for an unknown run.
  StoredRun read_run(std::int64_t run_id) const;
  // The trace events of run `run_id` in order (none when it was written
  // without them). Throws StoreError for an unknown run.
  std::vector<EventRow> read_trace(std::int64_t run_id) const;

  // PRAGMA user_version of the open file.
  std::int64_t schema_version() const;

  // Runs one read-only statement with `params` bound as text to ?1, ?2, ...
  // and returns its rows as text: NULL as "", REAL in the shortest form that
  // reads back exactly. A statement that writes is refused.
  std::vector<std::vector<std::string>> query(const std::string& sql,
                                              const std::vector<std::string>& params = {}) const;
  // The same statement's rows with the column names, NULL as std::nullopt
  // (query() cannot tell NULL from an empty text); refused as query() refuses.
  QueryResult query_table(const std::string& sql, const std::vector<std::string>& params = {}) const;

  const std::string& path() const;

 private:
  struct Connection;
  std::unique_ptr<Connection> connection_;
};

}  // namespace agvsim
