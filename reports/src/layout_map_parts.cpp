#include "layout_map_parts.hpp"

#include "agvsim/core/task.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace agvsim::layout_map_detail {
namespace {

// The smallest 1, 2 or 5 x 10^k that is at least `least`.
double round_step_at_least(double least) {
  const double decade = std::pow(10.0, std::floor(std::log10(least)));
  for (const double mantissa : {1.0, 2.0, 5.0, 10.0}) {
    if (mantissa * decade >= least) return mantissa * decade;
  }
  return 10.0 * decade;
}

std::string tick_label(double value_m) { return fmt::format("{:g}", value_m == 0.0 ? 0.0 : value_m); }

// Every multiple of step_m from low_m to high_m; at most a bounded number, so
// a far-out layout cannot keep the loop going.
template <typename Draw>
void for_each_tick(double low_m, double high_m, double step_m, Draw draw) {
  constexpr double kSlack = 1e-9;
  const double first = std::ceil(low_m / step_m - kSlack);
  for (int i = 0; i <= 4 * kMaxTicksPerSide; ++i) {
    const double value_m = (first + i) * step_m;
    if (value_m > high_m + kSlack * step_m) break;
    draw(value_m);
  }
}

}  // namespace

TaskMarks collect_task_marks(std::span<const Task> tasks) {
  TaskMarks marks;
  for (const auto& task : tasks) {
    for (const auto n : task.load_nodes) marks.loads[n].push_back(task.id);
    for (const auto n : task.unload_nodes) marks.unloads[n].push_back(task.id);
  }
  return marks;
}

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

template <typename Visit>
void BoxIndex::for_each_cell(const PixelBox& box, Visit visit) {
  // Far-out boxes (a layout at the edge of kMaxCoordinate_m at a large
  // scale) are clamped into a band of cells: slower, never wrong. Texts are
  // far smaller than the 64 cells a box may span.
  const auto cell = [](double px) {
    constexpr double kLimit = 1e6;
    const double index = std::floor(px / kCell_px);
    return static_cast<std::int64_t>(index < -kLimit ? -kLimit : index > kLimit ? kLimit : index);
  };
  const std::int64_t x0 = cell(box.left_px), x1 = cell(box.right_px);
  const std::int64_t y0 = cell(box.top_px), y1 = cell(box.bottom_px);
  for (std::int64_t x = x0; x <= x1 && x <= x0 + 64; ++x) {
    for (std::int64_t y = y0; y <= y1 && y <= y0 + 64; ++y) visit(x * 4'000'037 + y);
  }
}

void BoxIndex::add(const PixelBox& box) {
  const std::size_t index = boxes_.size();
  boxes_.push_back(box);
  for_each_cell(box, [&](std::int64_t key) { cells_[key].push_back(index); });
}

bool BoxIndex::overlaps(const PixelBox& box) const {
  bool found = false;
  for_each_cell(box, [&](std::int64_t key) {
    if (found) return;
    const auto it = cells_.find(key);
    if (it == cells_.end()) return;
    for (const std::size_t i : it->second) {
      if (boxes_[i].overlaps(box)) {
        found = true;
        return;
      }
    }
  });
  return found;
}

bool has_speed_limits(const Layout& layout) {
  return std::any_of(layout.aisles().begin(), layout.aisles().end(),
                     [](const Aisle& a) { return std::isfinite(a.max_speed_mps); });
}

std::string outline_summary(const Outline& outline) {
  std::string text = fmt::format("{:g} x {:g} m", outline.width_m, outline.height_m);
  if (outline.min_x_m != 0.0 || outline.min_y_m != 0.0) {
    text += fmt::format(" from ({:g}, {:g})", outline.min_x_m, outline.min_y_m);
  }
  return text;
}

ObstacleLook obstacle_look(std::string_view kind) {
  if (kind == "rack") return {"#e8d2b0", "#a07850"};
  if (kind == "office") return {"#dfe6ea", "#6b7f8a"};
  return {"#b0b0b0", "#555555"};
}

