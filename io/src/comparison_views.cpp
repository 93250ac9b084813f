// The SQL of the views policy_comparison and paired_comparison
// (report_views.hpp, docs/sql.md "Report views"). Means, sample standard
// deviations (two passes: deviations from the group mean by a window, so a
// large mean does not swallow a small spread) and Student-t 95% CI
// half-widths are computed in SQL, so sqlite3 users get the numbers the
// `agvsim report` tables show.
#include "agvsim/io/report_views.hpp"

#include <fmt/format.h>

#include <string>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

// A per-run (or per-pair) column of a view's CTE rows whose mean, sd, 95% CI
// and distinct outcomes the view reports. NULL values are left out of all
// four, and the count says over how many rows they are.
struct SpreadColumn {
  std::string_view column;  // name in the CTE rows, e.g. "lead_p50"
  std::string_view unit;    // suffix of the output names: "", "_s", "_j"
};

// The shift KPIs of policy_comparison, per run of a shift (runs.shift_s set).
const std::vector<SpreadColumn>& shift_columns() {
  static const std::vector<SpreadColumn> columns{{"orders_per_hour", ""}, {"lead_p50", "_s"},
                                                 {"lead_p95", "_s"},      {"energy_per_order", "_j"},
                                                 {"utilisation", ""},     {"blocked_share", ""}};
  return columns;
}

// The paired differences paired_comparison adds for shifts.
const std::vector<SpreadColumn>& paired_shift_columns() {
  static const std::vector<SpreadColumn> columns{{"energy_per_order_diff", "_j"}, {"orders_per_hour_diff", ""}};
  return columns;
}

// "<c> - avg(<c>) OVER g AS <c>_dev, ..." for the window pass.
std::string deviations(const std::vector<SpreadColumn>& columns) {
  std::string sql;
  for (const SpreadColumn& s : columns) sql += fmt::format(",\n         {0} - avg({0}) OVER g AS {0}_dev", s.column);
  return sql;
}

// The group's count, mean, sd and distinct outcomes (to 10^-6, as
// energy_outcomes: one outcome over several runs means the seeds changed
// nothing, and an interval would pretend otherwise).
std::string aggregates(const std::vector<SpreadColumn>& columns) {
  std::string sql;
  for (const SpreadColumn& s : columns) {
    sql += fmt::format(",\n         count({0}) AS {0}_n, avg({0}) AS {0}_mean,"
                       " CASE WHEN count({0}) > 1 THEN sqrt(sum({0}_dev * {0}_dev) / (count({0}) - 1)) END AS {0}_sd,"
                       " count(DISTINCT round({0}, 6)) AS {0}_outcomes",
                       s.column);
  }
  return sql;
}

// The output columns <c>_<count_name>, <c>_mean<unit>, <c>_sd<unit>,
// <c>_ci95<unit>, <c>_outcomes; the t quantile of each column's own n.
std::string outputs(const std::vector<SpreadColumn>& columns, std::string_view count_name) {
  std::string sql;
  for (const SpreadColumn& s : columns) {
    sql += fmt::format(
        ",\n       g.{0}_n AS {0}_{2}, g.{0}_mean AS {0}_mean{1}, g.{0}_sd AS {0}_sd{1},"
        " (SELECT t.t975 FROM student_t t WHERE t.df = min(g.{0}_n - 1, {3})) * g.{0}_sd / sqrt(g.{0}_n)"
        " AS {0}_ci95{1}, g.{0}_outcomes AS {0}_outcomes",
        s.column, s.unit, count_name, kStudentTMaxDf);
  }
  return sql;
}

// The selected runs with their batch's status. A scalar subquery rather
// than a join, so that `runs_condition` (unqualified runs columns) never
// meets a batches column of the same name (status, batch_id).
std::string chosen_runs(std::string_view runs_condition) {
  return fmt::format(R"sql(chosen AS (
  SELECT runs.*, (SELECT b.status FROM batches b WHERE b.batch_id = runs.batch_id) AS batch_status
  FROM runs WHERE {}
))sql",
                     runs_condition);
}

