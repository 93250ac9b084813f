// The report views (docs/sql.md, "Views"). Means, sample standard
// deviations (two passes: deviations from the group mean by a window, so a
// large mean does not swallow a small spread) and Student-t 95% CI
// half-widths are computed in SQL, so sqlite3 users get the numbers the
// `agvsim report` tables show.
#include "agvsim/io/report_views.hpp"

#include "agvsim/core/student_t.hpp"

#include "result_views.hpp"

#include <fmt/format.h>

#include <array>
#include <string>
#include <string_view>

namespace agvsim {

// eps-maddpg runs of different exploration rates are different configurations
// (the paper compares them), so the views name them "eps-maddpg eps=0.05".
// Runs that did not finish (a gridlock, a time limit) still count in the
// means, but unfinished_runs and gridlocked_runs say how many there were, so
// a table never mixes them in silently; runs.energy_ratio is NULL for a run
// that is not comparable with its bound, so avg() leaves such runs out.
std::string policy_comparison_sql(std::string_view runs_condition) {
  return fmt::format(R"sql(WITH selected AS (
  SELECT policy || coalesce(' eps=' || (SELECT value FROM run_params p WHERE p.run_id = runs.run_id
             AND p.key = 'epsilon' AND runs.policy = 'eps-maddpg'), '') AS policy,
         coalesce(scenario_key, 'label:' || scenario) AS scenario_id, scenario_key, scenario,
         dispatcher, seed, tasks_completed, total_energy_j, makespan_s, lead_mean_s,
         conflicts_vertex, conflicts_head_on, conflicts_following, deadlocks,
         CASE WHEN tasks_completed > 0 THEN total_energy_j / tasks_completed END AS energy_per_task_j,
         energy_ratio, gridlocks, gridlock_s, status = 'gridlock' AS gridlocked,
         status NOT IN ('completed', 'shift_end') AS unfinished
  FROM runs WHERE {}
), centred AS (
  SELECT *, total_energy_j - avg(total_energy_j) OVER g AS energy_dev_j,
         energy_per_task_j - avg(energy_per_task_j) OVER g AS energy_per_task_dev_j
  FROM selected WINDOW g AS (PARTITION BY policy, scenario_id, dispatcher)
), grouped AS (
  SELECT policy, scenario_id, min(scenario_key) AS scenario_key, min(scenario) AS scenario, dispatcher,
         count(*) AS runs, count(DISTINCT seed) AS seeds,
         avg(tasks_completed) AS tasks_completed_mean, avg(total_energy_j) AS energy_mean_j,
         CASE WHEN count(*) > 1 THEN sqrt(sum(energy_dev_j * energy_dev_j) / (count(*) - 1)) END AS energy_sd_j,
         count(energy_per_task_j) AS energy_per_task_runs, avg(energy_per_task_j) AS energy_per_task_mean_j,
         CASE WHEN count(energy_per_task_j) > 1
              THEN sqrt(sum(energy_per_task_dev_j * energy_per_task_dev_j) / (count(energy_per_task_j) - 1))
         END AS energy_per_task_sd_j,
         avg(makespan_s) AS makespan_mean_s, avg(lead_mean_s) AS lead_mean_s,
         avg(conflicts_vertex) AS conflicts_vertex_mean, avg(conflicts_head_on) AS conflicts_head_on_mean,
         avg(conflicts_following) AS conflicts_following_mean, avg(deadlocks) AS deadlocks_mean,
         avg(energy_ratio) AS energy_ratio_mean, sum(unfinished) AS unfinished_runs,
         sum(gridlocked) AS gridlocked_runs, avg(gridlocks) AS gridlocks_mean, avg(gridlock_s) AS gridlock_s_mean,
         count(DISTINCT round(total_energy_j, 6)) AS energy_outcomes
  FROM centred GROUP BY policy, scenario_id, dispatcher
)
SELECT g.policy, g.scenario, g.dispatcher, g.runs, g.seeds, g.tasks_completed_mean,
       g.energy_mean_j, g.energy_sd_j, te.t975 * g.energy_sd_j / sqrt(g.runs) AS energy_ci95_j,
       g.energy_per_task_runs, g.energy_per_task_mean_j, g.energy_per_task_sd_j,
       tt.t975 * g.energy_per_task_sd_j / sqrt(g.energy_per_task_runs) AS energy_per_task_ci95_j,
       g.makespan_mean_s, g.lead_mean_s, g.conflicts_vertex_mean, g.conflicts_head_on_mean,
       g.conflicts_following_mean, g.deadlocks_mean, g.energy_ratio_mean, g.unfinished_runs, g.gridlocked_runs,
       g.gridlocks_mean, g.gridlock_s_mean, g.scenario_key, g.energy_outcomes
FROM grouped g
LEFT JOIN student_t te ON te.df = min(g.runs - 1, {max_df})
LEFT JOIN student_t tt ON tt.df = min(g.energy_per_task_runs - 1, {max_df})
ORDER BY g.scenario, g.dispatcher, g.policy)sql",
                     runs_condition, fmt::arg("max_df", kStudentTMaxDf));
}