PixelBox PlacedText::box() const {
  const double width = estimated_text_width_px(text, style.font_size_px);
  const double start = style.anchor == "end" ? -width : style.anchor == "middle" ? -width / 2.0 : 0.0;
  if (style.rotate_deg == -90.0) {
    // Turned about (x, y): the text runs up the page, its glyphs' tops face west.
    return {x_px - style.font_size_px, y_px - start - width, x_px + style.font_size_px / 4.0, y_px - start};
  }
  return {x_px + start, y_px - style.font_size_px, x_px + start + width, y_px + style.font_size_px / 4.0};
}

Ticks choose_ticks(const Outline& outline, double px_per_m, double preferred_step_m) {
  Ticks ticks;
  const double extent_m = std::max(outline.width_m, outline.height_m);
  if (!(extent_m > 0.0) || !(px_per_m > 0.0) || !std::isfinite(extent_m * px_per_m)) return ticks;
  const auto widest_label_px = [&](double step_m) {
    double widest = 0.0;
    const auto measure = [&](double value_m) {
      widest = std::max(widest, estimated_text_width_px(tick_label(value_m), kTickFont_px));
    };
    for_each_tick(outline.min_x_m, outline.max_x_m(), step_m, measure);
    for_each_tick(outline.min_y_m, outline.max_y_m(), step_m, measure);
    return widest;
  };
  const double least_m = extent_m / kMaxTicksPerSide;
  const bool preferred_fits = std::isfinite(preferred_step_m) && preferred_step_m >= least_m &&
                              extent_m / preferred_step_m >= 2.0;
  double step_m = preferred_fits ? preferred_step_m : round_step_at_least(least_m);
  // Coarser until neighbouring labels keep a gap ("-1.5" needs more room than "5").
  for (int coarser = 0; coarser < 12 && step_m * px_per_m < widest_label_px(step_m) + 8.0; ++coarser) {
    step_m = round_step_at_least(step_m * 1.001);
  }
  ticks.step_m = step_m;
  ticks.widest_label_px = widest_label_px(step_m);
  return ticks;
}

double draw_outline_and_ticks(SvgDocument& svg, const MapFrame& frame, const Outline& outline, const Ticks& ticks) {
  const auto top_left = frame.at({outline.min_x_m, outline.max_y_m()});
  const auto bottom_right = frame.at({outline.max_x_m(), outline.min_y_m});
  svg.rect(top_left.x_px, top_left.y_px, outline.width_m * frame.px_per_m, outline.height_m * frame.px_per_m,
           fill_style("#ffffff", "#222222", 2.0));
  const auto tick_text = text_style(kTickFont_px, "#666666", "middle");
  const auto tick = stroke_style("#666666", 1.0);
  double bottom_px = bottom_right.y_px + 2.0;
  if (ticks.step_m > 0.0) {
    for_each_tick(outline.min_x_m, outline.max_x_m(), ticks.step_m, [&](double x_m) {
      const auto p = frame.at({x_m, outline.min_y_m});
      svg.line(p, {p.x_px, p.y_px + 5.0}, tick);
      svg.text(p.x_px, p.y_px + ticks.below_gap_px, tick_label(x_m), tick_text);
    });
    SvgTextStyle left_text = tick_text;
    left_text.anchor = "end";
    for_each_tick(outline.min_y_m, outline.max_y_m(), ticks.step_m, [&](double y_m) {
      const auto p = frame.at({outline.min_x_m, y_m});
      svg.line(p, {p.x_px - 5.0, p.y_px}, tick);
      svg.text(p.x_px - ticks.left_gap_px, p.y_px + 3.0, tick_label(y_m), left_text);
    });
    bottom_px = bottom_right.y_px + ticks.below_gap_px + 2.0;
  }
  constexpr std::string_view kUnitNote = "x, y in metres (north up)";
  SvgTextStyle unit = tick_text;
  // Under the map's right corner; a map narrower than the note starts it at
  // the left corner instead, so that it does not run off the picture.
  const double note_px = estimated_text_width_px(kUnitNote, unit.font_size_px);
  const bool fits = note_px <= bottom_right.x_px - top_left.x_px;
  unit.anchor = fits ? "end" : "start";
  const double note_y_px = bottom_right.y_px + ticks.below_gap_px + 12.0;
  svg.text(fits ? bottom_right.x_px : top_left.x_px, note_y_px, kUnitNote, unit);
  svg.grow_to(std::ceil(top_left.x_px + note_px + 4.0), 0.0);
  return std::max(bottom_px, note_y_px + unit.font_size_px / 4.0);
}

