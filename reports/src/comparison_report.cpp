// The report's tables (comparison_report.hpp). Filters reach SQL only as
// bound parameters: the query text gets one `?` per value, never the value.
// The views' columns are read by their names (docs/sql.md), so a column
// added to a view moves no cell of a table.
#include "agvsim/reports/comparison_report.hpp"

#include "agvsim/io/process_owner.hpp"
#include "agvsim/io/report_views.hpp"

#include "query_cells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

// `value` times `scale` with `decimals` decimals; NULL is an empty cell.
std::string fixed(const Cell& value, int decimals, double scale = 1.0) {
  if (!value) return {};
  return fmt::format("{:.{}f}", cell_number(value) * scale, decimals);
}

constexpr double kPerKilo = 1e-3;

// An interval over runs that all came out the same says nothing about the
// seeds (a deterministic policy on fixed tasks): the cell says so instead.
std::string interval(const Cell& half_width, const Cell& outcomes, const Cell& runs, int decimals, double scale) {
  if (cell_integer(outcomes) == 1 && cell_integer(runs) != 1) return "1 outcome";
  return fixed(half_width, decimals, scale);
}

// A spread the view reports as <stem>_<count>, <stem>_mean<unit>,
// <stem>_sd<unit>, <stem>_ci95<unit>, <stem>_outcomes (docs/sql.md), and how
// the table shows it: header stem and unit, decimals, scale.
struct ShownSpread {
  std::string_view view_stem;
  std::string_view view_unit;
  std::string_view name;
  std::string_view unit;
  int decimals;
  double scale;
};

constexpr double kPercent = 100.0;

constexpr std::array<ShownSpread, 6> kShownShiftKpis{{{"orders_per_hour", "", "orders_per_hour", "", 1, 1.0},
                                                      {"lead_p50", "_s", "lead_p50", "_s", 1, 1.0},
                                                      {"lead_p95", "_s", "lead_p95", "_s", 1, 1.0},
                                                      {"energy_per_order", "_j", "kj_per_order", "", 3, kPerKilo},
                                                      {"utilisation", "", "utilisation", "_pct", 1, kPercent},
                                                      {"blocked_share", "", "blocked", "_pct", 1, kPercent}}};
constexpr std::array<ShownSpread, 2> kShownPairedDiffs{
    {{"energy_per_order_diff", "_j", "kj_per_order_diff", "", 3, kPerKilo},
     {"orders_per_hour_diff", "", "orders_per_hour_diff", "", 2, 1.0}}};

// Headers "<name><unit>", "<name>_sd<unit>", "<name>_ci95<unit>".
template <std::size_t N>
void add_spread_headers(Table& table, const std::array<ShownSpread, N>& shown) {
  for (const ShownSpread& s : shown) {
    for (const std::string_view part : {"", "_sd", "_ci95"}) {
      table.header.push_back(fmt::format("{}{}{}", s.name, part, s.unit));
    }
  }
}

// Mean, sd and interval cells of the spreads; `count` names the view's n
// ("runs" in policy_comparison, "pairs" in paired_comparison).
template <std::size_t N>
void add_spread_cells(std::vector<std::string>& row, const NamedRow& r, std::string_view count,
                      const std::array<ShownSpread, N>& shown) {
  for (const ShownSpread& s : shown) {
    const auto column = [&](std::string_view part, std::string_view unit) -> const Cell& {
      return r[fmt::format("{}_{}{}", s.view_stem, part, unit)];
    };
    row.push_back(fixed(column("mean", s.view_unit), s.decimals, s.scale));
    row.push_back(fixed(column("sd", s.view_unit), s.decimals, s.scale));
    row.push_back(interval(column("ci95", s.view_unit), column("outcomes", ""), column(count, ""), s.decimals,
                           s.scale));
  }
}

// Whether any row is of a shift scenario: a shift KPI over at least one run.
bool any_shift(const std::vector<NamedRow>& rows, std::string_view shift_count_column) {
  return std::any_of(rows.begin(), rows.end(),
                     [&](const NamedRow& r) { return cell_integer(r[shift_count_column]) > 0; });
}

// Energy over the tight bound (mean over the finished runs that have one);
// a group without any (runs stored before schema version 8, or none
// finished) shows its ratio over the present bound, labelled so.
std::string tight_ratio(const NamedRow& r) {
  if (cell_integer(r["energy_ratio_tight_runs"]) > 0) return fixed(r["energy_ratio_tight_mean"], 3);
  const std::string present = fixed(r["energy_ratio_mean"], 3);
  return present.empty() ? present : present + " (present lb)";
}

// A training run's status; a `running` one whose process is gone (killed:
// nobody left to set its status) says so.
std::string training_status(const NamedRow& r) {
  ProcessOwner owner;
  if (r["pid"]) owner.pid = cell_integer(r["pid"]);
  if (r["host"]) owner.host = cell_text(r["host"]);
  return shown_status(cell_text(r["status"]), owner);
}

