// The report's tables (comparison_report.hpp). Filters reach SQL only as
// bound parameters: the query text gets one `?` per value, never the value.
#include "agvsim/reports/comparison_report.hpp"

#include "agvsim/io/report_views.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;

// "(?, ?, ?)" for n values.
std::string placeholders(std::size_t n) {
  std::string text = "(";
  for (std::size_t i = 0; i < n; ++i) text += i == 0 ? "?" : ", ?";
  return text + ")";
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

// An interval over runs that all came out the same says nothing about the
// seeds (a deterministic policy on fixed tasks): the cell says so instead.
std::string interval(const std::string& half_width, const std::string& outcomes, const std::string& runs,
                     int decimals, double scale) {
  if (outcomes == "1" && runs != "1") return "1 outcome";
  return fixed(half_width, decimals, scale);
}

// Positions of the columns policy_comparison_sql() adds after the 26 it
// had before the shift KPIs: per KPI its runs, mean, sd, ci95, outcomes.
constexpr std::size_t kPolicyKeyColumn = 24;
constexpr std::size_t kPolicyEnergyOutcomesColumn = 25;
constexpr std::size_t kPolicyShiftColumn = 26;  // orders_per_hour_runs
constexpr std::size_t kColumnsPerSpread = 5;
constexpr std::size_t kShiftKpis = 6;
constexpr std::size_t kPolicyBatchColumn = kPolicyShiftColumn + kShiftKpis * kColumnsPerSpread;  // batch_id

// The same for paired_comparison: after its 14 columns, two differences.
constexpr std::size_t kPairedKeyColumn = 12;
constexpr std::size_t kPairedShiftColumn = 14;  // energy_per_order_diff_pairs
constexpr std::size_t kPairedShiftDiffs = 2;
constexpr std::size_t kPairedBatchColumn = kPairedShiftColumn + kPairedShiftDiffs * kColumnsPerSpread;

// How a shift KPI is shown: header stem, unit suffix, decimals, scale.
struct ShownSpread {
  std::string_view name;
  std::string_view unit;
  int decimals;
  double scale;
};

constexpr double kPercent = 100.0;

// In the order of the view's columns.
constexpr std::array<ShownSpread, kShiftKpis> kShownShiftKpis{{{"orders_per_hour", "", 1, 1.0},
                                                               {"lead_p50", "_s", 1, 1.0},
                                                               {"lead_p95", "_s", 1, 1.0},
                                                               {"kj_per_order", "", 3, kPerKilo},
                                                               {"utilisation", "_pct", 1, kPercent},
                                                               {"blocked", "_pct", 1, kPercent}}};
constexpr std::array<ShownSpread, kPairedShiftDiffs> kShownPairedDiffs{
    {{"kj_per_order_diff", "", 3, kPerKilo}, {"orders_per_hour_diff", "", 2, 1.0}}};

// Headers "<name><unit>", "<name>_sd<unit>", "<name>_ci95<unit>".
template <std::size_t N>
void add_spread_headers(Table& table, const std::array<ShownSpread, N>& shown) {
  for (const ShownSpread& s : shown) {
    for (const std::string_view part : {"", "_sd", "_ci95"}) {
      table.header.push_back(fmt::format("{}{}{}", s.name, part, s.unit));
    }
  }
}

// Mean, sd and interval cells of the spreads starting at column `first` of `r`.
template <std::size_t N>
void add_spread_cells(std::vector<std::string>& row, const std::vector<std::string>& r, std::size_t first,
                      const std::array<ShownSpread, N>& shown) {
  for (std::size_t k = 0; k < N; ++k) {
    const std::size_t at = first + k * kColumnsPerSpread;  // n, mean, sd, ci95, outcomes
    const ShownSpread& s = shown[k];
    row.push_back(fixed(r[at + 1], s.decimals, s.scale));
    row.push_back(fixed(r[at + 2], s.decimals, s.scale));
    row.push_back(interval(r[at + 3], r[at + 4], r[at], s.decimals, s.scale));
  }
}

// Whether any row is of a shift scenario: a shift KPI over at least one run.
bool any_shift(const Rows& rows, std::size_t shift_count_column) {
  return std::any_of(rows.begin(), rows.end(),
                     [&](const auto& r) { return !r[shift_count_column].empty() && r[shift_count_column] != "0"; });
}

}  // namespace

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
               "vertex", "head_on", "following", "deadlocks", "energy_per_lb", "unfinished", "gridlocked",
               "gridlocks", "gridlock_s", "energy_outcomes"},
              {}};
  const Rows rows = store.query(policy_comparison_sql(c.sql), c.params);
  // Shift KPIs only when a shift scenario is shown: a table of single waves
  // stays as it was, and a mixed one leaves them empty (NULL) for the waves.
  const bool with_shifts = any_shift(rows, kPolicyShiftColumn);
  if (with_shifts) add_spread_headers(table, kShownShiftKpis);
  for (const auto& r : rows) {
    // Columns as policy_comparison_sql() selects them. The means take in
    // runs cut short (a gridlock, a time limit): unfinished, gridlocked,
    // gridlocks and gridlock_s say how many, so they are never averaged in
    // unseen. energy_per_lb is over the comparable runs only (docs/sql.md).
    // energy_outcomes: distinct energies among the runs; with one, the
    // intervals read "1 outcome" (the per-task one too: same runs).
    const std::string& outcomes = r[kPolicyEnergyOutcomesColumn];
    std::vector<std::string> row{r[0],
                                 scenario_label(r[1], r[kPolicyKeyColumn], r[kPolicyBatchColumn],
                                                r[kPolicyBatchColumn + 1]),
                                 r[2], r[3], r[4], fixed(r[5], 1), fixed(r[6], 2, kPerKilo),
                                 fixed(r[7], 2, kPerKilo), interval(r[8], outcomes, r[3], 2, kPerKilo),
                                 fixed(r[10], 3, kPerKilo), fixed(r[11], 3, kPerKilo),
                                 interval(r[12], outcomes, r[9], 3, kPerKilo), fixed(r[13], 1), fixed(r[14], 1),
                                 fixed(r[15], 1), fixed(r[16], 1), fixed(r[17], 1), fixed(r[18], 1), fixed(r[19], 3),
                                 r[20], r[21], fixed(r[22], 1), fixed(r[23], 1), outcomes};
    if (with_shifts) add_spread_cells(row, r, kPolicyShiftColumn, kShownShiftKpis);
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
  const Rows rows = store.query(sql, c.params);
  // orders_per_hour_diff_pairs: every pair of shift runs has one (energy
  // per order needs a completed order on both sides).
  const bool with_shifts = any_shift(rows, kPairedShiftColumn + kColumnsPerSpread);
  if (with_shifts) add_spread_headers(table, kShownPairedDiffs);
  for (const auto& r : rows) {
    std::vector<std::string> row{
        scenario_label(r[0], r[kPairedKeyColumn], r[kPairedBatchColumn], r[kPairedBatchColumn + 1]),
        r[1], r[2], r[3], r[4], fixed(r[5], 2, kPerKilo), fixed(r[6], 2, kPerKilo),
        interval(r[7], r[13], r[4], 2, kPerKilo), fixed(r[8], 2), fixed(r[9], 2), fixed(r[10], 2), r[11], r[13]};
    if (with_shifts) add_spread_cells(row, r, kPairedShiftColumn, kShownPairedDiffs);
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
  for (const auto& r : store.query(sql, c.params)) {
    table.rows.push_back({r[0], r[1], r[2], r[3], r[4], r[5], r[6], fixed(r[7], 1), fixed(r[8], 1), fixed(r[9], 1),
                          fixed(r[10], 1), fixed(r[11], 3, kPerKilo), fixed(r[12], 1, kPerKilo)});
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
      "(SELECT avg(f.reward) FROM curves f WHERE f.training_run = c.training_run AND f.episode < b.first + 10), "
      "c.reward_avg10, c.energy_j, c.tasks_completed, tr.status "
      "FROM curves c JOIN bounds b ON b.training_run = c.training_run AND c.episode = b.last "
      "JOIN training_runs tr ON tr.id = c.training_run ORDER BY c.training_run",
      c.sql);
  for (const auto& r : store.query(sql, c.params)) {
    table.rows.push_back({r[0], r[1], r[2], r[3], r[4], fixed(r[5], 2), fixed(r[6], 2), fixed(r[7], 2, kPerKilo),
                          r[8], r[9]});
  }
  return table;
}

}  // namespace agvsim
