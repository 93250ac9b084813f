// Inside write_report_figures: the store's rows for each figure, read with
// the report's filter as bound parameters and their columns by name
// (query_cells.hpp), and one function per figure that returns its SVG
// documents by file name.
#pragma once

#include "agvsim/core/records.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/report_filter.hpp"
#include "agvsim/reports/svg.hpp"

#include "query_cells.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace agvsim::figures {

struct FigureLimits {
  // Per-run figures the report picks itself (no --run): the first run of
  // each policy and scenario, at most this many of each kind (a route map is
  // a whole warehouse, and a sweep may store hundreds of runs).
  std::size_t max_runs_per_figure = 8;
  // Shift runs drawn (four charts each); the rest are named in a note.
  std::size_t max_shift_runs = 20;
  // Above this fleet size the utilisation chart shows the fleet only.
  std::size_t max_utilisation_bars = 40;
  // Above this fleet size the battery chart gives every AGV the same colour
  // and one legend entry; the fleet mean stays on top.
  std::size_t max_coloured_agvs = 8;
  // Gantt charts draw at most this many AGVs' rows; the subtitle says so.
  std::size_t max_gantt_rows = 60;
};

// A run that gets figures of its own.
struct FigureRun {
  std::string run_id;
  std::string policy;    // as labelled: "eps-maddpg(0.05)", "eco(time_weight=100)"
  std::string scenario;  // runs.scenario: "paper/tasks"
  std::string layout_path;
};

// The runs of one kind of per-run figure, among those meeting `condition`
// (SQL over runs aliased r, e.g. an EXISTS on a child table): every run the
// filter names (--run); else the first run of each policy and scenario, at
// most limits.max_runs_per_figure, with a note on stderr naming `what` when
// some were left out.
std::vector<FigureRun> figure_runs(const ResultStore& store, const ReportFilter& filter, const FigureLimits& limits,
                                   std::string_view condition, std::string_view what);

// `text` fit for a file name: runs of characters outside [A-Za-z0-9._-]
// become one '-', none at either end ("paper/tasks" -> "paper-tasks").
std::string file_name_part(std::string_view text);
// "<kind>_run<id>_<policy>_<scenario>.svg", each part through file_name_part.
std::string run_figure_name(std::string_view kind, std::string_view run_id, std::string_view policy,
                            std::string_view scenario);
std::string run_figure_name(std::string_view kind, const FigureRun& run);

// One colour per AgvState, shared by the utilisation bars and the Gantt chart.
std::string_view agv_state_colour(AgvState state);

// A legend column (route map, congestion map, Gantt chart), one row each:
// measured before it is drawn, so that the column is as wide as its longest
// entry, and the picture grows to hold it.
enum class LegendSwatch { heading, line, circle, diamond, box };
struct LegendRow {
  LegendSwatch swatch = LegendSwatch::heading;  // heading: bold text, no swatch
  SvgStyle style;                               // of the swatch
  std::string text;
};
struct LegendLook {
  double heading_font_px = 12.0;
  double entry_font_px = 11.0;
  double row_px = 17.0;
  double swatch_px = 22.0;  // from a row's swatch to its text
};
double legend_column_width_px(const std::vector<LegendRow>& rows, const LegendLook& look = {});
// Draws the rows from `corner` in <g id="group_id"> and grows the picture to hold them.
void draw_legend_column(SvgDocument& svg, const std::vector<LegendRow>& rows, SvgPoint corner,
                     std::string_view group_id, const LegendLook& look = {});
// A diamond of "radius" r around c (a deadlock's mark).
void draw_diamond(SvgDocument& svg, SvgPoint c, double r, const SvgStyle& style);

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

// The run_params a policy label is made of, as columns `epsilon` and
// `policy_options` of a query over runs aliased r (NULL where not recorded).
inline constexpr std::string_view kPolicyLabelColumns =
    "(SELECT p.value FROM run_params p WHERE p.run_id = r.run_id AND p.key = 'epsilon') AS epsilon, "
    "(SELECT p.value FROM run_params p WHERE p.run_id = r.run_id AND p.key = 'policy_options') AS policy_options";

// "dstar-lite", or "eps-maddpg(0.05)" for eps-maddpg with its epsilon
// (run_params key epsilon; NULL: none), as agvsim experiment labels its rows;
// a planner run under options off its defaults (run_params policy_options)
// gets them appended as the report views append them, "eco(time_weight=100)",
// so that a figure never pools runs the tables keep apart.
std::string policy_label(const std::string& policy, const Cell& epsilon, const Cell& policy_options);

// One figure file: its name in the output folder and its SVG text.
using Figure = std::pair<std::string, std::string>;

std::vector<Figure> reward_convergence_figure(const ResultStore& store, const ReportFilter& filter);
// Figure 4's companion: tasks completed per greedy evaluation (training_evaluations).
std::vector<Figure> greedy_evaluation_figure(const ResultStore& store, const ReportFilter& filter);
std::vector<Figure> energy_by_goods_figure(const ResultStore& store, const ReportFilter& filter);
std::vector<Figure> route_map_figures(const ResultStore& store, const ReportFilter& filter,
                                      const FigureLimits& limits);
// Waiting time per node and aisle (conflicts.duration_s) on the layout.
std::vector<Figure> congestion_figures(const ResultStore& store, const ReportFilter& filter,
                                       const FigureLimits& limits);
// One row per AGV, its states over time (the trace; agv_states without one).
std::vector<Figure> gantt_figures(const ResultStore& store, const ReportFilter& filter, const FigureLimits& limits);
std::vector<Figure> shift_figures(const ResultStore& store, const ReportFilter& filter,
                                  const FigureLimits& limits);

}  // namespace agvsim::figures
