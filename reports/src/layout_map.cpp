#include "agvsim/reports/layout_map.hpp"

#include "agvsim/reports/svg.hpp"
#include "layout_map_parts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

namespace agvsim {
namespace {

using namespace layout_map_detail;

// Where a node's id may go, best first: away from its aisles, so it covers
// neither the aisle nor a neighbour. Spur ends north of their aisle (a park
// row) get it centred above, or turned to run upwards when the neighbours'
// ids leave no room; others beside, on the side without a branch, else on
// the other side, above or below.
struct LabelPlace {
  double dx_px;
  double dy_px;
  std::string_view anchor;
  double rotate_deg = 0.0;
};

std::vector<LabelPlace> label_places(const Layout& layout, NodeIndex n, double r_px, double font_px) {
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
  const LabelPlace above{0.0, -r_px - 2.0, "middle"};
  const LabelPlace below{0.0, r_px + font_px, "middle"};
  const LabelPlace upwards{font_px / 3.0, -r_px - 2.0, "start", -90.0};
  constexpr double kSideways = 0.3;  // a side branch tilts the sum by about 1
  if (neighbours.size() == 1 && sum_dy < -std::abs(sum_dx)) return {above, upwards, right, left};
  if (sum_dx > kSideways) return {left, right, above, below};
  return {right, left, above, below};
}

double node_radius_px(const LayoutMapOptions& options) { return options.node_radius_m * options.px_per_m; }

// Ring radii of a task endpoint: unload rings outside load rings (a door can be both).
double load_ring_px(const LayoutMapOptions& options) { return node_radius_px(options) + 2.0; }
double unload_ring_px(const LayoutMapOptions& options) { return node_radius_px(options) + 4.0; }

// Node ids, placed for `frame` (empty beyond max_labelled_nodes); an id
// beside a task endpoint stands clear of its rings.
std::vector<PlacedText> node_labels(const Layout& layout, const MapFrame& frame, const TaskMarks& marks,
                                    const LayoutMapOptions& options) {
  std::vector<PlacedText> out;
  if (layout.node_count() > options.max_labelled_nodes) return out;
  auto label = text_style(options.label_font_px, "#333333");
  label.halo = "#ffffff";
  const auto labelled = [&](const Node& node) { return node.kind != NodeKind::waypoint || options.label_waypoints; };
  const auto clearance_px = [&](NodeIndex n) {
    return marks.unloads.contains(n) ? unload_ring_px(options) + 1.0
           : marks.loads.contains(n) ? load_ring_px(options) + 1.0
                                     : node_radius_px(options) + 1.5;
  };
  // Every node and the fixed two-sided ids first, then each other id in the
  // first of its places that covers none of them and no id placed before.
  BoxIndex taken;
  const double r_node = node_radius_px(options);
  for (const auto& node : layout.nodes()) {
    const auto p = frame.at(node.position);
    taken.add({p.x_px - r_node, p.y_px - r_node, p.x_px + r_node, p.y_px + r_node});
  }
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const auto& node = layout.node(n);
    if (!labelled(node) || node.kind != NodeKind::rack || node.aliases.empty()) continue;
    // A rack node between two faces (B05 with alias C05): one code per side.
    const auto p = frame.at(node.position);
    const double r = clearance_px(n);
    label.anchor = "end";
    out.push_back({p.x_px - r - 1.0, p.y_px + label.font_size_px / 3.0, node.id, label});
    taken.add(out.back().box());
    label.anchor = "start";
    out.push_back({p.x_px + r + 1.0, p.y_px + label.font_size_px / 3.0, node.aliases.front(), label});
    taken.add(out.back().box());
  }
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const auto& node = layout.node(n);
    if (!labelled(node) || (node.kind == NodeKind::rack && !node.aliases.empty())) continue;
    const auto p = frame.at(node.position);
    std::optional<PlacedText> chosen;
    for (const auto& place : label_places(layout, n, clearance_px(n), label.font_size_px)) {
      label.anchor = place.anchor;
      label.rotate_deg = place.rotate_deg;
      PlacedText candidate{p.x_px + place.dx_px, p.y_px + place.dy_px, node.id, label};
      if (!chosen) chosen = candidate;  // crowded everywhere: the best place, drawn on top
      if (!taken.overlaps(candidate.box())) {
        chosen = std::move(candidate);
        break;
      }
    }
    taken.add(chosen->box());
    out.push_back(std::move(*chosen));
  }
  return out;
}

struct TaskRing {
  SvgPoint centre;
  double r_px = 0.0;
  std::string_view colour;
};

