// The paper's Figure 6 for traced runs: the warehouse with each AGV's route,
// where AGVs got in each other's way (conflicts, deadlocks) and the racks'
// stock at the end.
#include "figure_parts.hpp"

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
#include <map>
#include <optional>
#include <set>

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
  double legend_width_px = 230.0;
  std::size_t max_legend_agvs = 12;
};

constexpr std::string_view kConflictColour = "#D55E00";
constexpr std::string_view kDeadlockColour = "#000000";
// The paper's shelf colours: green has room, yellow holds goods, crimson is full.
constexpr std::string_view kRackEmptyColour = "#2ca02c";
constexpr std::string_view kRackStockedColour = "#F0E442";
constexpr std::string_view kRackFullColour = "#b2182b";

struct TracedRun {
  std::string run_id;
  std::string label;
  std::string layout_path;
};

struct RunMarks {
  std::map<std::int64_t, std::vector<std::string>> routes;  // AGV -> nodes it was placed at or arrived at
  std::vector<std::pair<std::string, std::int64_t>> conflicts;  // node, count
  std::vector<std::pair<std::string, std::int64_t>> deadlocks;
  std::vector<std::pair<std::string, std::int64_t>> rack_fill;  // node, fill at the end
  double full_fill = 0.0;  // what counts as a full slot
};

std::vector<TracedRun> traced_runs(const ResultStore& store, const ReportFilter& filter, const FigureLimits& limits) {
  SqlQuery query{
      "SELECT r.run_id, r.policy, COALESCE(e.value, ''), r.layout FROM runs r "
      "LEFT JOIN run_params e ON e.run_id = r.run_id AND e.key = 'epsilon' "
      "WHERE EXISTS (SELECT 1 FROM events ev WHERE ev.run_id = r.run_id)",
      {}};
  append_run_filter(query, filter, "r");
  query.sql += " ORDER BY r.run_id";
  std::vector<TracedRun> runs;
  std::set<std::string> labels;
  std::size_t left_out = 0;
  for (const auto& row : store.query(query.sql, query.params)) {
    const std::string label = policy_label(row[1], row[2]);
    if (labels.contains(label)) continue;
    labels.insert(label);
    if (runs.size() == limits.max_route_maps) {
      ++left_out;
      continue;
    }
    runs.push_back({row[0], label, row[3]});
  }
  if (left_out > 0) {
    fmt::print(stderr, "note: route maps drawn for the first {} policies; {} more left out\n", runs.size(), left_out);
  }
  return runs;
}

std::vector<std::pair<std::string, std::int64_t>> counted(const ResultStore& store, const std::string& sql,
                                                          const std::string& run_id) {
  std::vector<std::pair<std::string, std::int64_t>> out;
  for (const auto& row : store.query(sql, {run_id})) out.emplace_back(row[0], to_integer(row[1]));
  return out;
}

RunMarks read_marks(const ResultStore& store, const std::string& run_id) {
  RunMarks marks;
  for (const auto& row : store.query("SELECT agv, node FROM events WHERE run_id = ? AND kind IN ('place', 'arrive') "
                                     "AND node IS NOT NULL ORDER BY seq",
                                     {run_id})) {
    auto& route = marks.routes[to_integer(row[0])];
    if (route.empty() || route.back() != row[1]) route.push_back(row[1]);
  }
  marks.conflicts = counted(store, "SELECT node, count(*) FROM conflicts WHERE run_id = ? GROUP BY node", run_id);
  marks.deadlocks = counted(store, "SELECT node, count(*) FROM deadlocks WHERE run_id = ? GROUP BY node", run_id);
  marks.rack_fill = counted(store,
                            "SELECT f.node, f.fill FROM rack_fill f WHERE f.run_id = ?1 AND f.change_index = "
                            "(SELECT max(g.change_index) FROM rack_fill g WHERE g.run_id = ?1 AND g.node = f.node)",
                            run_id);
  // A slot is full at the run's configured capacity; without one, at the
  // most any slot held during the run.
  const auto capacity =
      store.query("SELECT value FROM run_params WHERE run_id = ? AND key = 'stock_default_capacity'", {run_id});
  if (!capacity.empty()) {
    marks.full_fill = to_number(capacity.front()[0]);
  } else {
    const auto most = store.query("SELECT max(fill) FROM rack_fill WHERE run_id = ?", {run_id});
    marks.full_fill = most.empty() ? 0.0 : to_number(most.front()[0]);
  }
  return marks;
}

