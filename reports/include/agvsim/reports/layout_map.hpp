// A map of a layout as SVG: outline, obstacles by kind, aisles (narrow, wide,
// one-way, speed limits), nodes coloured by kind with their ids, task
// endpoints, a legend. North is up: layout y grows north, SVG y grows down, so
// y is flipped. The outline may lie anywhere (negative coordinates too); the
// picture's margins grow so that no label or legend entry is cut off.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/reports/svg.hpp"

#include <cstddef>
#include <functional>
#include <span>
#include <string>

namespace agvsim {

struct LayoutMapOptions {
  double px_per_m = 12.0;          // 82 m wide paper warehouse -> ~1 000 px
  double margin_px = 36.0;         // around the map, room for the metre ticks
  double header_px = 44.0;         // title and summary line above the map
  double legend_width_px = 200.0;  // column right of the map
  double node_radius_m = 0.35;
  // Texts are in screen pixels whatever the scale, so that they stay readable;
  // 9 px fits one line in the paper's 1.5 m slot pitch at the default scale.
  double label_font_px = 9.0;      // node ids (task ids one px larger, bold)
  // Metre ticks along the outline: this spacing when it gives two or more
  // ticks that do not crowd; else a round 1, 2 or 5 x 10^k metres chosen from
  // the extent (at most 20 per side, so any size of layout draws quickly).
  double tick_spacing_m = 10.0;
  bool label_waypoints = false;    // junction ids are mostly noise on a map
  // Larger layouts (MovingAI grids) get no node labels: they would only be ink.
  std::size_t max_labelled_nodes = 5000;
  std::string title;  // empty: "agvsim layout"
};

// The whole SVG document. Task endpoints (every candidate of an alias such as
// "Door") get a ring, load and unload in different colours, with the task id.
std::string render_layout_svg(const Layout& layout, std::span<const Task> tasks = {},
                              const LayoutMapOptions& options = {});

// More drawn on the map (routes, hot spots): `draw` runs after the nodes and
// before their labels, with where a layout point lands and the top-left
// corner of a column of `legend_width_px` right of the map's own legend. A
// column taller than the map grows the picture (SvgDocument::grow_to), as the
// map's own legend does.
struct LayoutMapOverlay {
  double legend_width_px = 0.0;
  std::function<void(SvgDocument&, const std::function<SvgPoint(Point)>& at, SvgPoint legend_corner)> draw;
};
std::string render_layout_svg(const Layout& layout, std::span<const Task> tasks,
                              const LayoutMapOptions& options, const LayoutMapOverlay& overlay);

}  // namespace agvsim
