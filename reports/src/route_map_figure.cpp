// The paper's Figure 6 for traced runs: the warehouse with each AGV's route,
// where AGVs got in each other's way (conflicts, deadlocks) and the racks'
// stock at the end.
#include "figure_parts.hpp"

#include "agvsim/core/rack_stock.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/reports/chart.hpp"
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
#include <map>
#include <optional>

namespace agvsim::figures {
namespace {

struct RouteMapLook {
  double route_width_px = 3.0;
  double route_opacity = 0.55;  // overlapping routes stay visible through each other
  // Routes on the same aisles are spread apart by this much per AGV, so
  // that one AGV's line does not hide another's.
  double route_spread_px = 1.2;
  double min_marker_px = 4.0;  // radius of a hot spot seen once
  double max_marker_px = 14.0;  // radius of the run's worst hot spot
  double rack_square_m = 0.9;
};

constexpr std::string_view kConflictColour = "#D55E00";
constexpr std::string_view kDeadlockColour = "#000000";

// Rack stock as a share of the slot's capacity, in fixed classes: the same
// fill has the same colour in every run's map, so two maps compare. Light
// is empty, dark is full (a sequential scale, after ColorBrewer YlOrBr).
struct StockClass {
  double up_to_share;  // the class holds fills above the previous class's share, up to this one
  std::string_view colour;
  std::string_view label;
};
constexpr std::array<StockClass, 6> kStockClasses = {{
    {0.0, "#ffffff", "empty"},
    {0.25, "#fee391", "up to 25 % of capacity"},
    {0.5, "#fec44f", "25-50 %"},
    {0.75, "#fe9929", "50-75 %"},
    {1.0, "#d95f0e", "over 75 %, not full"},  // a full slot is caught first
    {std::numeric_limits<double>::infinity(), "#b2182b", "full"},
}};

struct RunMarks {
  std::map<std::int64_t, std::vector<std::string>> routes;  // AGV -> nodes it was placed at or arrived at
  std::vector<std::pair<std::string, std::int64_t>> conflicts;  // node, count
  std::vector<std::pair<std::string, std::int64_t>> deadlocks;
  std::vector<std::pair<std::string, std::int64_t>> rack_fill;  // node, fill at the end
  double capacity = 0.0;  // units of a full slot
};

// The rows of `sql`, columns node and n, for the run `run_id`.
std::vector<std::pair<std::string, std::int64_t>> counted(const ResultStore& store, const std::string& sql,
                                                          const std::string& run_id) {
  const QueryResult result = store.query_table(sql, {run_id});
  const std::size_t node = result.column("node"), n = result.column("n");
  std::vector<std::pair<std::string, std::int64_t>> out;
  for (const auto& row : result.rows) out.emplace_back(cell_text(row[node]), cell_integer(row[n]));
  return out;
}

RunMarks read_marks(const ResultStore& store, const std::string& run_id) {
  RunMarks marks;
  const QueryResult visits =
      store.query_table("SELECT agv, node FROM events WHERE run_id = ? AND kind IN ('place', 'arrive') "
                        "AND node IS NOT NULL ORDER BY seq",
                        {run_id});
  const std::size_t agv = visits.column("agv"), node = visits.column("node");
  for (const auto& row : visits.rows) {
    auto& route = marks.routes[cell_integer(row[agv])];
    const std::string at = cell_text(row[node]);
    if (route.empty() || route.back() != at) route.push_back(at);
  }
  marks.conflicts =
      counted(store, "SELECT node, count(*) AS n FROM conflicts WHERE run_id = ? GROUP BY node", run_id);
  marks.deadlocks =
      counted(store, "SELECT node, count(*) AS n FROM deadlocks WHERE run_id = ? GROUP BY node", run_id);
  marks.rack_fill = counted(store,
                            "SELECT f.node, f.fill AS n FROM rack_fill f WHERE f.run_id = ?1 AND f.change_index = "
                            "(SELECT max(g.change_index) FROM rack_fill g WHERE g.run_id = ?1 AND g.node = f.node)",
                            run_id);
  // A slot is full at the run's configured capacity; a run that did not
  // record it ran with the engine's default. Never the most the run held:
  // that would rescale every map to its own run.
  const QueryResult capacity = store.query_table(
      "SELECT value FROM run_params WHERE run_id = ? AND key = 'stock_default_capacity'", {run_id});
  marks.capacity = capacity.rows.empty() ? static_cast<double>(RackStockConfig{}.default_capacity)
                                         : cell_number(capacity.rows.front()[capacity.column("value")]);
  return marks;
}

const StockClass& stock_class(std::int64_t fill, double capacity) {
  if (fill <= 0) return kStockClasses.front();
  const double share = capacity > 0.0 ? static_cast<double>(fill) / capacity : 1.0;
  if (share >= 1.0) return kStockClasses.back();
  for (const auto& c : kStockClasses) {
    if (share <= c.up_to_share) return c;
  }
  return kStockClasses.back();
}

// A colour per AGV while the palette has enough distinct ones; beyond that
// AGVs with neighbouring numbers share a colour, and the legend names each group.
struct RouteColours {
  std::size_t agvs_per_colour = 1;
  std::size_t group_of(std::size_t position) const { return position / agvs_per_colour; }
  std::string_view colour(std::size_t position) const { return chart_colour(group_of(position)); }
};

RouteColours route_colours(std::size_t agvs) {
  return {std::max<std::size_t>(1, (agvs + kChartPaletteSize - 1) / kChartPaletteSize)};
}

double marker_radius(std::int64_t count, std::int64_t most, const RouteMapLook& look) {
  const double share = most > 0 ? std::sqrt(static_cast<double>(count) / static_cast<double>(most)) : 0.0;
  return look.min_marker_px + (look.max_marker_px - look.min_marker_px) * share;
}

std::int64_t most_of(const std::vector<std::pair<std::string, std::int64_t>>& counts) {
  std::int64_t most = 0;
  for (const auto& [node, n] : counts) most = std::max(most, n);
  return most;
}

std::int64_t total_of(const std::vector<std::pair<std::string, std::int64_t>>& counts) {
  std::int64_t total = 0;
  for (const auto& [node, n] : counts) total += n;
  return total;
}

SvgStyle hot_spot_style(std::string_view colour) {
  auto style = fill_style(colour, colour, 1.5);
  style.opacity = 0.6;
  return style;
}

SvgStyle route_style(std::string_view colour, const RouteMapLook& look) {
  auto style = stroke_style(colour, look.route_width_px);
  style.opacity = look.route_opacity;
  return style;
}

std::vector<LegendRow> legend_rows(const RunMarks& marks, const RouteColours& colours, const RouteMapLook& look) {
  std::vector<LegendRow> rows;
  rows.push_back({LegendSwatch::heading, {},
                  colours.agvs_per_colour == 1
                      ? fmt::format("AGV routes ({})", marks.routes.size())
                      : fmt::format("AGV routes ({}, up to {} per colour)", marks.routes.size(),
                                    colours.agvs_per_colour)});
  std::vector<std::int64_t> agvs;
  for (const auto& [agv, nodes] : marks.routes) agvs.push_back(agv);
  for (std::size_t first = 0; first < agvs.size(); first += colours.agvs_per_colour) {
    const std::size_t last = std::min(agvs.size(), first + colours.agvs_per_colour) - 1;
    const std::string text =
        first == last ? fmt::format("AGV {} ({} stops)", agvs[first], marks.routes.at(agvs[first]).size())
                      : fmt::format("AGVs {}-{} ({} AGVs)", agvs[first], agvs[last], last - first + 1);
    rows.push_back({LegendSwatch::line, route_style(colours.colour(first), look), text});
  }
  rows.push_back({LegendSwatch::heading, {}, "Hot spots (size: count)"});
  rows.push_back({LegendSwatch::circle, hot_spot_style(kConflictColour),
                  fmt::format("conflicts: {}, at most {} at a node", total_of(marks.conflicts),
                              most_of(marks.conflicts))});
  rows.push_back({LegendSwatch::diamond, hot_spot_style(kDeadlockColour),
                  fmt::format("deadlocks: {}", total_of(marks.deadlocks))});
  if (!marks.rack_fill.empty()) {
    rows.push_back({LegendSwatch::heading, {}, fmt::format("Rack stock at the end (capacity {:g})", marks.capacity)});
    for (const auto& c : kStockClasses) {
      const std::string text =
          &c == &kStockClasses.back() ? fmt::format("full ({:g} units or more)", marks.capacity) : std::string(c.label);
      rows.push_back({LegendSwatch::box, fill_style(c.colour, "#555555", 0.5), text});
    }
  }
  return rows;
}

void draw_overlay(SvgDocument& svg, const Layout& layout, const RunMarks& marks, const RouteColours& colours,
                  const std::function<SvgPoint(Point)>& at, const RouteMapLook& look) {
  auto where = [&](const std::string& id) -> std::optional<SvgPoint> {
    const auto n = layout.find(id);
    if (!n) return std::nullopt;
    return at(layout.node(*n).position);
  };
  // Rack stock under the routes: it is the background the routes run through.
  if (!marks.rack_fill.empty()) {
    const double side = std::abs(at({look.rack_square_m, 0.0}).x_px - at({0.0, 0.0}).x_px);
    svg.begin_group({}, "rack-stock");
    for (const auto& [node, fill] : marks.rack_fill) {
      if (const auto p = where(node)) {
        svg.rect(p->x_px - side / 2.0, p->y_px - side / 2.0, side, side,
                 fill_style(stock_class(fill, marks.capacity).colour, "#555555", 0.5));
      }
    }
    svg.end_group();
  }
  svg.begin_group(fill_style("none"), "routes");
  const double middle = (static_cast<double>(marks.routes.size()) - 1.0) / 2.0;
  std::size_t i = 0;
  for (const auto& [agv, nodes] : marks.routes) {
    const double offset = (static_cast<double>(i) - middle) * look.route_spread_px;
    std::vector<SvgPoint> points;
    for (const auto& id : nodes) {
      if (const auto p = where(id)) points.push_back({p->x_px + offset, p->y_px + offset});
    }
    svg.polyline(points, route_style(colours.colour(i), look));
    ++i;
  }
  svg.end_group();
  auto hot_spots = [&](const auto& counts, std::string_view colour, std::string_view id, bool diamond) {
    const auto most = most_of(counts);
    svg.begin_group({}, id);
    for (const auto& [node, count] : counts) {
      const auto p = where(node);
      if (!p) continue;
      const double r = marker_radius(count, most, look);
      if (diamond) {
        draw_diamond(svg, *p, r, hot_spot_style(colour));
      } else {
        svg.circle(p->x_px, p->y_px, r, hot_spot_style(colour));
      }
    }
    svg.end_group();
  };
  hot_spots(marks.conflicts, kConflictColour, "conflicts", false);
  hot_spots(marks.deadlocks, kDeadlockColour, "deadlocks", true);
}

}  // namespace

std::vector<Figure> route_map_figures(const ResultStore& store, const ReportFilter& filter,
                                      const FigureLimits& limits) {
  const RouteMapLook look;
  std::vector<Figure> figures;
  for (const auto& run : figure_runs(store, filter, limits,
                                     "EXISTS (SELECT 1 FROM events ev WHERE ev.run_id = r.run_id)", "route maps")) {
    Layout layout;
    try {
      // As stored: relative paths are taken from the current directory.
      layout = load_layout(run.layout_path);
    } catch (const std::exception& e) {
      fmt::print(stderr, "note: no route map for run {}: its layout {} cannot be loaded ({})\n", run.run_id,
                 run.layout_path, e.what());
      continue;
    }
    const RunMarks marks = read_marks(store, run.run_id);
    const RouteColours colours = route_colours(marks.routes.size());
    const auto rows = legend_rows(marks, colours, look);
    LayoutMapOptions options;
    options.title = fmt::format("AGV routes of run {} ({}, {}), conflicts and deadlocks (the paper's Figure 6)",
                                run.run_id, run.policy, run.scenario);
    LayoutMapOverlay overlay;
    overlay.legend_width_px = legend_column_width_px(rows);
    overlay.draw = [&](SvgDocument& svg, const std::function<SvgPoint(Point)>& at, SvgPoint corner) {
      draw_overlay(svg, layout, marks, colours, at, look);
      draw_legend_column(svg, rows, corner, "route-legend");
    };
    figures.emplace_back(run_figure_name("fig6_route_map", run), render_layout_svg(layout, {}, options, overlay));
  }
  return figures;
}

}  // namespace agvsim::figures
