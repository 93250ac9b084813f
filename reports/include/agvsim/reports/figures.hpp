// The report's pictures, all SVG. Always: the paper's Figure 4 (reward
// convergence, one file per learner so that each has its own episode axis,
// with the greedy evaluations' tasks completed beside it) and Figure 5
// (energy per policy by goods type, error bars over seeds). Per run, on
// request: Figure 6 (route map), a congestion heat map, a Gantt chart of
// the AGVs' states, and for shifts orders and energy per hour, battery
// levels and utilisation by state.
#pragma once

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/report_filter.hpp"

#include <string>
#include <vector>

namespace agvsim {

struct FigureOptions {
  // Per-run figures (several files per run): a store of 20 runs would
  // otherwise bury the comparison figures under 80 files. The report draws
  // them also when the filter names runs (--run): those were asked for.
  bool run_figures = false;
};

// Whether write_report_figures draws per-run figures for this selection.
bool draws_run_figures(const ReportFilter& filter, const FigureOptions& options);

// Writes every figure the store has data for into out_dir (created if
// missing) and returns the files written. Per-run figures are named by run,
// policy and scenario (fig6_route_map_run12_dstar-lite_paper-tasks.svg).
// Throws StoreError / InputError for unreadable inputs and
// std::runtime_error naming the file on a failed write.
std::vector<std::string> write_report_figures(const ResultStore& store, const ReportFilter& filter,
                                              const std::string& out_dir, const FigureOptions& options = {});

}  // namespace agvsim
