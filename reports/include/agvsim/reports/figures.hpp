// The report's pictures: the paper's Figures 4 (reward convergence per
// episode, with the greedy evaluations' tasks completed beside it), 5
// (energy per policy by goods type, error bars over seeds) and 6 (a run's
// route map) for our runs, and for shifts orders and energy per hour,
// battery levels and utilisation by state. All SVG.
#pragma once

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/report_filter.hpp"

#include <string>
#include <vector>

namespace agvsim {

// Writes every figure the store has data for into out_dir (created if
// missing) and returns the files written. Throws StoreError / InputError
// for unreadable inputs and std::runtime_error naming the file on a failed write.
std::vector<std::string> write_report_figures(const ResultStore& store, const ReportFilter& filter,
                                              const std::string& out_dir);

}  // namespace agvsim
