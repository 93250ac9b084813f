// One chart per scenario comparing its policies: energy per task (per order
// for a shift scenario) as the mean over runs, with Student-t 95% CI error
// bars (view policy_comparison, docs/reports.md). A policy whose runs had
// one distinct outcome, or that ran once, gets no error bar and its label
// says why. Runs of a batch that did not complete are bars of their own,
// labelled with the batch.
#pragma once

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/report_filter.hpp"

#include <string>
#include <utility>
#include <vector>

namespace agvsim {

// The charts for the selected runs: (file name, SVG text), one per scenario,
// named "comparison_<scenario name>_<first 8 digits of its key>.svg" (no
// digits for runs stored before schema 6), in the order of the view's rows.
std::vector<std::pair<std::string, std::string>> comparison_figures(const ResultStore& store,
                                                                    const ReportFilter& filter);

// Writes comparison_figures() into out_dir (created if missing), each file
// under a temporary name renamed into place, and returns the paths written.
// Throws std::runtime_error naming the file on a failed write.
std::vector<std::string> write_comparison_figures(const ResultStore& store, const ReportFilter& filter,
                                                  const std::string& out_dir);

}  // namespace agvsim