std::string paired_comparison_sql(std::string_view runs_condition) {
  // Several runs of one policy on one seed (e.g. simulate run twice) count as
  // one pair member, their mean, so a seed is never paired many to many.
  return fmt::format(R"sql(WITH per_seed AS (
  SELECT policy || coalesce(' eps=' || (SELECT value FROM run_params p WHERE p.run_id = runs.run_id
             AND p.key = 'epsilon' AND runs.policy = 'eps-maddpg'), '') AS policy,
         coalesce(scenario_key, 'label:' || scenario) AS scenario_id, min(scenario_key) AS scenario_key,
         min(scenario) AS scenario, dispatcher, seed, avg(total_energy_j) AS energy_j,
         avg(tasks_completed) AS tasks_completed, max(status NOT IN ('completed', 'shift_end')) AS unfinished
  FROM runs WHERE {} GROUP BY 1, scenario_id, dispatcher, seed
), pairs AS (
  SELECT a.scenario_id, a.scenario_key, a.scenario, a.dispatcher, a.policy AS policy_a, b.policy AS policy_b,
         a.energy_j - b.energy_j AS energy_diff_j, a.tasks_completed - b.tasks_completed AS tasks_diff,
         max(a.unfinished, b.unfinished) AS unfinished
  FROM per_seed a JOIN per_seed b
    ON b.scenario_id = a.scenario_id AND b.dispatcher IS a.dispatcher AND b.seed = a.seed AND b.policy <> a.policy
), centred AS (
  SELECT *, energy_diff_j - avg(energy_diff_j) OVER g AS energy_dev_j, tasks_diff - avg(tasks_diff) OVER g AS tasks_dev
  FROM pairs WINDOW g AS (PARTITION BY scenario_id, dispatcher, policy_a, policy_b)
), grouped AS (
  SELECT scenario_id, min(scenario_key) AS scenario_key, min(scenario) AS scenario, dispatcher, policy_a,
         policy_b, count(*) AS pairs,
         avg(energy_diff_j) AS energy_diff_mean_j,
         CASE WHEN count(*) > 1 THEN sqrt(sum(energy_dev_j * energy_dev_j) / (count(*) - 1)) END AS energy_diff_sd_j,
         avg(tasks_diff) AS tasks_diff_mean,
         CASE WHEN count(*) > 1 THEN sqrt(sum(tasks_dev * tasks_dev) / (count(*) - 1)) END AS tasks_diff_sd,
         sum(unfinished) AS unfinished_pairs, count(DISTINCT round(energy_diff_j, 6)) AS energy_diff_outcomes
  FROM centred GROUP BY scenario_id, dispatcher, policy_a, policy_b
)
SELECT g.scenario, g.dispatcher, g.policy_a, g.policy_b, g.pairs,
       g.energy_diff_mean_j, g.energy_diff_sd_j, t.t975 * g.energy_diff_sd_j / sqrt(g.pairs) AS energy_diff_ci95_j,
       g.tasks_diff_mean, g.tasks_diff_sd, t.t975 * g.tasks_diff_sd / sqrt(g.pairs) AS tasks_diff_ci95,
       g.unfinished_pairs, g.scenario_key, g.energy_diff_outcomes
FROM grouped g LEFT JOIN student_t t ON t.df = min(g.pairs - 1, {max_df})
ORDER BY g.scenario, g.dispatcher, g.policy_a, g.policy_b)sql",
                     runs_condition, fmt::arg("max_df", kStudentTMaxDf));
}

namespace {

constexpr std::string_view kTaskResults = R"sql(SELECT t.run_id, r.policy, r.scenario, r.dispatcher, r.seed,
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
