#include "agvsim/reports/figures.hpp"

#include "figure_parts.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <utility>

namespace agvsim {
namespace figures {
namespace {

// One colour per AgvState, in enum order: driving in blues, work in green,
// trouble in warm colours, rest in greys (Okabe-Ito plus two greys).
constexpr std::array<std::string_view, kAgvStateCount> kStateColours = {
    "#56B4E9",  // moving
    "#0072B2",  // loaded
    "#009E73",  // servicing
    "#D55E00",  // blocked
    "#E69F00",  // halted
    "#F0E442",  // idle
    "#bbbbbb",  // parked
    "#CC79A7",  // charging
    "#000000",  // broken
    "#777777",  // flat
};

}  // namespace

std::vector<FigureRun> figure_runs(const ResultStore& store, const ReportFilter& filter, const FigureLimits& limits,
                                   std::string_view condition, std::string_view what) {
  SqlQuery query{fmt::format("SELECT r.run_id, r.policy, {}, r.scenario, "
                             "COALESCE(r.scenario_key, r.scenario) AS scenario_id, r.layout FROM runs r WHERE {}",
                             kPolicyLabelColumns, condition),
                 {}};
  append_run_filter(query, filter, "r");
  query.sql += " ORDER BY r.run_id";
  const bool named = !filter.runs.empty();
  std::vector<FigureRun> runs;
  std::set<std::pair<std::string, std::string>> seen;  // policy label, scenario id
  std::size_t left_out = 0;
  const QueryResult result = store.query_table(query.sql, query.params);
  for (const NamedRow& row : named_rows(result)) {
    FigureRun run{cell_text(row["run_id"]),
                  policy_label(cell_text(row["policy"]), row["epsilon"], row["policy_options"]),
                  cell_text(row["scenario"]), cell_text(row["layout"])};
    if (!named) {
      if (!seen.emplace(run.policy, cell_text(row["scenario_id"])).second) continue;
      if (runs.size() == limits.max_runs_per_figure) {
        ++left_out;
        continue;
      }
    }
    runs.push_back(std::move(run));
  }
  if (left_out > 0) {
    fmt::print(stderr, "note: {} drawn for the first {} policies and scenarios; {} more left out (name them with --run)\n",
               what, runs.size(), left_out);
  }
  return runs;
}

std::string file_name_part(std::string_view text) {
  std::string out;
  bool pending_dash = false;
  for (const char c : text) {
    const bool kept = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '_' || c == '-';
    if (!kept) {
      pending_dash = true;
      continue;
    }
    if (pending_dash && !out.empty()) out += '-';
    pending_dash = false;
    out += c;
  }
  // "." or ".." alone would name a folder, not a file.
  if (out.find_first_not_of('.') == std::string::npos) out = "unnamed";
  return out;
}

std::string run_figure_name(std::string_view kind, std::string_view run_id, std::string_view policy,
                            std::string_view scenario) {
  return fmt::format("{}_run{}_{}_{}.svg", kind, file_name_part(run_id), file_name_part(policy),
                     file_name_part(scenario));
}

std::string run_figure_name(std::string_view kind, const FigureRun& run) {
  return run_figure_name(kind, run.run_id, run.policy, run.scenario);
}

std::string_view agv_state_colour(AgvState state) { return kStateColours.at(static_cast<std::size_t>(state)); }

void append_run_filter(SqlQuery& query, const ReportFilter& filter, const std::string& runs_alias) {
  const SqlFilter f = run_filter(filter, runs_alias + ".");
  query.sql += " AND " + f.sql;
  query.params.insert(query.params.end(), f.params.begin(), f.params.end());
}

void append_training_filter(SqlQuery& query, const ReportFilter& filter, const std::string& training_alias) {
  const SqlFilter f = training_filter(filter, training_alias + ".policy", training_alias + ".id");
  query.sql += " AND " + f.sql;
  query.params.insert(query.params.end(), f.params.begin(), f.params.end());
}

std::string policy_label(const std::string& policy, const Cell& epsilon, const Cell& policy_options) {
  std::string label = policy == "eps-maddpg" && epsilon ? fmt::format("{}({})", policy, *epsilon) : policy;
  if (policy_options) label += fmt::format("({})", *policy_options);
  return label;
}

}  // namespace figures

bool draws_run_figures(const ReportFilter& filter, const FigureOptions& options) {
  return options.run_figures || !filter.runs.empty();
}

std::vector<std::string> write_report_figures(const ResultStore& store, const ReportFilter& filter,
                                              const std::string& out_dir, const FigureOptions& options) {
  const figures::FigureLimits limits;
  std::vector<figures::Figure> all;
  auto add = [&all](std::vector<figures::Figure> part) {
    all.insert(all.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  };
  add(figures::reward_convergence_figure(store, filter));
  add(figures::greedy_evaluation_figure(store, filter));
  add(figures::energy_by_goods_figure(store, filter));
  if (draws_run_figures(filter, options)) {
    add(figures::route_map_figures(store, filter, limits));
    add(figures::congestion_figures(store, filter, limits));
    add(figures::gantt_figures(store, filter, limits));
    add(figures::shift_figures(store, filter, limits));
  }
  std::filesystem::create_directories(out_dir);
  std::vector<std::string> written;
  for (const auto& [name, svg] : all) {
    const std::string path = (std::filesystem::path(out_dir) / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << svg;
    out.close();
    if (!out) throw std::runtime_error(fmt::format("{}: could not write the figure", path));
    written.push_back(path);
  }
  return written;
}

}  // namespace agvsim