double draw_legend(SvgDocument& svg, const Layout& layout, SvgPoint corner, LegendContent content) {
  const auto heading = text_style(12.0, "#222222", "start", "bold");
  const auto entry = text_style(11.0, "#222222");
  constexpr double kRow = 17.0;
  const double x_px = corner.x_px;
  double y_px = corner.y_px + 12.0;  // baseline of the first row: its text starts at the corner
  double right_px = x_px;
  const auto write = [&](double at_x_px, std::string_view text, const SvgTextStyle& style) {
    svg.text(at_x_px, y_px, text, style);
    right_px = std::max(right_px, at_x_px + estimated_text_width_px(text, style.font_size_px));
  };
  svg.begin_group({}, "legend");
  write(x_px, "Nodes", heading);
  y_px += kRow;
  for (int k = 0; k < kNodeKindCount; ++k) {
    const auto kind = static_cast<NodeKind>(k);
    const auto count = layout.nodes_of_kind(kind).size();
    if (count == 0) continue;
    svg.circle(x_px + 6.0, y_px - 4.0, 5.0, fill_style(kNodeColours.at(static_cast<std::size_t>(k))));
    write(x_px + 18.0, fmt::format("{} ({})", to_string(kind), count), entry);
    y_px += kRow;
  }
  y_px += kRow / 2.0;
  write(x_px, "Aisles", heading);
  y_px += kRow;
  const auto swatch = [&](const SvgStyle& style, std::string_view name) {
    const std::array<SvgPoint, 3> points = {SvgPoint{x_px, y_px - 4.0}, SvgPoint{x_px + 7.0, y_px - 4.0},
                                            SvgPoint{x_px + 14.0, y_px - 4.0}};
    svg.polyline(points, style);
    write(x_px + 18.0, name, entry);
    y_px += kRow;
  };
  swatch(stroke_style(kNarrowAisleColour, 1.5), "narrow (1 lane)");
  swatch(stroke_style(kWideAisleColour, 6.0), "wide (2+ lanes)");
  auto one_way = stroke_style(kOneWayColour, 1.5);
  one_way.marker_mid = "one-way";
  swatch(one_way, "one-way");
  if (content.speed_limits) {
    auto limited = stroke_style(kSpeedLimitColour, 1.5);
    limited.dash_array = kSpeedLimitDash;
    swatch(limited, "speed limit (m/s)");
  }
  std::set<std::string> kinds;
  for (const auto& o : layout.obstacles()) kinds.insert(o.kind);
  if (!kinds.empty()) {
    y_px += kRow / 2.0;
    write(x_px, "Obstacles", heading);
    y_px += kRow;
    for (const auto& kind : kinds) {
      const auto look = obstacle_look(kind);
      svg.rect(x_px, y_px - 10.0, 14.0, 10.0, fill_style(look.fill, look.stroke, 1.0));
      write(x_px + 18.0, kind, entry);
      y_px += kRow;
    }
  }
  if (content.tasks) {
    y_px += kRow / 2.0;
    write(x_px, "Tasks", heading);
    y_px += kRow;
    svg.circle(x_px + 6.0, y_px - 4.0, 6.0, fill_style("none", kLoadColour, 1.6));
    write(x_px + 18.0, "load (T = task id)", entry);
    y_px += kRow;
    svg.circle(x_px + 6.0, y_px - 4.0, 6.0, fill_style("none", kUnloadColour, 1.6));
    write(x_px + 18.0, "unload", entry);
    y_px += kRow;
  }
  svg.end_group();
  // An obstacle kind is free text from the file: a long one widens the picture.
  svg.grow_to(std::ceil(right_px + 8.0), 0.0);
  return y_px - kRow + entry.font_size_px / 4.0;
}

}  // namespace agvsim::layout_map_detail
