// The paper's Figures 4 (reward per training episode, and next to it the
// tasks completed in the greedy evaluations during training) and 5 (energy
// per policy by kind of goods) for the runs in the store.
#include "figure_parts.hpp"

#include "agvsim/core/task.hpp"
#include "agvsim/reports/chart.hpp"
#include "agvsim/reports/summary_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace agvsim::figures {
namespace {

constexpr double kJoulesPerKilojoule = 1e3;
constexpr std::array<TaskType, 3> kGoods = {TaskType::delivered, TaskType::transported, TaskType::relocated};

// A training run drawn in Figure 4 and its companion (training_runs).
struct TrainingRun {
  std::string id;
  std::string policy;
  std::string epsilon;
  std::string seed;
  Cell best_after_episodes;  // the evaluation to ring; NULL: none
};

// Its legend entry, the same in both charts so that the two legends match.
std::string training_run_label(const TrainingRun& run) {
  return fmt::format("{} \u03b5={} seed {} (#{})", run.policy, run.epsilon, run.seed, run.id);
}

std::vector<TrainingRun> training_runs(const ResultStore& store, const SqlQuery& query) {
  const QueryResult result = store.query_table(query.sql, query.params);
  std::vector<TrainingRun> runs;
  for (const NamedRow& row : named_rows(result)) {
    runs.push_back({cell_text(row["id"]), cell_text(row["policy"]), cell_text(row["epsilon"]),
                    cell_text(row["seed"]), row["best_after_episodes"]});
  }
  return runs;
}

// Training runs by learner, learners in the order they first trained.
// Learners train for different numbers of episodes (Q-learning 60, MADDPG
// 10 in the experiment): on one shared axis the shorter curve would be
// squashed against the y axis, so each learner gets a chart of its own.
std::vector<std::pair<std::string, std::vector<TrainingRun>>> by_learner(const std::vector<TrainingRun>& runs) {
  std::vector<std::pair<std::string, std::vector<TrainingRun>>> learners;
  for (const TrainingRun& run : runs) {
    auto it = std::find_if(learners.begin(), learners.end(), [&](const auto& l) { return l.first == run.policy; });
    if (it == learners.end()) it = learners.insert(learners.end(), {run.policy, {}});
    it->second.push_back(run);
  }
  return learners;
}

}  // namespace

std::vector<Figure> reward_convergence_figure(const ResultStore& store, const ReportFilter& filter) {
  // Figure 4 rings no episode: no evaluation to name.
  SqlQuery runs{"SELECT t.id, t.policy, t.epsilon, t.seed, NULL AS best_after_episodes FROM training_runs t "
                "WHERE 1 = 1",
                {}};
  append_training_filter(runs, filter, "t");
  runs.sql += " AND EXISTS (SELECT 1 FROM training_episodes e WHERE e.run = t.id) ORDER BY t.id";
  std::vector<Figure> figures;
  for (const auto& [learner, learner_runs] : by_learner(training_runs(store, runs))) {
    LineChart chart;
    chart.title = fmt::format("Reward per training episode, {} (the paper's Figure 4)", learner);
    chart.subtitle = "training_episodes.reward over every AGV and step";
    chart.x = {"training episode", "number, from 0", false};
    chart.y = {"reward per episode", "dimensionless", false};
    for (const TrainingRun& run : learner_runs) {
      LineSeries series;
      series.label = training_run_label(run);
      const QueryResult episodes =
          store.query_table("SELECT episode, reward FROM training_episodes WHERE run = ? ORDER BY episode", {run.id});
      const std::size_t episode = episodes.column("episode"), reward = episodes.column("reward");
      for (const auto& e : episodes.rows) series.points.push_back({cell_number(e[episode]), cell_number(e[reward])});
      chart.series.push_back(std::move(series));
    }
    // One line has no legend: the subtitle names it.
    chart.subtitle += chart.series.size() == 1 ? ": " + chart.series.front().label : "; a line per training run";
    figures.emplace_back(fmt::format("fig4_reward_convergence_{}.svg", file_name_part(learner)),
                         render_line_chart(chart));
  }
  return figures;
}