// eps-maddpg runs of different exploration rates are different configurations
// (the paper compares them), so the views name them "eps-maddpg eps=0.05";
// likewise a planner run under options other than its defaults (run_params
// policy_options, runner/planner_options.hpp): "eco(time_weight=100)".
constexpr std::string_view kPolicyName =
    "policy || coalesce(' eps=' || (SELECT value FROM run_params p WHERE p.run_id = chosen.run_id "
    "AND p.key = 'epsilon' AND chosen.policy = 'eps-maddpg'), '') "
    "|| coalesce('(' || (SELECT value FROM run_params p WHERE p.run_id = chosen.run_id "
    "AND p.key = 'policy_options') || ')', '')";

// The scenario a run is compared in: its fingerprint (its label before
// schema 6) and, when its batch did not complete (interrupted, failed, still
// running), the batch, so that such runs are never pooled with others. The
// ELSE '' matters: text || NULL is NULL, which would pool every run.
constexpr std::string_view kScenarioId =
    "coalesce(scenario_key, 'label:' || scenario) "
    "|| CASE WHEN batch_status <> 'completed' THEN ' batch:' || batch_id ELSE '' END";
constexpr std::string_view kApartBatchId = "CASE WHEN batch_status <> 'completed' THEN batch_id END";
constexpr std::string_view kApartBatchStatus = "CASE WHEN batch_status <> 'completed' THEN batch_status END";

// A shift KPI of a run: NULL for a run without a shift (undefined there, not 0).
std::string shift_only(std::string_view expression) {
  return fmt::format("CASE WHEN shift_s IS NOT NULL THEN {} END", expression);
}

// Share of the fleet's time (agv_states: every AGV's states add up to end_s)
// spent in `states`; NULL when no time was recorded.
std::string state_share(std::string_view states) {
  return shift_only(fmt::format("(SELECT total(CASE WHEN s.state IN ({}) THEN s.seconds END) / "
                                "nullif(sum(s.seconds), 0) FROM agv_states s WHERE s.run_id = chosen.run_id)",
                                states));
}

}  // namespace

// A run's energy over the tight bound (runs.energy_lower_bound_tight_j) when
// it finished every task (as compare_with_lower_bound decides it) and is not
// below the bound; NULL otherwise: a run cut short has no tight bound of the
// work it did, and runs before version 8 have none at all.
constexpr std::string_view kTightRatio =
    "CASE WHEN status = 'completed' AND tasks_completed >= tasks AND orders_refused = 0 "
    "AND energy_lower_bound_tight_j > 0 AND total_energy_j >= energy_lower_bound_tight_j "
    "THEN total_energy_j / energy_lower_bound_tight_j END";

