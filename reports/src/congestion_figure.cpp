// Where a run's AGVs waited for each other: the conflicts table's waiting
// time (duration_s) summed per node and per aisle, drawn on the layout map.
#include "figure_parts.hpp"

#include "agvsim/io/layout_io.hpp"
#include "agvsim/reports/layout_map.hpp"
#include "agvsim/reports/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <string_view>

namespace agvsim::figures {
namespace {

// Waiting time in fixed classes of seconds, not rescaled to the run's worst
// spot: the same colour means the same wait in every run's map, so two
// policies' maps compare. The classes grow about fivefold, since waits
// range from a second at a busy junction to the better part of a shift.
struct WaitClass {
  double below_s;
  std::string_view colour;
  std::string_view label;
};
constexpr std::array<WaitClass, 6> kWaitClasses = {{
    {1.0, "#ffffb2", "under 1 s"},
    {10.0, "#fed976", "1-10 s"},
    {60.0, "#feb24c", "10-60 s"},
    {300.0, "#fd8d3c", "1-5 min"},
    {1800.0, "#f03b20", "5-30 min"},
    {std::numeric_limits<double>::infinity(), "#bd0026", "30 min or more"},
}};

struct CongestionLook {
  double node_radius_m = 0.55;  // larger than a node, so the node's own colour rings it
  double aisle_width_m = 0.5;
  double min_node_radius_px = 4.0;
  double min_aisle_width_px = 3.0;
  double opacity = 0.85;
};

struct WaitAt {
  std::string where;  // node id, or aisle index as text
  double wait_s = 0.0;
  std::int64_t conflicts = 0;
};

struct RunWaits {
  std::vector<WaitAt> nodes;
  std::vector<WaitAt> aisles;
  double total_s = 0.0;
  std::int64_t conflicts = 0;
};

const WaitClass& wait_class(double wait_s) {
  for (const auto& c : kWaitClasses) {
    if (wait_s < c.below_s) return c;
  }
  return kWaitClasses.back();
}

RunWaits read_waits(const ResultStore& store, const std::string& run_id) {
  RunWaits waits;
  // Rows of columns place (a node id or an aisle index), wait_s and conflicts.
  auto read = [&](const std::string& sql) {
    const QueryResult result = store.query_table(sql, {run_id});
    const std::size_t place = result.column("place"), wait_s = result.column("wait_s"),
                      conflicts = result.column("conflicts");
    std::vector<WaitAt> out;
    for (const auto& row : result.rows) {
      out.push_back({cell_text(row[place]), cell_number(row[wait_s]), cell_integer(row[conflicts])});
    }
    return out;
  };
  waits.nodes = read(
      "SELECT node AS place, sum(duration_s) AS wait_s, count(*) AS conflicts FROM conflicts WHERE run_id = ? "
      "GROUP BY node");
  waits.aisles = read(
      "SELECT aisle AS place, sum(duration_s) AS wait_s, count(*) AS conflicts FROM conflicts WHERE run_id = ? "
      "AND aisle IS NOT NULL GROUP BY aisle");
  for (const auto& at : waits.nodes) {
    waits.total_s += at.wait_s;
    waits.conflicts += at.conflicts;
  }
  return waits;
}

const WaitAt* worst_of(const std::vector<WaitAt>& spots) {
  const auto it = std::max_element(spots.begin(), spots.end(),
                                   [](const WaitAt& a, const WaitAt& b) { return a.wait_s < b.wait_s; });
  return it == spots.end() ? nullptr : &*it;
}

std::vector<LegendRow> legend_rows(const Layout& layout, const RunWaits& waits) {
  std::vector<LegendRow> rows;
  rows.push_back({LegendSwatch::heading, {}, "Waiting for other AGVs"});
  rows.push_back({LegendSwatch::heading, {}, "(conflicts.duration_s summed)"});
  for (const auto& c : kWaitClasses) {
    rows.push_back({LegendSwatch::box, fill_style(c.colour, "#555555", 0.5), std::string(c.label)});
  }
  rows.push_back({LegendSwatch::heading, {}, "This run"});
  rows.push_back({LegendSwatch::circle, fill_style("#ffffff", "#555555", 1.0),
                  fmt::format("{} conflicts, {:.1f} s waited", waits.conflicts, waits.total_s)});
  if (const WaitAt* worst = worst_of(waits.nodes)) {
    rows.push_back({LegendSwatch::circle, fill_style(wait_class(worst->wait_s).colour, "#555555", 1.0),
                    fmt::format("node {}: {:.1f} s (the most)", worst->where, worst->wait_s)});
  }
  if (const WaitAt* worst = worst_of(waits.aisles)) {
    const auto aisle = static_cast<std::size_t>(cell_integer(worst->where));
    const std::string name = aisle < layout.aisle_count()
                                 ? fmt::format("{}-{}", layout.node(layout.aisles()[aisle].from).id,
                                               layout.node(layout.aisles()[aisle].to).id)
                                 : worst->where;
    rows.push_back({LegendSwatch::line, stroke_style(wait_class(worst->wait_s).colour, 5.0),
                    fmt::format("aisle {}: {:.1f} s (the most)", name, worst->wait_s)});
  }
  return rows;
}

void draw_waits(SvgDocument& svg, const Layout& layout, const RunWaits& waits,
                const std::function<SvgPoint(Point)>& at, const CongestionLook& look) {
  const double px_per_m = std::abs(at({1.0, 0.0}).x_px - at({0.0, 0.0}).x_px);
  svg.begin_group({}, "congestion-aisles");
  for (const auto& spot : waits.aisles) {
    const auto aisle = static_cast<std::size_t>(cell_integer(spot.where));
    if (aisle >= layout.aisle_count()) continue;  // a store of another layout version
    const auto& a = layout.aisles()[aisle];
    auto style = stroke_style(wait_class(spot.wait_s).colour,
                              std::max(look.min_aisle_width_px, look.aisle_width_m * px_per_m));
    style.opacity = look.opacity;
    svg.line(at(layout.node(a.from).position), at(layout.node(a.to).position), style);
  }
  svg.end_group();
  svg.begin_group(stroke_style("#555555", 0.5), "congestion-nodes");
  const double r = std::max(look.min_node_radius_px, look.node_radius_m * px_per_m);
  for (const auto& spot : waits.nodes) {
    const auto n = layout.find(spot.where);
    if (!n) continue;
    const auto p = at(layout.node(*n).position);
    auto style = fill_style(wait_class(spot.wait_s).colour);
    style.opacity = look.opacity;
    svg.circle(p.x_px, p.y_px, r, style);
  }
  svg.end_group();
}

}  // namespace

std::vector<Figure> congestion_figures(const ResultStore& store, const ReportFilter& filter,
                                       const FigureLimits& limits) {
  const CongestionLook look;
  std::vector<Figure> figures;
  for (const auto& run : figure_runs(store, filter, limits,
                                     "EXISTS (SELECT 1 FROM conflicts c WHERE c.run_id = r.run_id)",
                                     "congestion maps")) {
    Layout layout;
    try {
      layout = load_layout(run.layout_path);  // as stored: relative to the current directory
    } catch (const std::exception& e) {
      fmt::print(stderr, "note: no congestion map for run {}: its layout {} cannot be loaded ({})\n", run.run_id,
                 run.layout_path, e.what());
      continue;
    }
    const RunWaits waits = read_waits(store, run.run_id);
    const auto rows = legend_rows(layout, waits);
    LayoutMapOptions options;
    options.title = fmt::format("Where AGVs waited for each other, run {} ({}, {})", run.run_id, run.policy,
                                run.scenario);
    LayoutMapOverlay overlay;
    overlay.legend_width_px = legend_column_width_px(rows);
    overlay.draw = [&](SvgDocument& svg, const std::function<SvgPoint(Point)>& at, SvgPoint corner) {
      draw_waits(svg, layout, waits, at, look);
      draw_legend_column(svg, rows, corner, "congestion-legend");
    };
    figures.emplace_back(run_figure_name("congestion", run), render_layout_svg(layout, {}, options, overlay));
  }
  return figures;
}

}  // namespace agvsim::figures