std::vector<Figure> greedy_evaluation_figure(const ResultStore& store, const ReportFilter& filter) {
  // The ringed evaluation is the one whose parameters the model kept; a run
  // that did not record one (e.g. interrupted before the end) rings its last
  // best-so-far evaluation, which is its best.
  SqlQuery runs{"SELECT t.id, t.policy, t.epsilon, t.seed, coalesce(t.best_after_episodes, "
                "(SELECT max(v.after_episodes) FROM training_evaluations v WHERE v.run = t.id AND v.best = 1)) "
                "AS best_after_episodes FROM training_runs t WHERE 1 = 1",
                {}};
  append_training_filter(runs, filter, "t");
  runs.sql += " AND EXISTS (SELECT 1 FROM training_evaluations v WHERE v.run = t.id) ORDER BY t.id";
  std::vector<Figure> figures;
  for (const auto& [learner, learner_runs] : by_learner(training_runs(store, runs))) {
    LineChart chart;
    chart.title = fmt::format("Tasks done in greedy evaluations, {} (next to Figure 4)", learner);
    chart.subtitle = "training_evaluations.tasks_completed, no exploration, full scenario (ring: best)";
    // After N episodes is where episode N (0-based) starts on Figure 4's x axis.
    chart.x = {"training episodes before the evaluation", "number", true};
    chart.y = {"tasks completed", "tasks", true};
    for (const TrainingRun& run : learner_runs) {
      LineSeries series;
      series.label = training_run_label(run);
      const QueryResult evaluations = store.query_table(
          "SELECT after_episodes, tasks_completed FROM training_evaluations WHERE run = ? ORDER BY after_episodes",
          {run.id});
      const std::size_t after = evaluations.column("after_episodes");
      const std::size_t tasks = evaluations.column("tasks_completed");
      for (const auto& v : evaluations.rows) {
        series.points.push_back({cell_number(v[after]), cell_number(v[tasks])});
        if (run.best_after_episodes && v[after] == run.best_after_episodes) {
          series.rings.push_back(series.points.back());
        }
      }
      chart.series.push_back(std::move(series));
    }
    if (chart.series.size() == 1) chart.subtitle += ": " + chart.series.front().label;
    figures.emplace_back(fmt::format("fig4_greedy_tasks_{}.svg", file_name_part(learner)), render_line_chart(chart));
  }
  return figures;
}

std::vector<Figure> energy_by_goods_figure(const ResultStore& store, const ReportFilter& filter) {
  // Figure 5 compares single waves of the paper's kind; shifts have their own per-hour charts.
  SqlQuery runs{fmt::format("SELECT r.run_id, r.policy, r.scenario, {} FROM runs r "
                            "WHERE NOT {} AND EXISTS (SELECT 1 FROM tasks t WHERE t.run_id = r.run_id)",
                            kPolicyLabelColumns, kIsShiftRun),
                {}};
  append_run_filter(runs, filter, "r");
  runs.sql += " ORDER BY r.run_id";
  const QueryResult result = store.query_table(runs.sql, runs.params);
  const std::vector<NamedRow> rows = named_rows(result);
  if (rows.empty()) return {};

  bool several_scenarios = false;
  for (const NamedRow& row : rows) {
    several_scenarios = several_scenarios || row["scenario"] != rows.front()["scenario"];
  }
  // Energy per kind of goods of each run, grouped by policy (and scenario,
  // when runs of several scenarios would otherwise be mixed).
  std::vector<std::string> categories;
  std::map<std::string, std::array<std::vector<double>, kGoods.size()>> energy_kj;
  std::array<bool, kGoods.size()> type_seen{};
  for (const NamedRow& row : rows) {
    const std::string policy = policy_label(cell_text(row["policy"]), row["epsilon"], row["policy_options"]);
    const std::string category =
        several_scenarios ? fmt::format("{}: {}", cell_text(row["scenario"]), policy) : policy;
    if (!energy_kj.contains(category)) categories.push_back(category);
    auto& per_type = energy_kj[category];
    std::array<double, kGoods.size()> run_kj{};
    const QueryResult per_kind = store.query_table(
        "SELECT type, sum(energy_j) AS energy_j FROM tasks WHERE run_id = ? GROUP BY type", {cell_text(row["run_id"])});
    const std::size_t type = per_kind.column("type"), energy_j = per_kind.column("energy_j");
    for (const auto& t : per_kind.rows) {
      for (std::size_t k = 0; k < kGoods.size(); ++k) {
        if (t[type] != to_string(kGoods[k])) continue;
        run_kj[k] = cell_number(t[energy_j]) / kJoulesPerKilojoule;
        type_seen[k] = true;
      }
    }
    for (std::size_t k = 0; k < kGoods.size(); ++k) per_type[k].push_back(run_kj[k]);
  }

  BarChart chart;
  chart.title = "Energy per policy by kind of goods (the paper's Figure 5)";
  std::size_t min_runs = rows.size(), max_runs = 0;
  for (const auto& [category, per_type] : energy_kj) {
    min_runs = std::min(min_runs, per_type[0].size());
    max_runs = std::max(max_runs, per_type[0].size());
  }
  chart.subtitle = fmt::format(
      "tasks.energy_j summed per run and kind; mean over {} run{} (seeds) per policy, error bars: 95% CI (Student t)",
      min_runs == max_runs ? fmt::format("{}", min_runs) : fmt::format("{}-{}", min_runs, max_runs),
      max_runs == 1 ? "" : "s");
  chart.category_name = several_scenarios ? "scenario: policy" : "policy";
  chart.categories = categories;
  chart.y = {"total energy of the fleet", "kJ", true};
  for (std::size_t k = 0; k < kGoods.size(); ++k) {
    if (!type_seen[k]) continue;
    BarSeries series;
    series.label = fmt::format("goods {}", to_string(kGoods[k]));
    for (const auto& category : categories) {
      const SampleSummary s = summarize(energy_kj[category][k]);
      series.values.push_back(s.mean);
      series.error_half_width.push_back(s.ci95_half_width);
    }
    chart.series.push_back(std::move(series));
  }
  return {{"fig5_energy_by_goods.svg", render_bar_chart(chart)}};
}

}  // namespace agvsim::figures