// Runs that did not finish (a gridlock, a time limit) still count in the
// means, but unfinished_runs and gridlocked_runs say how many there were, so
// a table never mixes them in silently; runs.energy_ratio is NULL for a run
// that is not comparable with its bound, so avg() leaves such runs out.
std::string policy_comparison_sql(std::string_view runs_condition) {
  const std::vector<SpreadColumn>& shift = shift_columns();
  return fmt::format(
      R"sql(WITH {chosen}, selected AS (
  SELECT {policy} AS policy, {scenario_id} AS scenario_id, scenario_key, scenario,
         dispatcher, seed, tasks_completed, total_energy_j, makespan_s, lead_mean_s,
         conflicts_vertex, conflicts_head_on, conflicts_following, deadlocks,
         CASE WHEN tasks_completed > 0 THEN total_energy_j / tasks_completed END AS energy_per_task_j,
         energy_ratio, {tight_ratio} AS energy_ratio_tight,
         gridlocks, gridlock_s, status = 'gridlock' AS gridlocked,
         status NOT IN ('completed', 'shift_end') AS unfinished,
         {orders_per_hour} AS orders_per_hour, {lead_p50} AS lead_p50, {lead_p95} AS lead_p95,
         {energy_per_order} AS energy_per_order,
         {utilisation} AS utilisation,
         {blocked_share} AS blocked_share,
         {batch_id} AS batch_id, {batch_status} AS batch_status
  FROM chosen
), centred AS (
  SELECT *, total_energy_j - avg(total_energy_j) OVER g AS energy_dev_j,
         energy_per_task_j - avg(energy_per_task_j) OVER g AS energy_per_task_dev_j{deviations}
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
         avg(energy_ratio) AS energy_ratio_mean, avg(energy_ratio_tight) AS energy_ratio_tight_mean,
         count(energy_ratio_tight) AS energy_ratio_tight_runs, sum(unfinished) AS unfinished_runs,
         sum(gridlocked) AS gridlocked_runs, avg(gridlocks) AS gridlocks_mean, avg(gridlock_s) AS gridlock_s_mean,
         count(DISTINCT round(total_energy_j, 6)) AS energy_outcomes{aggregates},
         min(batch_id) AS batch_id, min(batch_status) AS batch_status
  FROM centred GROUP BY policy, scenario_id, dispatcher
)
SELECT g.policy, g.scenario, g.dispatcher, g.runs, g.seeds, g.tasks_completed_mean,
       g.energy_mean_j, g.energy_sd_j, te.t975 * g.energy_sd_j / sqrt(g.runs) AS energy_ci95_j,
       g.energy_per_task_runs, g.energy_per_task_mean_j, g.energy_per_task_sd_j,
       tt.t975 * g.energy_per_task_sd_j / sqrt(g.energy_per_task_runs) AS energy_per_task_ci95_j,
       g.makespan_mean_s, g.lead_mean_s, g.conflicts_vertex_mean, g.conflicts_head_on_mean,
       g.conflicts_following_mean, g.deadlocks_mean, g.energy_ratio_mean, g.unfinished_runs, g.gridlocked_runs,
       g.gridlocks_mean, g.gridlock_s_mean, g.scenario_key, g.energy_outcomes{outputs},
       g.batch_id, g.batch_status, g.energy_ratio_tight_mean, g.energy_ratio_tight_runs
FROM grouped g
LEFT JOIN student_t te ON te.df = min(g.runs - 1, {max_df})
LEFT JOIN student_t tt ON tt.df = min(g.energy_per_task_runs - 1, {max_df})
ORDER BY g.scenario, g.batch_id IS NOT NULL, g.batch_id, g.dispatcher, g.policy)sql",
      fmt::arg("chosen", chosen_runs(runs_condition)), fmt::arg("policy", kPolicyName),
      fmt::arg("scenario_id", kScenarioId), fmt::arg("orders_per_hour", shift_only("orders_per_hour")),
      fmt::arg("lead_p50", shift_only("lead_p50_s")), fmt::arg("lead_p95", shift_only("lead_p95_s")),
      fmt::arg("energy_per_order", shift_only("energy_per_order_j")),
      fmt::arg("utilisation", state_share("'moving', 'loaded', 'servicing'")),
      fmt::arg("blocked_share", state_share("'blocked'")), fmt::arg("batch_id", kApartBatchId),
      fmt::arg("batch_status", kApartBatchStatus), fmt::arg("deviations", deviations(shift)),
      fmt::arg("aggregates", aggregates(shift)), fmt::arg("outputs", outputs(shift, "runs")),
      fmt::arg("tight_ratio", kTightRatio), fmt::arg("max_df", kStudentTMaxDf));
}