struct TaskMarkShapes {
  std::vector<TaskRing> rings;
  std::vector<PlacedText> labels;
};

// Labels sit diagonally up-left (loads) and down-left (unloads), clear of
// the neighbours above and below; one that would cover its node's own id
// (an id centred above a spur end) moves further left.
TaskMarkShapes task_mark_shapes(const Layout& layout, const MapFrame& frame, const TaskMarks& marks,
                                const LayoutMapOptions& options, const std::vector<PlacedText>& node_ids) {
  TaskMarkShapes out;
  const double font = options.label_font_px + 1.0;
  auto add = [&](const std::map<NodeIndex, std::vector<std::string>>& by_node, double ring_px,
                 std::string_view colour, double label_dy_px) {
    for (const auto& [n, ids] : by_node) {
      const auto p = frame.at(layout.node(n).position);
      out.rings.push_back({p, ring_px, colour});
      auto style = text_style(font, colour, "end", "bold");
      style.halo = "#ffffff";
      PlacedText label{p.x_px - ring_px * 0.7, p.y_px + label_dy_px, task_label(ids), style};
      for (const auto& id : node_ids) {
        const auto mine = label.box(), theirs = id.box();
        if (mine.overlaps(theirs)) label.x_px -= mine.right_px - theirs.left_px + 1.0;
      }
      out.labels.push_back(std::move(label));
    }
  };
  add(marks.loads, load_ring_px(options), kLoadColour, -load_ring_px(options) * 0.7);
  add(marks.unloads, unload_ring_px(options), kUnloadColour, unload_ring_px(options) * 0.7 + font * 0.7);
  return out;
}

// An obstacle's id inside it, along its long side; none when it would not fit
// (a small rack at a small scale): the legend still names its kind.
std::optional<PlacedText> obstacle_label(const Obstacle& o, const MapFrame& frame) {
  const auto look = obstacle_look(o.kind);
  const auto top_left = frame.at({o.x_m, o.y_m + o.height_m});
  const double w = o.width_m * frame.px_per_m, h = o.height_m * frame.px_per_m;
  const bool tall = h > w;
  const double font = std::clamp(std::min(w, h) * 0.4, 9.0, 11.0);
  if (font + 2.0 > std::min(w, h) || estimated_text_width_px(o.id, font) + 4.0 > std::max(w, h)) return std::nullopt;
  const double cx = top_left.x_px + w / 2.0, cy = top_left.y_px + h / 2.0;
  auto label = text_style(font, look.stroke, "middle");
  if (!tall) return PlacedText{cx, cy + font / 3.0, o.id, label};
  label.rotate_deg = -90.0;
  return PlacedText{cx + font / 3.0, cy, o.id, label};
}

void draw_text(SvgDocument& svg, const PlacedText& t) { svg.text(t.x_px, t.y_px, t.text, t.style); }

void draw_obstacles(SvgDocument& svg, const Layout& layout, const MapFrame& frame) {
  svg.begin_group({}, "obstacles");
  for (const auto& o : layout.obstacles()) {
    const auto look = obstacle_look(o.kind);
    const auto top_left = frame.at({o.x_m, o.y_m + o.height_m});
    svg.rect(top_left.x_px, top_left.y_px, o.width_m * frame.px_per_m, o.height_m * frame.px_per_m,
             fill_style(look.fill, look.stroke, 1.0));
    if (const auto label = obstacle_label(o, frame)) draw_text(svg, *label);
  }
  svg.end_group();
}

double narrow_aisle_px(double px_per_m) { return std::max(1.0, 0.12 * px_per_m); }
double wide_aisle_px(double px_per_m) { return std::max(2.0, 0.7 * px_per_m); }

void draw_aisles(SvgDocument& svg, const Layout& layout, const MapFrame& frame) {
  const double narrow_px = narrow_aisle_px(frame.px_per_m);
  const double wide_px = wide_aisle_px(frame.px_per_m);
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
      if (std::isfinite(aisle.max_speed_mps)) {
        auto limited = stroke_style(kSpeedLimitColour, std::max(1.0, narrow_px * 0.8));
        limited.dash_array = kSpeedLimitDash;
        svg.line(a, b, limited);
      }
    }
  }
  svg.end_group();
}

