// The report's tables (comparison_report.hpp). Filters reach SQL only as
// bound parameters: the query text gets one `?` per value, never the value.
#include "agvsim/reports/comparison_report.hpp"

#include "agvsim/io/report_views.hpp"

#include <fmt/format.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;

// An SQL condition and the values of its placeholders, in order.
struct SqlCondition {
  std::string text = "1";
  std::vector<std::string> params;

  void add(const std::string& condition, const std::vector<std::string>& values) {
    text += " AND " + condition;
    params.insert(params.end(), values.begin(), values.end());
  }
};

// "(?, ?, ?)" for n values.
std::string placeholders(std::size_t n) {
  std::string text = "(";
  for (std::size_t i = 0; i < n; ++i) text += i == 0 ? "?" : ", ?";
  return text + ")";
}

std::vector<std::string> run_ids(const ReportFilter& filter) {
  std::vector<std::string> ids;
  for (const std::int64_t id : filter.runs) ids.push_back(fmt::format("{}", id));
  return ids;
}

// The selected runs, as a condition on `runs` columns qualified by `prefix`.
SqlCondition run_condition(const ReportFilter& filter, std::string_view prefix) {
  SqlCondition c;
  if (!filter.policies.empty()) {
    c.add(fmt::format("{}policy IN {}", prefix, placeholders(filter.policies.size())), filter.policies);
  }
  if (!filter.runs.empty()) {
    c.add(fmt::format("{}run_id IN {}", prefix, placeholders(filter.runs.size())), run_ids(filter));
  }
  if (!filter.scenarios.empty()) {
    std::vector<std::string> values;
    for (int k = 0; k < 3; ++k) values.insert(values.end(), filter.scenarios.begin(), filter.scenarios.end());
    c.add(scenario_condition(filter.scenarios.size(), std::string(prefix)), values);
  }
  return c;
}

// `value` (SQL text of a number) times `scale` with `decimals` decimals; "" stays "".
std::string fixed(const std::string& value, int decimals, double scale = 1.0) {
  if (value.empty()) return {};
  double number = 0.0;
  try {
    number = std::stod(value);
  } catch (const std::logic_error&) {
    return value;  // not a number: shown as the store has it
  }
  return fmt::format("{:.{}f}", number * scale, decimals);
}

constexpr double kPerKilo = 1e-3;

// A scenario as the reports name it: its name and the first digits of its
// fingerprint, so two scenarios of one name read apart (runs of stores
// before schema version 6 have no fingerprint: the name alone).
// An interval over runs that all came out the same says nothing about the
// seeds (a deterministic policy on fixed tasks): the cell says so instead.
std::string interval(const std::string& half_width, const std::string& outcomes, const std::string& runs,
                     int decimals, double scale) {
  if (outcomes == "1" && runs != "1") return "1 outcome";
  return fixed(half_width, decimals, scale);
}

std::string scenario_label(const std::string& name, const std::string& key) {
  constexpr std::size_t kShownDigits = 8;
  return key.empty() ? name : fmt::format("{} [{}]", name, key.substr(0, kShownDigits));
}

}  // namespace

std::string scenario_condition(std::size_t count, const std::string& prefix) {
  const std::string list = placeholders(count);
  return fmt::format("({0}scenario IN {1} OR substr({0}scenario_key, 1, 8) IN {1} OR {0}scenario_key IN {1})", prefix,
                     list);
}

Table policy_comparison_table(const ResultStore& store, const ReportFilter& filter) {
  const SqlCondition c = run_condition(filter, "");
  Table table{"Policies compared (mean, sample sd, 95% CI half-width over runs)",
              {"policy", "scenario", "dispatcher", "runs", "seeds", "tasks", "energy_kj", "energy_sd_kj",
               "energy_ci95_kj", "kj_per_task", "kj_per_task_sd", "kj_per_task_ci95", "makespan_s", "lead_s",
               "vertex", "head_on", "following", "deadlocks", "energy_per_lb", "unfinished", "gridlocked",
               "gridlocks", "blocked_s", "energy_outcomes"},
              {}};
  for (const auto& r : store.query(policy_comparison_sql(c.text), c.params)) {
    // Columns as policy_comparison_sql() selects them. The means take in
    // runs cut short (a gridlock, a time limit): the last four columns say
    // how many, so they are never averaged in unseen. energy_per_lb is over
    // the comparable runs only (docs/sql.md).
    // energy_outcomes (r[25]): distinct energies among the runs; with one,
    // the intervals read "1 outcome" (the per-task one too: same runs).
    table.rows.push_back({r[0], scenario_label(r[1], r[24]), r[2], r[3], r[4], fixed(r[5], 1), fixed(r[6], 2, kPerKilo),
                          fixed(r[7], 2, kPerKilo), interval(r[8], r[25], r[3], 2, kPerKilo),
                          fixed(r[10], 3, kPerKilo), fixed(r[11], 3, kPerKilo),
                          interval(r[12], r[25], r[9], 3, kPerKilo), fixed(r[13], 1), fixed(r[14], 1),
                          fixed(r[15], 1), fixed(r[16], 1), fixed(r[17], 1), fixed(r[18], 1), fixed(r[19], 3),
                          r[20], r[21], fixed(r[22], 1), fixed(r[23], 1), r[25]});
  }
  return table;
}