std::string paired_comparison_sql(std::string_view runs_condition) {
  // Several runs of one policy on one seed (e.g. simulate run twice) count as
  // one pair member, their mean, so a seed is never paired many to many.
  const std::vector<SpreadColumn>& shift = paired_shift_columns();
  return fmt::format(
      R"sql(WITH {chosen}, per_seed AS (
  SELECT {policy} AS policy, {scenario_id} AS scenario_id, min(scenario_key) AS scenario_key,
         min(scenario) AS scenario, dispatcher, seed, avg(total_energy_j) AS energy_j,
         avg(tasks_completed) AS tasks_completed, max(status NOT IN ('completed', 'shift_end')) AS unfinished,
         avg({energy_per_order}) AS energy_per_order_j, avg({orders_per_hour}) AS orders_per_hour,
         min({batch_id}) AS batch_id, min({batch_status}) AS batch_status
  FROM chosen GROUP BY 1, scenario_id, dispatcher, seed
), pairs AS (
  SELECT a.scenario_id, a.scenario_key, a.scenario, a.dispatcher, a.policy AS policy_a, b.policy AS policy_b,
         a.energy_j - b.energy_j AS energy_diff_j, a.tasks_completed - b.tasks_completed AS tasks_diff,
         max(a.unfinished, b.unfinished) AS unfinished,
         a.energy_per_order_j - b.energy_per_order_j AS energy_per_order_diff,
         a.orders_per_hour - b.orders_per_hour AS orders_per_hour_diff, a.batch_id, a.batch_status
  FROM per_seed a JOIN per_seed b
    ON b.scenario_id = a.scenario_id AND b.dispatcher IS a.dispatcher AND b.seed = a.seed AND b.policy <> a.policy
), centred AS (
  SELECT *, energy_diff_j - avg(energy_diff_j) OVER g AS energy_dev_j,
         tasks_diff - avg(tasks_diff) OVER g AS tasks_dev{deviations}
  FROM pairs WINDOW g AS (PARTITION BY scenario_id, dispatcher, policy_a, policy_b)
), grouped AS (
  SELECT scenario_id, min(scenario_key) AS scenario_key, min(scenario) AS scenario, dispatcher, policy_a,
         policy_b, count(*) AS pairs,
         avg(energy_diff_j) AS energy_diff_mean_j,
         CASE WHEN count(*) > 1 THEN sqrt(sum(energy_dev_j * energy_dev_j) / (count(*) - 1)) END AS energy_diff_sd_j,
         avg(tasks_diff) AS tasks_diff_mean,
         CASE WHEN count(*) > 1 THEN sqrt(sum(tasks_dev * tasks_dev) / (count(*) - 1)) END AS tasks_diff_sd,
         sum(unfinished) AS unfinished_pairs, count(DISTINCT round(energy_diff_j, 6)) AS energy_diff_outcomes{aggregates},
         min(batch_id) AS batch_id, min(batch_status) AS batch_status
  FROM centred GROUP BY scenario_id, dispatcher, policy_a, policy_b
)
SELECT g.scenario, g.dispatcher, g.policy_a, g.policy_b, g.pairs,
       g.energy_diff_mean_j, g.energy_diff_sd_j, t.t975 * g.energy_diff_sd_j / sqrt(g.pairs) AS energy_diff_ci95_j,
       g.tasks_diff_mean, g.tasks_diff_sd, t.t975 * g.tasks_diff_sd / sqrt(g.pairs) AS tasks_diff_ci95,
       g.unfinished_pairs, g.scenario_key, g.energy_diff_outcomes{outputs},
       g.batch_id, g.batch_status
FROM grouped g LEFT JOIN student_t t ON t.df = min(g.pairs - 1, {max_df})
ORDER BY g.scenario, g.batch_id IS NOT NULL, g.batch_id, g.dispatcher, g.policy_a, g.policy_b)sql",
      fmt::arg("chosen", chosen_runs(runs_condition)), fmt::arg("policy", kPolicyName),
      fmt::arg("scenario_id", kScenarioId), fmt::arg("energy_per_order", shift_only("energy_per_order_j")),
      fmt::arg("orders_per_hour", shift_only("orders_per_hour")), fmt::arg("batch_id", kApartBatchId),
      fmt::arg("batch_status", kApartBatchStatus), fmt::arg("deviations", deviations(shift)),
      fmt::arg("aggregates", aggregates(shift)), fmt::arg("outputs", outputs(shift, "pairs")),
      fmt::arg("max_df", kStudentTMaxDf));
}

}  // namespace agvsim
