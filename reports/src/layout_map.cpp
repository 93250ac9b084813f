#include "agvsim/reports/layout_map.hpp"

#include "agvsim/reports/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

// Colour-blind-safe-ish palette (Tableau 10), one per NodeKind in enum order.
constexpr std::array<std::string_view, kNodeKindCount> kNodeColours = {
    "#9e9e9e",  // waypoint
    "#1f77b4",  // rack
    "#ff7f0e",  // halt
    "#9467bd",  // park
    "#2ca02c",  // door
    "#e6b800",  // charger
    "#d62728",  // repair
};
constexpr std::string_view kLoadColour = "#d81b60";
constexpr std::string_view kUnloadColour = "#1a237e";
constexpr std::string_view kNarrowAisleColour = "#8a8a8a";
constexpr std::string_view kWideAisleColour = "#90c2ee";
constexpr std::string_view kOneWayColour = "#1565c0";

struct ObstacleLook {
  std::string_view fill;
  std::string_view stroke;
};

ObstacleLook obstacle_look(std::string_view kind) {
  if (kind == "rack") return {"#e8d2b0", "#a07850"};
  if (kind == "office") return {"#dfe6ea", "#6b7f8a"};
  return {"#b0b0b0", "#555555"};
}

struct MapFrame {
  double px_per_m;
  double origin_x_px;
  double origin_y_px;
  double height_m;
  SvgPoint at(Point p) const {
    return {origin_x_px + p.x_m * px_per_m, origin_y_px + (height_m - p.y_m) * px_per_m};
  }
};

// Task ids at each endpoint node, loads and unloads apart.
struct TaskMarks {
  std::map<NodeIndex, std::vector<std::string>> loads;
  std::map<NodeIndex, std::vector<std::string>> unloads;
};

TaskMarks collect_task_marks(std::span<const Task> tasks) {
  TaskMarks marks;
  for (const auto& task : tasks) {
    for (const auto n : task.load_nodes) marks.loads[n].push_back(task.id);
    for (const auto n : task.unload_nodes) marks.unloads[n].push_back(task.id);
  }
  return marks;
}

// "T07" for one task, "T07,T08" for two, "T01-T12" for a run of numeric ids,
// "12 tasks" otherwise: a ring label must stay short.
std::string task_label(const std::vector<std::string>& ids) {
  constexpr std::size_t kListedIds = 2;
  if (ids.size() <= kListedIds) {
    std::string out;
    for (const auto& id : ids) out += (out.empty() ? "T" : ",T") + id;
    return out;
  }
  std::vector<long> numbers;
  for (const auto& id : ids) {
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos || id.size() > 9) break;
    numbers.push_back(std::stol(id));
  }
  if (numbers.size() == ids.size()) {
    std::vector<std::size_t> order(ids.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return numbers[a] < numbers[b]; });
    bool run = true;
    for (std::size_t i = 1; i < order.size(); ++i) run = run && numbers[order[i]] == numbers[order[i - 1]] + 1;
    if (run) return fmt::format("T{}-T{}", ids[order.front()], ids[order.back()]);
  }
  return fmt::format("{} tasks", ids.size());
}

// Where a node's id goes: away from its aisles, so it covers neither the
// aisle nor a neighbour. Spur ends (parks, doors, chargers) get it beyond the
// spur when it points north; others beside, on the side without a branch.
struct LabelPlace {
  double dx_px;
  double dy_px;
  std::string_view anchor;
};

LabelPlace label_place(const Layout& layout, NodeIndex n, double r_px, double font_px) {
  std::set<NodeIndex> neighbours;
  for (const auto& arc : layout.arcs_from(n)) neighbours.insert(arc.to);
  for (const auto& arc : layout.arcs_into(n)) neighbours.insert(arc.to);
  const auto here = layout.node(n).position;
  double sum_dx = 0.0, sum_dy = 0.0;
  for (const auto m : neighbours) {
    const auto there = layout.node(m).position;
    const double d = std::max(distance_m(here, there), 1e-9);
    sum_dx += (there.x_m - here.x_m) / d;
    sum_dy += (there.y_m - here.y_m) / d;
  }
  const LabelPlace right{r_px + 1.0, font_px / 3.0, "start"};
  const LabelPlace left{-r_px - 1.0, font_px / 3.0, "end"};
  constexpr double kSideways = 0.3;  // a side branch tilts the sum by about 1
  if (neighbours.size() == 1 && sum_dy < -std::abs(sum_dx)) {
    // Spur end north of its aisle (a park row): the id sits centred above it,
    // where neighbouring spurs leave room.
    return LabelPlace{0.0, -r_px - 2.0, "middle"};
  }
  return sum_dx > kSideways ? left : right;
}