Table paired_comparison_table(const ResultStore& store, const ReportFilter& filter) {
  const SqlCondition c = run_condition(filter, "");
  Table table{"Paired differences a - b on equal seeds (mean, sd, 95% CI half-width)",
              {"scenario", "dispatcher", "policy_a", "policy_b", "pairs", "energy_diff_kj", "energy_diff_sd_kj",
               "energy_diff_ci95_kj", "tasks_diff", "tasks_diff_sd", "tasks_diff_ci95", "unfinished_pairs",
               "energy_diff_outcomes"},
              {}};
  const std::string sql = fmt::format("SELECT * FROM ({}) WHERE policy_a < policy_b", paired_comparison_sql(c.text));
  for (const auto& r : store.query(sql, c.params)) {
    table.rows.push_back({scenario_label(r[0], r[12]), r[1], r[2], r[3], r[4], fixed(r[5], 2, kPerKilo),
                          fixed(r[6], 2, kPerKilo), interval(r[7], r[13], r[4], 2, kPerKilo), fixed(r[8], 2),
                          fixed(r[9], 2), fixed(r[10], 2), r[11], r[13]});
  }
  return table;
}

Table shift_kpis_table(const ResultStore& store, const ReportFilter& filter) {
  const SqlCondition c = run_condition(filter, "r.");
  Table table{"Shift KPIs per run",
              {"run", "policy", "dispatcher", "orders", "completed", "refused", "late", "orders_per_hour",
               "lead_p50_s", "lead_p95_s", "lead_max_s", "kj_per_order", "kj_per_hour"},
              {}};
  const std::string sql = fmt::format(
      "SELECT k.run_id, k.policy, k.dispatcher, k.orders, k.completed, k.refused, r.late_orders, "
      "k.orders_per_hour, k.lead_p50_s, k.lead_p95_s, k.lead_max_s, k.energy_per_order_j, k.energy_per_hour_j "
      "FROM shift_kpis k JOIN runs r ON r.run_id = k.run_id WHERE r.shift_s IS NOT NULL AND {} ORDER BY k.run_id",
      c.text);
  for (const auto& r : store.query(sql, c.params)) {
    table.rows.push_back({r[0], r[1], r[2], r[3], r[4], r[5], r[6], fixed(r[7], 1), fixed(r[8], 1), fixed(r[9], 1),
                          fixed(r[10], 1), fixed(r[11], 3, kPerKilo), fixed(r[12], 1, kPerKilo)});
  }
  return table;
}

Table training_summary_table(const ResultStore& store, const ReportFilter& filter) {
  SqlCondition c;
  if (!filter.policies.empty()) {
    c.add(fmt::format("policy IN {}", placeholders(filter.policies.size())), filter.policies);
  }
  if (!filter.runs.empty()) {
    c.add(fmt::format("training_run IN (SELECT CAST(value AS INTEGER) FROM run_params "
                      "WHERE key = 'training_run' AND run_id IN {})",
                      placeholders(filter.runs.size())),
          run_ids(filter));
  }
  Table table{"Training runs (reward: mean of the first and of the last 10 episodes)",
              {"training_run", "policy", "seed", "epsilon", "episodes", "reward_first10", "reward_last10",
               "last_energy_kj", "last_tasks", "status"},
              {}};
  const std::string sql = fmt::format(
      "WITH curves AS (SELECT * FROM training_curves WHERE {}), "
      "bounds AS (SELECT training_run, min(episode) AS first, max(episode) AS last, count(*) AS episodes "
      "FROM curves GROUP BY training_run) "
      "SELECT c.training_run, c.policy, c.seed, c.epsilon, b.episodes, "
      "(SELECT avg(f.reward) FROM curves f WHERE f.training_run = c.training_run AND f.episode < b.first + 10), "
      "c.reward_avg10, c.energy_j, c.tasks_completed, tr.status "
      "FROM curves c JOIN bounds b ON b.training_run = c.training_run AND c.episode = b.last "
      "JOIN training_runs tr ON tr.id = c.training_run ORDER BY c.training_run",
      c.text);
  for (const auto& r : store.query(sql, c.params)) {
    table.rows.push_back({r[0], r[1], r[2], r[3], r[4], fixed(r[5], 2), fixed(r[6], 2), fixed(r[7], 2, kPerKilo),
                          r[8], r[9]});
  }
  return table;
}

}  // namespace agvsim