// The group's label: name, key and, for a batch that did not complete, the batch.
std::string group_label(const ResultStore& store, const NamedRow& r) {
  const std::string batch_id = cell_text(r["batch_id"]);
  return scenario_label(cell_text(r["scenario"]), cell_text(r["scenario_key"]), batch_id,
                        shown_batch_status(store, batch_id, cell_text(r["batch_status"])));
}

}  // namespace

// A `running` batch whose process is gone (killed) is labelled so, by the
// same check as a training run (io/process_owner.hpp).
std::string shown_batch_status(const ResultStore& store, const std::string& batch_id, const std::string& status) {
  if (status != "running" || batch_id.empty()) return status;
  const auto owner = store.query("SELECT pid, host FROM batches WHERE batch_id = ?1", {batch_id});
  if (owner.size() != 1 || owner[0][0].empty() || owner[0][1].empty()) return status;
  return shown_status(status, {std::stoll(owner[0][0]), owner[0][1]});
}

std::string scenario_label(const std::string& name, const std::string& key, const std::string& batch_id,
                           const std::string& batch_status) {
  constexpr std::size_t kShownDigits = 8;
  std::string label = key.empty() ? name : fmt::format("{} [{}]", name, key.substr(0, kShownDigits));
  if (!batch_id.empty()) label += fmt::format(" ({} batch {})", batch_status, batch_id);
  return label;
}

Table policy_comparison_table(const ResultStore& store, const ReportFilter& filter) {
  const SqlFilter c = run_filter(filter, "");
  Table table{"Policies compared (mean, sample sd, 95% CI half-width over runs)",
              {"policy", "scenario", "dispatcher", "runs", "seeds", "tasks", "energy_kj", "energy_sd_kj",
               "energy_ci95_kj", "kj_per_task", "kj_per_task_sd", "kj_per_task_ci95", "makespan_s", "lead_s",
               "vertex", "head_on", "following", "deadlocks", "energy_per_lb", "energy_per_tight_lb", "unfinished",
               "gridlocked", "gridlocks", "gridlock_s", "energy_outcomes"},
              {}};
  const QueryResult result = store.query_table(policy_comparison_sql(c.sql), c.params);
  const std::vector<NamedRow> rows = named_rows(result);
  // Shift KPIs only when a shift scenario is shown: a table of single waves
  // stays as it was, and a mixed one leaves them empty (NULL) for the waves.
  const bool with_shifts = any_shift(rows, "orders_per_hour_runs");
  if (with_shifts) add_spread_headers(table, kShownShiftKpis);
  for (const NamedRow& r : rows) {
    // The means take in runs cut short (a gridlock, a time limit):
    // unfinished, gridlocked, gridlocks and gridlock_s say how many, so they
    // are never averaged in unseen. energy_per_lb is over the comparable
    // runs only (docs/sql.md). energy_outcomes: distinct energies among the
    // runs; with one, the intervals read "1 outcome" (the per-task one too:
    // same runs).
    const Cell& outcomes = r["energy_outcomes"];
    std::vector<std::string> row{cell_text(r["policy"]),
                                 group_label(store, r),
                                 cell_text(r["dispatcher"]),
                                 cell_text(r["runs"]),
                                 cell_text(r["seeds"]),
                                 fixed(r["tasks_completed_mean"], 1),
                                 fixed(r["energy_mean_j"], 2, kPerKilo),
                                 fixed(r["energy_sd_j"], 2, kPerKilo),
                                 interval(r["energy_ci95_j"], outcomes, r["runs"], 2, kPerKilo),
                                 fixed(r["energy_per_task_mean_j"], 3, kPerKilo),
                                 fixed(r["energy_per_task_sd_j"], 3, kPerKilo),
                                 interval(r["energy_per_task_ci95_j"], outcomes, r["energy_per_task_runs"], 3,
                                          kPerKilo),
                                 fixed(r["makespan_mean_s"], 1),
                                 fixed(r["lead_mean_s"], 1),
                                 fixed(r["conflicts_vertex_mean"], 1),
                                 fixed(r["conflicts_head_on_mean"], 1),
                                 fixed(r["conflicts_following_mean"], 1),
                                 fixed(r["deadlocks_mean"], 1),
                                 fixed(r["energy_ratio_mean"], 3),
                                 tight_ratio(r),
                                 cell_text(r["unfinished_runs"]),
                                 cell_text(r["gridlocked_runs"]),
                                 fixed(r["gridlocks_mean"], 1),
                                 fixed(r["gridlock_s_mean"], 1),
                                 cell_text(outcomes)};
    if (with_shifts) add_spread_cells(row, r, "runs", kShownShiftKpis);
    table.rows.push_back(std::move(row));
  }
  return table;
}

