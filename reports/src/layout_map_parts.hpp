// Pieces of the layout map (layout_map.cpp) that do not depend on what is
// drawn where: colours, where a layout point lands, how much room a text
// takes, task ring labels, the metre ticks and the legend (layout_map_parts.cpp).
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/reports/layout_map.hpp"
#include "agvsim/reports/svg.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace agvsim::layout_map_detail {

// Colour-blind-safe-ish palette (Tableau 10), one per NodeKind in enum order.
inline constexpr std::array<std::string_view, kNodeKindCount> kNodeColours = {
    "#9e9e9e",  // waypoint
    "#1f77b4",  // rack
    "#ff7f0e",  // halt
    "#9467bd",  // park
    "#2ca02c",  // door
    "#e6b800",  // charger
    "#d62728",  // repair
};
inline constexpr std::string_view kLoadColour = "#d81b60";
inline constexpr std::string_view kUnloadColour = "#1a237e";
inline constexpr std::string_view kNarrowAisleColour = "#8a8a8a";
inline constexpr std::string_view kWideAisleColour = "#90c2ee";
inline constexpr std::string_view kOneWayColour = "#1565c0";
inline constexpr std::string_view kSpeedLimitColour = "#b35900";
inline constexpr std::string_view kSpeedLimitDash = "3 3";

struct ObstacleLook {
  std::string_view fill;
  std::string_view stroke;
};
ObstacleLook obstacle_look(std::string_view kind);

// Where a layout point lands: the outline's north-west corner at
// (origin_x_px, origin_y_px), x east, y flipped so that north is up.
struct MapFrame {
  double px_per_m = 1.0;
  double origin_x_px = 0.0;
  double origin_y_px = 0.0;
  double min_x_m = 0.0;
  double max_y_m = 0.0;
  SvgPoint at(Point p) const {
    return {origin_x_px + (p.x_m - min_x_m) * px_per_m, origin_y_px + (max_y_m - p.y_m) * px_per_m};
  }
};

// A rectangle in pixels, for keeping texts off each other and inside the picture.
struct PixelBox {
  double left_px = 0.0;
  double top_px = 0.0;
  double right_px = 0.0;
  double bottom_px = 0.0;
  bool overlaps(const PixelBox& other) const {
    return left_px < other.right_px && other.left_px < right_px && top_px < other.bottom_px &&
           other.top_px < bottom_px;
  }
};

// Boxes already taken on the picture, found by a grid of cells so that
// thousands of labels are placed in linear time.
class BoxIndex {
 public:
  void add(const PixelBox& box);
  bool overlaps(const PixelBox& box) const;

 private:
  static constexpr double kCell_px = 48.0;
  template <typename Visit>
  static void for_each_cell(const PixelBox& box, Visit visit);
  std::vector<PixelBox> boxes_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;  // cell key -> indices into boxes_
};

// A text to draw, already placed.
struct PlacedText {
  double x_px = 0.0;
  double y_px = 0.0;
  std::string text;
  SvgTextStyle style;
  // Generous: estimated_text_width_px wide, a font size tall above the baseline
  // and a quarter of one below it (descenders).
  // Upright, or turned by -90 degrees (along a tall rack).
  PixelBox box() const;
};

// Metre ticks along the outline: every step_m from the first multiple of it
// inside the outline. The step is the preferred one when it gives at least two
// ticks; else, and whenever the labels would crowd each other or a huge
// extent would give thousands of them, a round 1, 2 or 5 x 10^k.
struct Ticks {
  double step_m = 0.0;
  // Width of the widest label, for the margin left of the map.
  double widest_label_px = 0.0;
  // From the outline's west edge to the y labels' right end, and from its
  // south edge to the x labels' baseline: beyond the node and task labels
  // that stick out of the outline, so that none of them hides a tick label.
  double left_gap_px = 7.0;
  double below_gap_px = 15.0;
};
inline constexpr double kTickFont_px = 9.0;
inline constexpr int kMaxTicksPerSide = 20;
Ticks choose_ticks(const Outline& outline, double px_per_m, double preferred_step_m);
// Draws the outline, its ticks and the note on units; returns the bottom of what it drew.
double draw_outline_and_ticks(SvgDocument& svg, const MapFrame& frame, const Outline& outline, const Ticks& ticks);

// "82 x 66 m", or "18 x 18 m from (-9, -9)" for an outline not at the origin.
std::string outline_summary(const Outline& outline);

struct LegendContent {
  bool tasks = false;
  bool speed_limits = false;
};
bool has_speed_limits(const Layout& layout);
// Returns the bottom of its last row.
double draw_legend(SvgDocument& svg, const Layout& layout, SvgPoint corner, LegendContent content);

// Task ids at each endpoint node, loads and unloads apart.
struct TaskMarks {
  std::map<NodeIndex, std::vector<std::string>> loads;
  std::map<NodeIndex, std::vector<std::string>> unloads;
};
TaskMarks collect_task_marks(std::span<const Task> tasks);
// "T07" for one task, "T07,T08" for two, "T01-T12" for a run of numeric ids,
// "12 tasks" otherwise: a ring label must stay short.
std::string task_label(const std::vector<std::string>& ids);

}  // namespace agvsim::layout_map_detail