void draw_outline_and_ticks(SvgDocument& svg, const MapFrame& frame, Outline outline,
                            const LayoutMapOptions& options) {
  const auto top_left = frame.at({0.0, outline.height_m});
  svg.rect(top_left.x_px, top_left.y_px, outline.width_m * frame.px_per_m,
           outline.height_m * frame.px_per_m, fill_style("#ffffff", "#222222", 2.0));
  const auto tick_text = text_style(9.0, "#666666", "middle");
  const auto tick = stroke_style("#666666", 1.0);
  if (options.tick_spacing_m <= 0.0) return;
  for (double x = 0.0; x <= outline.width_m + 1e-9; x += options.tick_spacing_m) {
    const auto p = frame.at({x, 0.0});
    svg.line(p, {p.x_px, p.y_px + 5.0}, tick);
    svg.text(p.x_px, p.y_px + 15.0, fmt::format("{:g}", x), tick_text);
  }
  SvgTextStyle left_text = tick_text;
  left_text.anchor = "end";
  for (double y = 0.0; y <= outline.height_m + 1e-9; y += options.tick_spacing_m) {
    const auto p = frame.at({0.0, y});
    svg.line(p, {p.x_px - 5.0, p.y_px}, tick);
    svg.text(p.x_px - 7.0, p.y_px + 3.0, fmt::format("{:g}", y), left_text);
  }
  const auto corner = frame.at({outline.width_m, 0.0});
  constexpr std::string_view kUnitNote = "x, y in metres (north up)";
  SvgTextStyle unit = tick_text;
  // Under the map's right corner; a map narrower than the note starts it at
  // the left corner instead, so that it does not run off the picture.
  const bool fits = estimated_text_width_px(kUnitNote, unit.font_size_px) <= outline.width_m * frame.px_per_m;
  unit.anchor = fits ? "end" : "start";
  svg.text(fits ? corner.x_px : frame.at({0.0, 0.0}).x_px, corner.y_px + 27.0, kUnitNote, unit);
}

void draw_obstacles(SvgDocument& svg, const Layout& layout, const MapFrame& frame) {
  svg.begin_group({}, "obstacles");
  for (const auto& o : layout.obstacles()) {
    const auto look = obstacle_look(o.kind);
    const auto top_left = frame.at({o.x_m, o.y_m + o.height_m});
    const double w = o.width_m * frame.px_per_m, h = o.height_m * frame.px_per_m;
    svg.rect(top_left.x_px, top_left.y_px, w, h,
             fill_style(look.fill, look.stroke, 1.0));
    // Long thin racks read better with the id running along them.
    const bool tall = h > w;
    const double font = std::clamp(std::min(w, h) * 0.4, 5.0, 11.0);
    const double cx = top_left.x_px + w / 2.0, cy = top_left.y_px + h / 2.0;
    auto label = text_style(font, look.stroke, "middle");
    if (tall) {
      label.rotate_deg = -90.0;
      svg.text(cx + font / 3.0, cy, o.id, label);
    } else {
      svg.text(cx, cy + font / 3.0, o.id, label);
    }
  }
  svg.end_group();
}

void draw_aisles(SvgDocument& svg, const Layout& layout, const MapFrame& frame) {
  const double narrow_px = std::max(1.0, 0.12 * frame.px_per_m);
  const double wide_px = std::max(2.0, 0.7 * frame.px_per_m);
  svg.begin_group({}, "aisles");
  // Wide first so that narrow and one-way strokes stay visible on top.
  for (const bool wide : {true, false}) {
    for (const auto& aisle : layout.aisles()) {
      if ((aisle.lanes > 1) != wide) continue;
      const auto a = frame.at(layout.node(aisle.from).position);
      const auto b = frame.at(layout.node(aisle.to).position);
      const auto style = wide ? stroke_style(kWideAisleColour, wide_px)
                              : stroke_style(kNarrowAisleColour, narrow_px);
      if (wide || aisle.direction != AisleDirection::forward) svg.line(a, b, style);
      if (aisle.direction == AisleDirection::forward) {
        // A thin directed line on top; marker-mid puts the arrow half-way,
        // where it does not hide a node.
        auto arrow = stroke_style(kOneWayColour, std::max(narrow_px, 1.5));
        arrow.marker_mid = "one-way";
        const std::array<SvgPoint, 3> points = {
            a, SvgPoint{(a.x_px + b.x_px) / 2.0, (a.y_px + b.y_px) / 2.0}, b};
        svg.polyline(points, arrow);
      }
    }
  }
  svg.end_group();
}

