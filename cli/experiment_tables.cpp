// The tables of `agvsim experiment` (experiment_tables.hpp).
#include "experiment_tables.hpp"

#include "agvsim/reports/summary_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>

namespace agvsim::cli {
namespace {

bool all_equal(const std::vector<double>& values) {
  return std::adjacent_find(values.begin(), values.end(), std::not_equal_to<>()) == values.end();
}

std::string cell(const std::vector<double>& values, int decimals) {
  const SampleSummary s = summarize(values);
  if (s.n == 0) return "-";
  if (s.n < 2) return fmt::format("{:.{}f}", s.mean, decimals);
  // An interval over seeds that changed nothing would claim a precision the runs do not have.
  if (all_equal(values)) return fmt::format("{:.{}f} (1 outcome)", s.mean, decimals);
  return fmt::format("{:.{}f} +- {:.{}f}", s.mean, decimals, s.ci95_half_width, decimals);
}

}  // namespace

void PolicyRows::add(std::uint64_t seed, const RunResult& r, std::size_t task_count,
                     const LowerBoundComparison& bound, std::size_t checker_violations) {
  seeds.push_back(seed);
  all_done.push_back(r.tasks_completed == task_count);
  energy_kj.push_back(r.total_energy_j / 1e3);
  // A run without a finished task has no energy per task; it shows in `tasks`.
  if (r.tasks_completed > 0) {
    energy_per_task_kj.push_back(r.total_energy_j / 1e3 / static_cast<double>(r.tasks_completed));
  }
  if (r.tasks_completed > 0) makespan_s.push_back(r.makespan_s);  // no makespan without a finished task
  conflicts.push_back(static_cast<double>(r.conflict_count()));
  tasks.push_back(static_cast<double>(r.tasks_completed));
  if (bound.ratio) ratio.push_back(*bound.ratio);  // runs not comparable stay out of E/LB
  if (r.status == RunStatus::completed || r.status == RunStatus::shift_end) ++completed_runs;
  if (r.status == RunStatus::gridlock) ++gridlocked_runs;
  violations += checker_violations;
}

void print_table(const std::vector<PolicyRows>& rows, std::optional<std::size_t> task_count) {
  const std::vector<std::string> header{"policy",     "runs",      "completed", "energy kJ", "kJ/task",
                                        "makespan s", "conflicts", "tasks",     "E/LB",      "checker"};
  std::vector<std::vector<std::string>> table{header};
  for (const PolicyRows& r : rows) {
    if (r.energy_kj.empty()) continue;
    table.push_back({r.label, fmt::format("{}", r.energy_kj.size()),
                     fmt::format("{}/{}{}", r.completed_runs, r.energy_kj.size(),
                                 r.gridlocked_runs > 0 ? fmt::format(" ({} gridlock)", r.gridlocked_runs) : ""),
                     cell(r.energy_kj, 1),
                     cell(r.energy_per_task_kj, 2), cell(r.makespan_s, 1), cell(r.conflicts, 1),
                     cell(r.tasks, 1), cell(r.ratio, 3), fmt::format("{}", r.violations)});
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (const auto& line : table) {
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], line[c].size());
  }
  fmt::print("\nmean +- 95% confidence half-width (Student t) over seeds; {}; "
             "E/LB = energy / lower bound (of the work done for a run cut short; runs not comparable left "
             "out); checker = collisions the trace checker found\n",
             task_count ? fmt::format("tasks out of {}", *task_count)
                        : std::string("tasks done (each seed its own shift)"));
  for (std::size_t i = 0; i < table.size(); ++i) {
    std::string text;
    for (std::size_t c = 0; c < table[i].size(); ++c) {
      text += c == 0 ? fmt::format("{:<{}}", table[i][c], widths[c])
                     : fmt::format("  {:>{}}", table[i][c], widths[c]);
    }
    fmt::print("{}\n", text);
    if (i == 0) fmt::print("{}\n", std::string(text.size(), '-'));
  }
}

void print_paired(const std::vector<PolicyVariant>& variants, const std::vector<PolicyRows>& rows) {
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    for (std::size_t k = i + 1; k < variants.size(); ++k) {
      // The paper's comparisons: every learner against every planner,
      // Q-learning against MADDPG and MADDPG against each eps-MADDPG (the
      // report's paired table has every other pair).
      const bool learner_vs_planner = variants[i].learner && !variants[k].learner;
      const bool paper_pair = (variants[i].policy == "qlearning" && variants[k].policy == "maddpg") ||
                              (variants[i].policy == "maddpg" && variants[k].policy == "eps-maddpg");
      if (!learner_vs_planner && !paper_pair) continue;
      const PolicyRows& a = rows[i];
      const PolicyRows& b = rows[k];
      std::vector<double> diff;
      for (std::size_t x = 0; x < a.seeds.size(); ++x) {
        for (std::size_t y = 0; y < b.seeds.size(); ++y) {
          if (a.seeds[x] == b.seeds[y] && a.all_done[x] && b.all_done[y]) {
            diff.push_back(a.energy_kj[x] - b.energy_kj[y]);
          }
        }
      }
      if (diff.empty()) continue;
      std::vector<double> sorted = diff;
      std::sort(sorted.begin(), sorted.end());
      const auto distinct = static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
      lines.push_back(fmt::format("{:<18} - {:<18} {:>2} seeds  {:>24} kJ  ({} distinct)", a.label, b.label,
                                  diff.size(), cell(diff, 1), distinct));
    }
  }
  if (lines.empty()) return;
  fmt::print("\npaired energy differences on equal seeds (runs where both finished every task; mean +- 95% CI)\n");
  for (const std::string& line : lines) fmt::print("{}\n", line);
}

}  // namespace agvsim::cli