Table paired_comparison_table(const ResultStore& store, const ReportFilter& filter) {
  const SqlFilter c = run_filter(filter, "");
  Table table{"Paired differences a - b on equal seeds (mean, sd, 95% CI half-width)",
              {"scenario", "dispatcher", "policy_a", "policy_b", "pairs", "energy_diff_kj", "energy_diff_sd_kj",
               "energy_diff_ci95_kj", "tasks_diff", "tasks_diff_sd", "tasks_diff_ci95", "unfinished_pairs",
               "energy_diff_outcomes"},
              {}};
  const std::string sql = fmt::format("SELECT * FROM ({}) WHERE policy_a < policy_b", paired_comparison_sql(c.sql));
  const QueryResult result = store.query_table(sql, c.params);
  const std::vector<NamedRow> rows = named_rows(result);
  // orders_per_hour_diff_pairs: every pair of shift runs has one (energy
  // per order needs a completed order on both sides).
  const bool with_shifts = any_shift(rows, "orders_per_hour_diff_pairs");
  if (with_shifts) add_spread_headers(table, kShownPairedDiffs);
  for (const NamedRow& r : rows) {
    const Cell& outcomes = r["energy_diff_outcomes"];
    std::vector<std::string> row{group_label(store, r),
                                 cell_text(r["dispatcher"]),
                                 cell_text(r["policy_a"]),
                                 cell_text(r["policy_b"]),
                                 cell_text(r["pairs"]),
                                 fixed(r["energy_diff_mean_j"], 2, kPerKilo),
                                 fixed(r["energy_diff_sd_j"], 2, kPerKilo),
                                 interval(r["energy_diff_ci95_j"], outcomes, r["pairs"], 2, kPerKilo),
                                 fixed(r["tasks_diff_mean"], 2),
                                 fixed(r["tasks_diff_sd"], 2),
                                 fixed(r["tasks_diff_ci95"], 2),
                                 cell_text(r["unfinished_pairs"]),
                                 cell_text(outcomes)};
    if (with_shifts) add_spread_cells(row, r, "pairs", kShownPairedDiffs);
    table.rows.push_back(std::move(row));
  }
  return table;
}

Table shift_kpis_table(const ResultStore& store, const ReportFilter& filter) {
  const SqlFilter c = run_filter(filter, "r.");
  Table table{"Shift KPIs per run",
              {"run", "policy", "dispatcher", "orders", "completed", "refused", "late", "orders_per_hour",
               "lead_p50_s", "lead_p95_s", "lead_max_s", "kj_per_order", "kj_per_hour"},
              {}};
  const std::string sql = fmt::format(
      "SELECT k.run_id, k.policy, k.dispatcher, k.orders, k.completed, k.refused, r.late_orders, "
      "k.orders_per_hour, k.lead_p50_s, k.lead_p95_s, k.lead_max_s, k.energy_per_order_j, k.energy_per_hour_j "
      "FROM shift_kpis k JOIN runs r ON r.run_id = k.run_id WHERE r.shift_s IS NOT NULL AND {} ORDER BY k.run_id",
      c.sql);
  const QueryResult result = store.query_table(sql, c.params);
  for (const NamedRow& r : named_rows(result)) {
    table.rows.push_back({cell_text(r["run_id"]), cell_text(r["policy"]), cell_text(r["dispatcher"]),
                          cell_text(r["orders"]), cell_text(r["completed"]), cell_text(r["refused"]),
                          cell_text(r["late_orders"]), fixed(r["orders_per_hour"], 1), fixed(r["lead_p50_s"], 1),
                          fixed(r["lead_p95_s"], 1), fixed(r["lead_max_s"], 1),
                          fixed(r["energy_per_order_j"], 3, kPerKilo), fixed(r["energy_per_hour_j"], 1, kPerKilo)});
  }
  return table;
}

Table training_summary_table(const ResultStore& store, const ReportFilter& filter) {
  const SqlFilter c = training_filter(filter, "policy", "training_run");
  Table table{"Training runs (reward: mean of the first and of the last 10 episodes)",
              {"training_run", "policy", "seed", "epsilon", "episodes", "reward_first10", "reward_last10",
               "last_energy_kj", "last_tasks", "status"},
              {}};
  const std::string sql = fmt::format(
      "WITH curves AS (SELECT * FROM training_curves WHERE {}), "
      "bounds AS (SELECT training_run, min(episode) AS first, max(episode) AS last, count(*) AS episodes "
      "FROM curves GROUP BY training_run) "
      "SELECT c.training_run, c.policy, c.seed, c.epsilon, b.episodes, "
      "(SELECT avg(f.reward) FROM curves f WHERE f.training_run = c.training_run AND f.episode < b.first + 10) "
      "AS reward_first10, c.reward_avg10 AS reward_last10, c.energy_j AS last_energy_j, "
      "c.tasks_completed AS last_tasks, tr.status, tr.pid, tr.host "
      "FROM curves c JOIN bounds b ON b.training_run = c.training_run AND c.episode = b.last "
      "JOIN training_runs tr ON tr.id = c.training_run ORDER BY c.training_run",
      c.sql);
  const QueryResult result = store.query_table(sql, c.params);
  for (const NamedRow& r : named_rows(result)) {
    table.rows.push_back({cell_text(r["training_run"]), cell_text(r["policy"]), cell_text(r["seed"]),
                          cell_text(r["epsilon"]), cell_text(r["episodes"]), fixed(r["reward_first10"], 2),
                          fixed(r["reward_last10"], 2), fixed(r["last_energy_j"], 2, kPerKilo),
                          cell_text(r["last_tasks"]), training_status(r)});
  }
  return table;
}

}  // namespace agvsim