void draw_nodes(SvgDocument& svg, const Layout& layout, const MapFrame& frame,
                const LayoutMapOptions& options) {
  const double r = options.node_radius_m * frame.px_per_m;
  svg.begin_group(stroke_style("#ffffff", 0.6), "nodes");
  for (const auto& node : layout.nodes()) {
    const auto p = frame.at(node.position);
    svg.circle(p.x_px, p.y_px, r,
               fill_style(kNodeColours.at(static_cast<std::size_t>(node.kind))));
  }
  svg.end_group();
}

void draw_node_labels(SvgDocument& svg, const Layout& layout, const MapFrame& frame,
                      const LayoutMapOptions& options) {
  if (layout.node_count() > options.max_labelled_nodes) return;
  const double r = options.node_radius_m * frame.px_per_m + 1.5;
  auto label = text_style(options.label_font_m * frame.px_per_m, "#333333");
  label.halo = "#ffffff";
  svg.begin_group({}, "labels");
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const auto& node = layout.node(n);
    if (node.kind == NodeKind::waypoint && !options.label_waypoints) continue;
    const auto p = frame.at(node.position);
    if (node.kind == NodeKind::rack && !node.aliases.empty()) {
      // A rack node between two faces (B05 with alias C05): one code per side.
      label.anchor = "end";
      svg.text(p.x_px - r - 1.0, p.y_px + label.font_size_px / 3.0, node.id, label);
      label.anchor = "start";
      svg.text(p.x_px + r + 1.0, p.y_px + label.font_size_px / 3.0, node.aliases.front(), label);
      continue;
    }
    const auto place = label_place(layout, n, r, label.font_size_px);
    label.anchor = place.anchor;
    svg.text(p.x_px + place.dx_px, p.y_px + place.dy_px, node.id, label);
  }
  svg.end_group();
}

void draw_task_marks(SvgDocument& svg, const Layout& layout, const MapFrame& frame,
                     const TaskMarks& marks, const LayoutMapOptions& options) {
  if (marks.loads.empty() && marks.unloads.empty()) return;
  const double r = options.node_radius_m * frame.px_per_m;
  svg.begin_group(fill_style("none", {}, 1.6), "tasks");
  const double font = std::max(6.0, options.label_font_m * frame.px_per_m * 1.15);
  auto draw = [&](const std::map<NodeIndex, std::vector<std::string>>& by_node, double ring_px,
                  std::string_view colour, double label_dy_px) {
    for (const auto& [n, ids] : by_node) {
      const auto p = frame.at(layout.node(n).position);
      svg.circle(p.x_px, p.y_px, ring_px, stroke_style(colour, 0.0));
      auto label = text_style(font, colour, "end", "bold");
      label.halo = "#ffffff";
      svg.text(p.x_px - ring_px * 0.7, p.y_px + label_dy_px, task_label(ids), label);
    }
  };
  // Unload rings outside load rings: a door can be both.
  // Labels sit diagonally up-left (loads) and down-left (unloads), clear of
  // the node id beside the node and of the neighbours above and below.
  draw(marks.loads, r + 2.0, kLoadColour, -(r + 2.0) * 0.7);
  draw(marks.unloads, r + 4.0, kUnloadColour, (r + 4.0) * 0.7 + font * 0.7);
  svg.end_group();
}

// Returns the baseline of its last row.
double draw_legend(SvgDocument& svg, const Layout& layout, double x_px, double y_px, bool with_tasks) {
  const auto heading = text_style(12.0, "#222222", "start", "bold");
  const auto entry = text_style(11.0, "#222222");
  constexpr double kRow = 17.0;
  svg.begin_group({}, "legend");
  svg.text(x_px, y_px, "Nodes", heading);
  y_px += kRow;
  for (int k = 0; k < kNodeKindCount; ++k) {
    const auto kind = static_cast<NodeKind>(k);
    const auto count = layout.nodes_of_kind(kind).size();
    if (count == 0) continue;
    svg.circle(x_px + 6.0, y_px - 4.0, 5.0, fill_style(kNodeColours.at(static_cast<std::size_t>(k))));
    svg.text(x_px + 18.0, y_px, fmt::format("{} ({})", to_string(kind), count), entry);
    y_px += kRow;
  }
  y_px += kRow / 2.0;
  svg.text(x_px, y_px, "Aisles", heading);
  y_px += kRow;
  const auto swatch = [&](const SvgStyle& style, std::string_view name) {
    const std::array<SvgPoint, 3> points = {SvgPoint{x_px, y_px - 4.0}, SvgPoint{x_px + 7.0, y_px - 4.0},
                                            SvgPoint{x_px + 14.0, y_px - 4.0}};
    svg.polyline(points, style);
    svg.text(x_px + 18.0, y_px, name, entry);
    y_px += kRow;
  };
  swatch(stroke_style(kNarrowAisleColour, 1.5), "narrow (1 lane)");
  swatch(stroke_style(kWideAisleColour, 6.0), "wide (2+ lanes)");
  auto one_way = stroke_style(kOneWayColour, 1.5);
  one_way.marker_mid = "one-way";
  swatch(one_way, "one-way");
  std::set<std::string> kinds;
  for (const auto& o : layout.obstacles()) kinds.insert(o.kind);
  if (!kinds.empty()) {
    y_px += kRow / 2.0;
    svg.text(x_px, y_px, "Obstacles", heading);
    y_px += kRow;
    for (const auto& kind : kinds) {
      const auto look = obstacle_look(kind);
      svg.rect(x_px, y_px - 10.0, 14.0, 10.0,
               fill_style(look.fill, look.stroke, 1.0));
      svg.text(x_px + 18.0, y_px, kind, entry);
      y_px += kRow;
    }
  }
  if (with_tasks) {
    y_px += kRow / 2.0;
    svg.text(x_px, y_px, "Tasks", heading);
    y_px += kRow;
    svg.circle(x_px + 6.0, y_px - 4.0, 6.0, fill_style("none", kLoadColour, 1.6));
    svg.text(x_px + 18.0, y_px, "load (T = task id)", entry);
    y_px += kRow;
    svg.circle(x_px + 6.0, y_px - 4.0, 6.0, fill_style("none", kUnloadColour, 1.6));
    svg.text(x_px + 18.0, y_px, "unload", entry);
    y_px += kRow;
  }
  svg.end_group();
  return y_px - kRow;
}

}  // namespace

