// The comparison charts (comparison_figure.hpp): one bar chart per scenario
// over the rows of policy_comparison, read by column name so that new view
// columns never shift what the chart shows.
#include "agvsim/reports/comparison_figure.hpp"

#include "agvsim/io/report_views.hpp"
#include "agvsim/reports/chart.hpp"
#include "agvsim/reports/comparison_report.hpp"

#include "figure_parts.hpp"
#include "query_cells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace agvsim {
namespace {

constexpr double kJoulesPerKilojoule = 1e3;
constexpr std::size_t kShownKeyDigits = 8;

struct PolicyBar {
  std::string policy;
  std::string dispatcher;
  Cell batch_id;  // a batch that did not complete; NULL for pooled runs
  std::string batch_status;  // as shown_batch_status shows it
  // Energy per task and per order: runs with a value, mean, CI, distinct outcomes.
  std::int64_t task_runs = 0;
  Cell task_mean_j, task_ci95_j;
  std::int64_t task_outcomes = 0;
  std::int64_t order_runs = 0;
  Cell order_mean_j, order_ci95_j;
  std::int64_t order_outcomes = 0;
  std::int64_t shift_runs = 0;  // runs of a shift (orders_per_hour_runs)
};

struct ScenarioBars {
  std::string name;
  std::string key;  // "" before schema 6
  std::vector<PolicyBar> bars;
};

// A shift scenario: some group has runs of a shift (orders per hour is
// defined for every shift run, NULL and not counted for the others).
bool is_shift(const ScenarioBars& scenario) {
  return std::any_of(scenario.bars.begin(), scenario.bars.end(), [](const PolicyBar& b) { return b.shift_runs > 0; });
}

std::vector<ScenarioBars> scenarios_of(const ResultStore& store, const ReportFilter& filter) {
  const SqlFilter c = run_filter(filter, "");
  const QueryResult result = store.query_table(policy_comparison_sql(c.sql), c.params);
  std::vector<ScenarioBars> scenarios;
  for (const NamedRow& r : named_rows(result)) {
    const std::string name = cell_text(r["scenario"]);
    const std::string key = cell_text(r["scenario_key"]);
    // Grouped by the scenario itself: an interrupted batch's bars stand in
    // its scenario's chart, labelled, beside the pooled ones.
    auto it = std::find_if(scenarios.begin(), scenarios.end(),
                           [&](const ScenarioBars& s) { return s.key == key && (!s.key.empty() || s.name == name); });
    if (it == scenarios.end()) it = scenarios.insert(scenarios.end(), {name, key, {}});
    it->bars.push_back({cell_text(r["policy"]), cell_text(r["dispatcher"]), r["batch_id"],
                        shown_batch_status(store, cell_text(r["batch_id"]), cell_text(r["batch_status"])),
                        cell_integer(r["energy_per_task_runs"]), r["energy_per_task_mean_j"],
                        r["energy_per_task_ci95_j"], cell_integer(r["energy_outcomes"]),
                        cell_integer(r["energy_per_order_runs"]), r["energy_per_order_mean_j"],
                        r["energy_per_order_ci95_j"], cell_integer(r["energy_per_order_outcomes"]),
                        cell_integer(r["orders_per_hour_runs"])});
  }
  return scenarios;
}

// NULL (no value) is NaN: no bar, no error bar.
double kilojoules(const Cell& joules) { return cell_number(joules) / kJoulesPerKilojoule; }

std::string chart_file_name(const ScenarioBars& scenario) {
  if (scenario.key.empty()) return fmt::format("comparison_{}.svg", figures::file_name_part(scenario.name));
  return fmt::format("comparison_{}_{}.svg", figures::file_name_part(scenario.name),
                     scenario.key.substr(0, kShownKeyDigits));
}

std::string render_scenario(const ScenarioBars& scenario) {
  const bool per_order = is_shift(scenario);
  const bool several_dispatchers =
      std::any_of(scenario.bars.begin(), scenario.bars.end(),
                  [&](const PolicyBar& b) { return b.dispatcher != scenario.bars.front().dispatcher; });
  BarChart chart;
  chart.title = fmt::format("Energy per {} by policy, {}", per_order ? "order" : "task",
                            scenario_label(scenario.name, scenario.key));
  chart.subtitle = fmt::format(
      "mean over runs (seeds) of policy_comparison.{}; error bars: Student-t 95% CI half-width, none for "
      "1 run or 1 outcome",
      per_order ? "energy_per_order_mean_j" : "energy_per_task_mean_j");
  chart.category_name = several_dispatchers ? "dispatcher: policy" : "policy";
  chart.y = {per_order ? "energy per order" : "energy per task", "kJ", true};
  BarSeries series;
  series.label = chart.y.name;
  for (const PolicyBar& bar : scenario.bars) {
    const std::int64_t runs = per_order ? bar.order_runs : bar.task_runs;
    const std::int64_t outcomes = per_order ? bar.order_outcomes : bar.task_outcomes;
    std::string label = several_dispatchers ? fmt::format("{}: {}", bar.dispatcher, bar.policy) : bar.policy;
    if (bar.batch_id) label += fmt::format(" ({} batch {})", bar.batch_status, *bar.batch_id);
    // No interval to draw: the label says why, so a missing bar is never
    // read as a tight one.
    double half_width = kilojoules(per_order ? bar.order_ci95_j : bar.task_ci95_j);
    if (runs == 0) {
      label += per_order ? " (no completed order)" : " (no completed task)";
    } else if (runs == 1) {
      label += " (1 run)";
    } else if (outcomes == 1) {
      label += " (1 outcome)";
      half_width = std::numeric_limits<double>::quiet_NaN();
    }
    chart.categories.push_back(std::move(label));
    series.values.push_back(kilojoules(per_order ? bar.order_mean_j : bar.task_mean_j));
    series.error_half_width.push_back(half_width);
  }
  chart.series.push_back(std::move(series));
  return render_bar_chart(chart);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> comparison_figures(const ResultStore& store,
                                                                    const ReportFilter& filter) {
  std::vector<std::pair<std::string, std::string>> figures;
  for (const ScenarioBars& scenario : scenarios_of(store, filter)) {
    figures.emplace_back(chart_file_name(scenario), render_scenario(scenario));
  }
  return figures;
}

std::vector<std::string> write_comparison_figures(const ResultStore& store, const ReportFilter& filter,
                                                  const std::string& out_dir) {
  std::filesystem::create_directories(out_dir);
  std::vector<std::string> written;
  for (const auto& [name, svg] : comparison_figures(store, filter)) {
    // Written aside and renamed, so a failed write never leaves half a chart.
    const std::filesystem::path path = std::filesystem::path(out_dir) / name;
    const std::filesystem::path partial = std::filesystem::path(out_dir) / (name + ".partial");
    {
      std::ofstream out(partial, std::ios::binary | std::ios::trunc);
      out << svg;
      out.close();
      if (!out) {
        std::error_code ignored;
        std::filesystem::remove(partial, ignored);
        throw std::runtime_error(fmt::format("{}: could not write the figure", path.string()));
      }
    }
    std::filesystem::rename(partial, path);
    written.push_back(path.string());
  }
  return written;
}

}  // namespace agvsim
