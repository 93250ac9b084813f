// Inside write_report_figures: the store's rows for each figure, read with
// the report's filter as bound parameters, and one function per figure
// that returns its SVG documents by file name.
#pragma once

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/report_filter.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace agvsim::figures {

struct FigureLimits {
  // Route maps: the first traced run of each policy, at most this many
  // (each map is a whole warehouse, and a sweep may trace hundreds of runs).
  std::size_t max_route_maps = 8;
  // Shift runs drawn (four charts each); the rest are named in a note.
  std::size_t max_shift_runs = 20;
  // Above this fleet size the utilisation chart shows the fleet only.
  std::size_t max_utilisation_bars = 40;
  // Above this fleet size the battery chart gives every AGV the same colour
  // and one legend entry; the fleet mean stays on top.
  std::size_t max_coloured_agvs = 8;
};

// A shift run, over runs aliased r: a shift clock, or orders handed out by a
// dynamic dispatcher. The paper's single waves (Figure 5) are the others.
// Sampled batteries do not decide it: every run of the engine samples them.
inline constexpr std::string_view kIsShiftRun =
    "(r.shift_s IS NOT NULL OR r.dispatcher NOT IN ('', 'fixed'))";

// SQL text and its parameters, grown together so that ? and values stay in step.
struct SqlQuery {
  std::string sql;
  std::vector<std::string> params;
};

// " AND <runs_alias>.policy IN (?, ...) AND <runs_alias>.run_id IN (?, ...)"
// for the filter's non-empty parts, appended to `query`.
void append_run_filter(SqlQuery& query, const ReportFilter& filter, const std::string& runs_alias);
// The same for training_runs: policy, and for a run filter the training runs
// its evaluations name in run_params (key training_run).
void append_training_filter(SqlQuery& query, const ReportFilter& filter, const std::string& training_alias);

double to_number(const std::string& text);  // "" (NULL) -> NaN
std::int64_t to_integer(const std::string& text);

// "dstar-lite", or "eps-maddpg(0.05)" for eps-maddpg with its epsilon, as
// agvsim experiment labels its rows.
std::string policy_label(const std::string& policy, const std::string& epsilon);

// One figure file: its name in the output folder and its SVG text.
using Figure = std::pair<std::string, std::string>;

std::vector<Figure> reward_convergence_figure(const ResultStore& store, const ReportFilter& filter);
// Figure 4's companion: tasks completed per greedy evaluation (training_evaluations).
std::vector<Figure> greedy_evaluation_figure(const ResultStore& store, const ReportFilter& filter);
std::vector<Figure> energy_by_goods_figure(const ResultStore& store, const ReportFilter& filter);
std::vector<Figure> route_map_figures(const ResultStore& store, const ReportFilter& filter,
                                      const FigureLimits& limits);
std::vector<Figure> shift_figures(const ResultStore& store, const ReportFilter& filter,
                                  const FigureLimits& limits);

}  // namespace agvsim::figures
