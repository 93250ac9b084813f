// The report views (docs/sql.md, "Report views") and their student_t
// table: created or replaced on open. The SQL of policy_comparison and
// paired_comparison is in comparison_views.cpp.
#include "agvsim/io/report_views.hpp"

#include "agvsim/core/student_t.hpp"

#include "result_views.hpp"

#include <fmt/format.h>

#include <array>
#include <string>
#include <string_view>

namespace agvsim {

namespace {

// policy as policy_comparison names it for a planner run under options other
// than its defaults ("eco(time_weight=100)"), so grouping tasks by policy
// keeps such runs apart.
constexpr std::string_view kTaskResults = R"sql(SELECT t.run_id,
       r.policy || coalesce('(' || (SELECT p.value FROM run_params p WHERE p.run_id = t.run_id
                                    AND p.key = 'policy_options') || ')', '') AS policy, r.scenario, r.dispatcher, r.seed,
       t.task_index, t.task_id, t.type, t.agv, t.load_name, t.unload_name, t.load, t.unload,
       t.release_s, t.start_s, t.pickup_s, t.complete_s, t.complete_s - t.release_s AS lead_s,
       t.energy_j, t.distance_m, t.wait_s, t.dispatch_wait_s, t.travel_empty_s, t.travel_loaded_s,
       t.door_wait_s, t.service_s, t.other_s, t.due_s, t.priority, t.refused
FROM tasks t JOIN runs r ON r.run_id = t.run_id)sql";

// The moving average is over the episodes stored so far: the first nine
// episodes average over 1..9 rows.
constexpr std::string_view kTrainingCurves = R"sql(SELECT e.run AS training_run, tr.policy, tr.seed,
       tr.epsilon, e.episode, e.epsilon AS episode_epsilon, e.reward,
       avg(e.reward) OVER (PARTITION BY e.run ORDER BY e.episode ROWS BETWEEN 9 PRECEDING AND CURRENT ROW)
         AS reward_avg10,
       e.energy_j, e.makespan_s, e.tasks_completed, e.conflicts, e.collisions, e.status
FROM training_episodes e JOIN training_runs tr ON tr.id = e.run)sql";

// Greedy evaluations during training, with their training run's learner:
// the numbers of the second Figure 4 chart. kept marks the evaluation whose
// parameters the model kept (training_runs.best_after_episodes).
constexpr std::string_view kTrainingEvaluationCurves = R"sql(SELECT v.run AS training_run, tr.policy, tr.seed,
       tr.epsilon, v.after_episodes, v.tasks_completed, v.energy_j, v.best,
       coalesce(v.after_episodes = tr.best_after_episodes, 0) AS kept
FROM training_evaluations v JOIN training_runs tr ON tr.id = v.run)sql";

struct ViewDefinition {
  std::string name;
  std::string create_sql;  // exactly as sqlite_schema.sql keeps it
};

std::array<ViewDefinition, 5> view_definitions() {
  const auto create = [](std::string_view name, std::string_view body) {
    return ViewDefinition{std::string(name), fmt::format("CREATE VIEW {} AS {}", name, body)};
  };
  return {create("policy_comparison", policy_comparison_sql()),
          create("paired_comparison", paired_comparison_sql()), create("task_results", kTaskResults),
          create("training_curves", kTrainingCurves),
          create("training_evaluation_curves", kTrainingEvaluationCurves)};
}

bool views_are_current(const sqlite::Database& db, const std::array<ViewDefinition, 5>& views) {
  for (const ViewDefinition& view : views) {
    sqlite::Statement statement(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'view' AND name = ?1 AND sql = ?2");
    statement.bind_text(1, view.name);
    statement.bind_text(2, view.create_sql);
    if (!statement.step("cannot read the schema") || statement.column_integer(0) != 1) return false;
  }
  sqlite::Statement t_rows(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = 'student_t'");
  if (!t_rows.step("cannot read the schema") || t_rows.column_integer(0) != 1) return false;
  sqlite::Statement filled(db, "SELECT count(*) FROM student_t");
  return filled.step("cannot read student_t") && filled.column_integer(0) == kStudentTMaxDf;
}

}  // namespace

void create_report_views(const sqlite::Database& db) {
  const auto views = view_definitions();
  if (views_are_current(db, views)) return;
  sqlite::ImmediateTransaction transaction(db);
  db.execute("CREATE TABLE IF NOT EXISTS student_t (df INTEGER PRIMARY KEY, t975 REAL NOT NULL) STRICT",
             "cannot create the student_t table");
  db.execute("DELETE FROM student_t", "cannot fill the student_t table");
  sqlite::Statement insert(db, "INSERT INTO student_t (df, t975) VALUES (?1, ?2)");
  for (int df = 1; df <= kStudentTMaxDf; ++df) {
    insert.bind_integer(1, df);
    insert.bind_real(2, student_t_975(static_cast<std::size_t>(df)));
    insert.step("cannot fill the student_t table");
    insert.reset();
  }
  for (const ViewDefinition& view : views) {
    db.execute(fmt::format("DROP VIEW IF EXISTS {}", view.name), "cannot replace a report view");
    db.execute(view.create_sql, fmt::format("cannot create the view {}", view.name));
  }
  transaction.commit();
}

}  // namespace agvsim