// The limit of each speed-limited aisle beside its middle, on whichever side
// covers no node, label or arrow; an aisle with no such room keeps only its
// dashes (the value is in edges.csv).
std::vector<PlacedText> speed_labels(const Layout& layout, const MapFrame& frame, const LayoutMapOptions& options,
                                     BoxIndex taken) {
  std::vector<PlacedText> out;
  const double r = node_radius_px(options) + 1.0;
  for (const auto& node : layout.nodes()) {
    const auto p = frame.at(node.position);
    taken.add({p.x_px - r, p.y_px - r, p.x_px + r, p.y_px + r});
  }
  const double arrow_px = std::max(6.0, 0.6 * options.px_per_m);
  const double clearance_px = std::max(wide_aisle_px(options.px_per_m), arrow_px) / 2.0 + 2.0;
  auto style = text_style(options.label_font_px, kSpeedLimitColour, "middle");
  style.halo = "#ffffff";
  for (const auto& aisle : layout.aisles()) {
    if (!std::isfinite(aisle.max_speed_mps)) continue;
    const auto a = frame.at(layout.node(aisle.from).position);
    const auto b = frame.at(layout.node(aisle.to).position);
    const double length_px = std::hypot(b.x_px - a.x_px, b.y_px - a.y_px);
    if (length_px <= 0.0) continue;
    // Unit normal of the aisle on screen.
    const double nx = -(b.y_px - a.y_px) / length_px, ny = (b.x_px - a.x_px) / length_px;
    const std::string text = fmt::format("{:g}", aisle.max_speed_mps);
    const double half_w = estimated_text_width_px(text, style.font_size_px) / 2.0;
    const double half_h = style.font_size_px / 2.0;
    // Far enough along the normal that the text's box clears the aisle's stroke and arrow.
    const double reach = clearance_px + std::abs(nx) * half_w + std::abs(ny) * half_h;
    // The middle first (where the one-way arrow is, cleared), then nearer the ends.
    bool placed = false;
    for (const double along : {0.5, 0.3, 0.7, 0.2, 0.8}) {
      for (const double side : {1.0, -1.0}) {
        const double cx = a.x_px + along * (b.x_px - a.x_px) + side * nx * reach;
        const double cy = a.y_px + along * (b.y_px - a.y_px) + side * ny * reach;
        PlacedText t{cx, cy + style.font_size_px / 3.0, text, style};
        const auto box = t.box();
        if (taken.overlaps(box)) continue;
        taken.add(box);
        out.push_back(std::move(t));
        placed = true;
        break;
      }
      if (placed) break;
    }
  }
  return out;
}

void draw_nodes(SvgDocument& svg, const Layout& layout, const MapFrame& frame, const LayoutMapOptions& options) {
  const double r = node_radius_px(options);
  svg.begin_group(stroke_style("#ffffff", 0.6), "nodes");
  for (const auto& node : layout.nodes()) {
    const auto p = frame.at(node.position);
    svg.circle(p.x_px, p.y_px, r, fill_style(kNodeColours.at(static_cast<std::size_t>(node.kind))));
  }
  svg.end_group();
}

void draw_texts(SvgDocument& svg, const std::vector<PlacedText>& texts, std::string_view group) {
  if (texts.empty()) return;
  svg.begin_group({}, group);
  for (const auto& t : texts) draw_text(svg, t);
  svg.end_group();
}

void draw_task_rings(SvgDocument& svg, const TaskMarkShapes& shapes) {
  if (shapes.rings.empty()) return;
  svg.begin_group(fill_style("none", {}, 1.6), "tasks");
  for (const auto& ring : shapes.rings) svg.circle(ring.centre.x_px, ring.centre.y_px, ring.r_px, stroke_style(ring.colour, 0.0));
  for (const auto& t : shapes.labels) draw_text(svg, t);
  svg.end_group();
}

// How far everything drawn on the map reaches around the outline's rectangle,
// in pixels of a frame whose outline corner is at (0, 0): labels of nodes at
// the border, task ids, obstacles beyond an explicit outline.
PixelBox map_reach(const Layout& layout, const MapFrame& frame, const TaskMarks& marks,
                   const LayoutMapOptions& options, const Outline& outline) {
  PixelBox reach{0.0, 0.0, outline.width_m * frame.px_per_m, outline.height_m * frame.px_per_m};
  const auto cover = [&](const PixelBox& box) {
    reach.left_px = std::min(reach.left_px, box.left_px);
    reach.top_px = std::min(reach.top_px, box.top_px);
    reach.right_px = std::max(reach.right_px, box.right_px);
    reach.bottom_px = std::max(reach.bottom_px, box.bottom_px);
  };
  const double ring_px = node_radius_px(options) + 5.0;
  for (const auto& node : layout.nodes()) {
    const auto p = frame.at(node.position);
    cover({p.x_px - ring_px, p.y_px - ring_px, p.x_px + ring_px, p.y_px + ring_px});
  }
  for (const auto& o : layout.obstacles()) {
    const auto top_left = frame.at({o.x_m, o.y_m + o.height_m});
    cover({top_left.x_px, top_left.y_px, top_left.x_px + o.width_m * frame.px_per_m,
           top_left.y_px + o.height_m * frame.px_per_m});
  }
  const auto ids = node_labels(layout, frame, marks, options);
  for (const auto& t : ids) cover(t.box());
  for (const auto& t : task_mark_shapes(layout, frame, marks, options, ids).labels) cover(t.box());
  return reach;
}

}  // namespace

