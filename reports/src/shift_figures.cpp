// Charts of a shift run: orders and energy per hour, every AGV's battery
// over time, and where the AGVs' time went.
#include "figure_parts.hpp"

#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/reports/chart.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

namespace agvsim::figures {
namespace {

constexpr double kSecondsPerHour = 3600.0;
constexpr double kJoulesPerKilojoule = 1e3;
constexpr double kPercent = 100.0;
constexpr std::array<TaskType, 3> kGoods = {TaskType::delivered, TaskType::transported, TaskType::relocated};

struct ShiftRun {
  std::string run_id;
  std::string label;  // "run 4 (dstar-lite, fifo-nearest)"
  std::string policy;
  std::string scenario;
  double hours = 1.0;  // whole hours the charts span
  double total_energy_j = 0.0;
  std::string gridlock_note;  // "; 2 gridlock episodes, 1300 s blocked (gridlocks)" or ""
};

std::vector<ShiftRun> shift_runs(const ResultStore& store, const ReportFilter& filter, const FigureLimits& limits) {
  SqlQuery query{fmt::format("SELECT r.run_id, r.policy, r.dispatcher, COALESCE(r.shift_s, r.end_s) AS span_s, "
                             "r.end_s, r.total_energy_j, "
                             "(SELECT max(t.complete_s) FROM tasks t WHERE t.run_id = r.run_id) AS last_complete_s, "
                             "r.gridlocks, r.gridlock_s, r.scenario FROM runs r WHERE {}",
                             kIsShiftRun),
                 {}};
  append_run_filter(query, filter, "r");
  query.sql += " ORDER BY r.run_id";
  const QueryResult result = store.query_table(query.sql, query.params);
  std::vector<ShiftRun> runs;
  for (const NamedRow& row : named_rows(result)) {
    // Runs named with --run are drawn however many they are: they were asked for.
    if (filter.runs.empty() && runs.size() == limits.max_shift_runs) {
      fmt::print(stderr, "note: shift charts drawn for the first {} shift runs; {} more left out\n", runs.size(),
                 result.rows.size() - runs.size());
      break;
    }
    ShiftRun run;
    run.run_id = cell_text(row["run_id"]);
    run.policy = cell_text(row["policy"]);
    run.scenario = cell_text(row["scenario"]);
    const Cell& dispatcher = row["dispatcher"];
    run.label = dispatcher ? fmt::format("run {} ({}, {})", run.run_id, run.policy, *dispatcher)
                           : fmt::format("run {} ({})", run.run_id, run.policy);
    // Completions after the shift's end (AGVs finishing what they carry) get hours of their own.
    double last_s = std::max(cell_number(row["span_s"]), cell_number(row["end_s"]));
    if (const double complete_s = cell_number(row["last_complete_s"]); std::isfinite(complete_s)) {
      last_s = std::max(last_s, complete_s);
    }
    run.hours = std::max(1.0, std::ceil(last_s / kSecondsPerHour));
    run.total_energy_j = cell_number(row["total_energy_j"]);
    // Blocked and halted time in the utilisation bars may be one stuck
    // fleet: say so, with the episodes' time.
    if (const auto episodes = cell_integer(row["gridlocks"]); episodes > 0) {
      run.gridlock_note = fmt::format("; {} gridlock episode{}, {:.0f} s blocked (table gridlocks)", episodes,
                                      episodes == 1 ? "" : "s", cell_number(row["gridlock_s"]));
    }
    runs.push_back(std::move(run));
  }
  return runs;
}

std::size_t hour_of(double time_s, double hours) {
  return static_cast<std::size_t>(std::clamp(std::floor(time_s / kSecondsPerHour), 0.0, hours - 1.0));
}

std::vector<std::string> hour_categories(double hours) {
  std::vector<std::string> out;
  for (std::size_t h = 0; h < static_cast<std::size_t>(hours); ++h) out.push_back(fmt::format("{}-{}", h, h + 1));
  return out;
}

Figure orders_per_hour(const ResultStore& store, const ShiftRun& run) {
  StepChart chart;
  chart.title = fmt::format("Orders completed per hour, {}", run.label);
  chart.subtitle = "tasks.complete_s counted in whole hours from the shift's start";
  chart.x = {"time into the shift", "h", true};
  chart.y = {"orders completed", "orders/h", true};
  const auto bins = static_cast<std::size_t>(run.hours);
  StepSeries series;
  series.label = "completed orders";
  series.values.assign(bins, 0.0);
  for (std::size_t h = 0; h <= bins; ++h) series.edges.push_back(static_cast<double>(h));
  const QueryResult completions =
      store.query_table("SELECT complete_s FROM tasks WHERE run_id = ? AND complete_s IS NOT NULL", {run.run_id});
  const std::size_t complete_s = completions.column("complete_s");
  for (const auto& row : completions.rows) series.values[hour_of(cell_number(row[complete_s]), run.hours)] += 1.0;
  chart.series.push_back(std::move(series));
  return {run_figure_name("shift_orders_per_hour", run.run_id, run.policy, run.scenario), render_step_chart(chart)};
}

// Energy per hour from the tasks, not from the batteries: a task's energy_j
// is exact and split by kind of goods, while state-of-charge samples mix
// consumption with charging and need a battery model. Each completed order
// counts in the hour it completed; idle driving and unfinished orders are
// left out, and the subtitle says how much of the run's energy that is.
Figure energy_per_hour(const ResultStore& store, const ShiftRun& run) {
  BarChart chart;
  chart.title = fmt::format("Energy of the orders completed per hour, {}", run.label);
  chart.category_name = "hour of the shift (h from its start)";
  chart.categories = hour_categories(run.hours);
  chart.y = {"energy of completed orders", "kJ", true};
  chart.stacked = true;
  std::array<std::vector<double>, kGoods.size()> kj;
  for (auto& values : kj) values.assign(chart.categories.size(), 0.0);
  std::array<bool, kGoods.size()> completed{};
  double counted_j = 0.0;
  const QueryResult completed_tasks = store.query_table(
      "SELECT type, complete_s, energy_j FROM tasks WHERE run_id = ? AND complete_s IS NOT NULL", {run.run_id});
  const std::size_t type = completed_tasks.column("type"), complete_s = completed_tasks.column("complete_s"),
                    energy_column = completed_tasks.column("energy_j");
  for (const auto& row : completed_tasks.rows) {
    const double energy_j = cell_number(row[energy_column]);
    counted_j += energy_j;
    for (std::size_t k = 0; k < kGoods.size(); ++k) {
      if (row[type] != to_string(kGoods[k])) continue;
      kj[k][hour_of(cell_number(row[complete_s]), run.hours)] += energy_j / kJoulesPerKilojoule;
      completed[k] = true;
    }
  }
  chart.subtitle = fmt::format(
      "tasks.energy_j by the hour each order completed: {:.0f} of the run's {:.0f} kJ (the rest: idle driving, "
      "unfinished orders)",
      counted_j / kJoulesPerKilojoule, run.total_energy_j / kJoulesPerKilojoule);
  for (std::size_t k = 0; k < kGoods.size(); ++k) {
    if (!completed[k]) continue;  // a kind with no completed order would only crowd the legend
    chart.series.push_back({fmt::format("goods {}", to_string(kGoods[k])), kj[k], {}, std::string(chart_colour(k))});
  }
  return {run_figure_name("shift_energy_per_hour", run.run_id, run.policy, run.scenario), render_bar_chart(chart)};
}

std::optional<Figure> battery_levels(const ResultStore& store, const ShiftRun& run, const FigureLimits& limits) {
  const QueryResult samples = store.query_table(
      "SELECT agv, time_s, soc FROM battery_samples WHERE run_id = ? ORDER BY agv, sample", {run.run_id});
  if (samples.rows.empty()) return std::nullopt;
  const std::size_t agv_column = samples.column("agv"), time_s = samples.column("time_s"),
                    soc = samples.column("soc");
  std::map<std::int64_t, std::vector<ChartPoint>> per_agv;
  for (const auto& row : samples.rows) {
    per_agv[cell_integer(row[agv_column])].push_back(
        {cell_number(row[time_s]) / kSecondsPerHour, cell_number(row[soc]) * kPercent});
  }
  LineChart chart;
  chart.title = fmt::format("Battery state of charge, {}", run.label);
  chart.subtitle = "battery_samples: one line per AGV, the fleet mean on top";
  chart.x = {"time into the shift", "h", true};
  chart.y = {"state of charge", "%", true};
  const bool coloured = per_agv.size() <= limits.max_coloured_agvs;
  std::size_t i = 0;
  for (auto& [agv, points] : per_agv) {
    LineSeries series;
    series.label = coloured ? fmt::format("AGV {}", agv) : "each AGV";
    series.points = std::move(points);
    series.colour = coloured ? std::string(chart_colour(i)) : "#56B4E9";
    series.width_px = 1.5;
    series.opacity = coloured ? 0.8 : 0.35;
    series.in_legend = coloured || i == 0;
    chart.series.push_back(std::move(series));
    ++i;
  }
  LineSeries mean;
  mean.label = "fleet mean";
  mean.colour = "#222222";
  mean.width_px = 3.0;
  const QueryResult fleet = store.query_table(
      "SELECT min(time_s) AS time_s, avg(soc) AS mean_soc FROM battery_samples WHERE run_id = ? GROUP BY sample "
      "ORDER BY sample",
      {run.run_id});
  const std::size_t fleet_time_s = fleet.column("time_s"), mean_soc = fleet.column("mean_soc");
  for (const auto& row : fleet.rows) {
    mean.points.push_back({cell_number(row[fleet_time_s]) / kSecondsPerHour, cell_number(row[mean_soc]) * kPercent});
  }
  chart.series.push_back(std::move(mean));
  return Figure{run_figure_name("shift_battery", run.run_id, run.policy, run.scenario), render_line_chart(chart)};
}

std::optional<Figure> utilisation(const ResultStore& store, const ShiftRun& run, const FigureLimits& limits) {
  const QueryResult states =
      store.query_table("SELECT agv, state, seconds FROM agv_states WHERE run_id = ? ORDER BY agv", {run.run_id});
  if (states.rows.empty()) return std::nullopt;
  const std::size_t agv_column = states.column("agv"), state_column = states.column("state"),
                    seconds_column = states.column("seconds");
  std::map<std::int64_t, std::array<double, kAgvStateCount>> per_agv;
  std::array<double, kAgvStateCount> fleet{};
  for (const auto& row : states.rows) {
    for (std::size_t s = 0; s < kAgvStateCount; ++s) {
      if (row[state_column] != to_string(static_cast<AgvState>(s))) continue;
      per_agv[cell_integer(row[agv_column])][s] += cell_number(row[seconds_column]);
      fleet[s] += cell_number(row[seconds_column]);
    }
  }
  BarChart chart;
  chart.title = fmt::format("Where the AGVs' time went, {}", run.label);
  chart.subtitle = "agv_states: share of each AGV's time per state" + run.gridlock_note;
  chart.category_name = "AGV";
  chart.y = {"share of time", "%", true};
  chart.stacked = true;
  std::vector<std::array<double, kAgvStateCount>> bars;
  if (per_agv.size() <= limits.max_utilisation_bars) {
    for (const auto& [agv, seconds] : per_agv) {
      chart.categories.push_back(fmt::format("AGV {}", agv));
      bars.push_back(seconds);
    }
  }
  chart.categories.push_back(fmt::format("fleet ({})", per_agv.size()));
  bars.push_back(fleet);
  for (std::size_t s = 0; s < kAgvStateCount; ++s) {
    if (fleet[s] <= 0.0) continue;
    BarSeries series;
    series.label = std::string(to_string(static_cast<AgvState>(s)));
    series.colour = std::string(agv_state_colour(static_cast<AgvState>(s)));
    for (const auto& bar : bars) {
      double total = 0.0;
      for (const double v : bar) total += v;
      series.values.push_back(total > 0.0 ? bar[s] / total * kPercent : 0.0);
    }
    chart.series.push_back(std::move(series));
  }
  return Figure{run_figure_name("shift_utilisation", run.run_id, run.policy, run.scenario), render_bar_chart(chart)};
}

}  // namespace

std::vector<Figure> shift_figures(const ResultStore& store, const ReportFilter& filter, const FigureLimits& limits) {
  std::vector<Figure> figures;
  for (const auto& run : shift_runs(store, filter, limits)) {
    figures.push_back(orders_per_hour(store, run));
    figures.push_back(energy_per_hour(store, run));
    if (auto f = battery_levels(store, run, limits)) figures.push_back(std::move(*f));
    if (auto f = utilisation(store, run, limits)) figures.push_back(std::move(*f));
  }
  return figures;
}

}  // namespace agvsim::figures