std::string_view rack_colour(std::int64_t fill, double full_fill) {
  if (fill <= 0) return kRackEmptyColour;
  return static_cast<double>(fill) >= full_fill ? kRackFullColour : kRackStockedColour;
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

void draw_diamond(SvgDocument& svg, SvgPoint c, double r, const SvgStyle& style) {
  const std::array<SvgPoint, 5> corners = {SvgPoint{c.x_px, c.y_px - r}, SvgPoint{c.x_px + r, c.y_px},
                                           SvgPoint{c.x_px, c.y_px + r}, SvgPoint{c.x_px - r, c.y_px},
                                           SvgPoint{c.x_px, c.y_px - r}};
  svg.polyline(corners, style);
}

SvgStyle hot_spot_style(std::string_view colour) {
  auto style = fill_style(colour, colour, 1.5);
  style.opacity = 0.6;
  return style;
}

void draw_overlay(SvgDocument& svg, const Layout& layout, const RunMarks& marks,
                  const std::function<SvgPoint(Point)>& at, SvgPoint legend, const RouteMapLook& look) {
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
                 fill_style(rack_colour(fill, marks.full_fill), "#555555", 0.5));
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
    auto style = stroke_style(chart_colour(i), look.route_width_px);
    style.opacity = look.route_opacity;
    svg.polyline(points, style);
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

  // The legend of what this overlay adds, in its own column.
  const auto heading = text_style(12.0, "#222222", "start", "bold");
  const auto entry = text_style(11.0, "#222222");
  constexpr double kRow = 17.0;
  double y = legend.y_px;
  const double x = legend.x_px;
  svg.begin_group({}, "route-legend");
  svg.text(x, y, fmt::format("AGV routes ({})", marks.routes.size()), heading);
  y += kRow;
  i = 0;
  for (const auto& [agv, nodes] : marks.routes) {
    if (i == look.max_legend_agvs) {
      svg.text(x, y, fmt::format("... and {} more AGVs", marks.routes.size() - i), entry);
      y += kRow;
      break;
    }
    auto style = stroke_style(chart_colour(i), look.route_width_px);
    style.opacity = look.route_opacity;
    svg.line({x, y - 4.0}, {x + 16.0, y - 4.0}, style);
    svg.text(x + 22.0, y, fmt::format("AGV {} ({} stops)", agv, nodes.size()), entry);
    y += kRow;
    ++i;
  }
  y += kRow / 2.0;
  svg.text(x, y, "Hot spots (size: count)", heading);
  y += kRow;
  svg.circle(x + 7.0, y - 4.0, 6.0, hot_spot_style(kConflictColour));
  svg.text(x + 22.0, y,
           fmt::format("conflicts: {}, at most {} at a node", total_of(marks.conflicts), most_of(marks.conflicts)),
           entry);
  y += kRow;
  draw_diamond(svg, {x + 7.0, y - 4.0}, 6.0, hot_spot_style(kDeadlockColour));
  svg.text(x + 22.0, y, fmt::format("deadlocks: {}", total_of(marks.deadlocks)), entry);
  y += kRow;
  if (!marks.rack_fill.empty()) {
    y += kRow / 2.0;
    svg.text(x, y, "Rack stock at the end", heading);
    y += kRow;
    const std::array<std::pair<std::string_view, std::string>, 3> classes = {
        std::pair{kRackEmptyColour, std::string("empty (has room)")},
        std::pair{kRackStockedColour, std::string("holds goods")},
        std::pair{kRackFullColour, fmt::format("full ({:g} units)", marks.full_fill)}};
    for (const auto& [colour, text] : classes) {
      svg.rect(x, y - 10.0, 14.0, 10.0, fill_style(colour, "#555555", 0.5));
      svg.text(x + 22.0, y, text, entry);
      y += kRow;
    }
  }
  svg.end_group();
}

}  // namespace

std::vector<Figure> route_map_figures(const ResultStore& store, const ReportFilter& filter,
                                      const FigureLimits& limits) {
  const RouteMapLook look;
  std::vector<Figure> figures;
  for (const auto& run : traced_runs(store, filter, limits)) {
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
    LayoutMapOptions options;
    options.title = fmt::format("AGV routes of run {} ({}), conflicts and deadlocks (the paper's Figure 6)",
                                run.run_id, run.label);
    LayoutMapOverlay overlay;
    overlay.legend_width_px = look.legend_width_px;
    overlay.draw = [&](SvgDocument& svg, const std::function<SvgPoint(Point)>& at, SvgPoint corner) {
      draw_overlay(svg, layout, marks, at, corner, look);
    };
    figures.emplace_back(fmt::format("fig6_route_map_run{}.svg", run.run_id),
                         render_layout_svg(layout, {}, options, overlay));
  }
  return figures;
}

}  // namespace agvsim::figures