std::string render_layout_svg(const Layout& layout, std::span<const Task> tasks,
                              const LayoutMapOptions& options) {
  return render_layout_svg(layout, tasks, options, {});
}

std::string render_layout_svg(const Layout& layout, std::span<const Task> tasks,
                              const LayoutMapOptions& options, const LayoutMapOverlay& overlay) {
  const auto outline = layout.outline();
  const double map_w = outline.width_m * options.px_per_m;
  const double map_h = outline.height_m * options.px_per_m;
  const MapFrame frame{options.px_per_m, options.margin_px,
                       options.header_px + options.margin_px / 2.0, outline.height_m};
  const double width = 2.0 * options.margin_px + map_w + options.legend_width_px + overlay.legend_width_px;
  const double height = options.header_px + 1.5 * options.margin_px + map_h;

  SvgDocument svg(std::ceil(width), std::ceil(height));
  const std::string title = options.title.empty() ? "agvsim layout" : options.title;
  svg.title(title);
  svg.arrow_marker("one-way", kOneWayColour, std::max(6.0, 0.6 * options.px_per_m));
  svg.background("#fafafa");
  constexpr double kTitleFont_px = 17.0;
  constexpr double kSummaryFont_px = 11.0;
  svg.text(options.margin_px, 22.0, title, text_style(kTitleFont_px, "#111111", "start", "bold"));
  std::size_t racks = 0;
  for (const auto& o : layout.obstacles()) racks += o.kind == "rack" ? 1 : 0;
  const std::string summary = fmt::format(
      "{:g} x {:g} m, {} nodes, {} aisles, {} racks{}; 1 m = {:g} px", outline.width_m, outline.height_m,
      layout.node_count(), layout.aisle_count(), racks,
      tasks.empty() ? std::string() : fmt::format(", {} tasks", tasks.size()), options.px_per_m);
  svg.text(options.margin_px, 38.0, summary, text_style(kSummaryFont_px, "#555555"));
  // A small warehouse must not cut its own title off.
  svg.grow_to(std::ceil(2.0 * options.margin_px + std::max(estimated_text_width_px(title, kTitleFont_px),
                                                           estimated_text_width_px(summary, kSummaryFont_px))),
              0.0);

  draw_outline_and_ticks(svg, frame, outline, options);
  draw_obstacles(svg, layout, frame);
  draw_aisles(svg, layout, frame);
  draw_nodes(svg, layout, frame, options);
  draw_task_marks(svg, layout, frame, collect_task_marks(tasks), options);
  if (overlay.draw) {
    overlay.draw(svg, [&frame](Point p) { return frame.at(p); },
                 {options.margin_px + map_w + 24.0 + options.legend_width_px, frame.origin_y_px + 4.0});
  }
  draw_node_labels(svg, layout, frame, options);
  const double legend_bottom_px =
      draw_legend(svg, layout, options.margin_px + map_w + 24.0, frame.origin_y_px + 4.0, !tasks.empty());
  // The legend of a small warehouse is taller than its map: the picture grows to hold it.
  svg.grow_to(0.0, std::ceil(legend_bottom_px + options.margin_px / 2.0));
  return svg.finish();
}

}  // namespace agvsim