std::string render_layout_svg(const Layout& layout, std::span<const Task> tasks,
                              const LayoutMapOptions& options) {
  return render_layout_svg(layout, tasks, options, {});
}

std::string render_layout_svg(const Layout& layout, std::span<const Task> tasks,
                              const LayoutMapOptions& options, const LayoutMapOverlay& overlay) {
  const auto outline = layout.outline();
  const auto marks = collect_task_marks(tasks);
  const double map_w = outline.width_m * options.px_per_m;
  const double map_h = outline.height_m * options.px_per_m;
  Ticks ticks = choose_ticks(outline, options.px_per_m, options.tick_spacing_m);
  // Place everything once with the outline's corner at (0, 0) to learn how
  // much room it needs around the map, then for real: the frame is a shift.
  const MapFrame unshifted{options.px_per_m, 0.0, 0.0, outline.min_x_m, outline.max_y_m()};
  const PixelBox reach = map_reach(layout, unshifted, marks, options, outline);
  ticks.left_gap_px = std::max(ticks.left_gap_px, 4.0 - reach.left_px);
  ticks.below_gap_px = std::max(ticks.below_gap_px, reach.bottom_px - map_h + 4.0 + kTickFont_px);
  const double left_px = std::max({options.margin_px, ticks.widest_label_px + ticks.left_gap_px + 4.0});
  const double top_px = options.header_px + std::max(options.margin_px / 2.0, 4.0 - reach.top_px);
  const MapFrame frame{options.px_per_m, left_px, top_px, outline.min_x_m, outline.max_y_m()};
  const double map_right_px = left_px + std::max(map_w, reach.right_px);
  const double legend_x_px = map_right_px + 24.0;
  const double width = map_right_px + options.margin_px + options.legend_width_px + overlay.legend_width_px;
  const double height = top_px + map_h + std::max(options.margin_px, ticks.below_gap_px + 16.0);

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
      "{}, {} nodes, {} aisles, {} racks{}; 1 m = {:g} px", outline_summary(outline), layout.node_count(),
      layout.aisle_count(), racks, tasks.empty() ? std::string() : fmt::format(", {} tasks", tasks.size()),
      options.px_per_m);
  svg.text(options.margin_px, 38.0, summary, text_style(kSummaryFont_px, "#555555"));
  // A small warehouse must not cut its own title off.
  svg.grow_to(std::ceil(2.0 * options.margin_px + std::max(estimated_text_width_px(title, kTitleFont_px),
                                                           estimated_text_width_px(summary, kSummaryFont_px))),
              0.0);

  const double ticks_bottom_px = draw_outline_and_ticks(svg, frame, outline, ticks);
  draw_obstacles(svg, layout, frame);
  draw_aisles(svg, layout, frame);
  const auto labels = node_labels(layout, frame, marks, options);
  const auto task_shapes = task_mark_shapes(layout, frame, marks, options, labels);
  BoxIndex taken;
  for (const auto& t : labels) taken.add(t.box());
  for (const auto& t : task_shapes.labels) taken.add(t.box());
  for (const auto& o : layout.obstacles()) {
    if (const auto label = obstacle_label(o, frame)) taken.add(label->box());
  }
  // Under the nodes and labels, so that neither is ever covered by a limit.
  draw_texts(svg, speed_labels(layout, frame, options, std::move(taken)), "speed-limits");
  draw_nodes(svg, layout, frame, options);
  draw_task_rings(svg, task_shapes);
  if (overlay.draw) {
    overlay.draw(svg, [&frame](Point p) { return frame.at(p); },
                 {legend_x_px + options.legend_width_px, frame.origin_y_px + 4.0});
  }
  draw_texts(svg, labels, "labels");
  const double legend_bottom_px = draw_legend(svg, layout, {legend_x_px, frame.origin_y_px - 8.0},
                                              {!tasks.empty(), has_speed_limits(layout)});
  // The legend of a small warehouse is taller than its map: the picture grows to hold it.
  svg.grow_to(0.0, std::ceil(std::max(legend_bottom_px, ticks_bottom_px) + options.margin_px / 2.0));
  return svg.finish();
}

}  // namespace agvsim
