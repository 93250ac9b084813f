#include "agvsim/reports/chart.hpp"

#include "agvsim/reports/chart_scale.hpp"
#include "agvsim/reports/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <limits>
#include <stdexcept>

namespace agvsim {
namespace {

// Okabe-Ito, ordered so that neighbours differ in lightness too; the yellow
// comes late because it is faint as a thin line on white.
constexpr std::array<std::string_view, kChartPaletteSize> kPalette = {
    "#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#000000", "#F0E442"};
// Dashes for the second, third ... time a line colour comes round.
constexpr std::array<std::string_view, 3> kDashes = {"", "7 4", "2 3"};

constexpr std::string_view kTextColour = "#222222";
constexpr std::string_view kMutedTextColour = "#555555";
constexpr std::string_view kAxisColour = "#444444";
constexpr std::string_view kGridColour = "#e3e3e3";
constexpr double kTickLength_px = 5.0;
constexpr double kLegendRow_px = 18.0;
constexpr double kLegendSwatch_px = 22.0;
// Lines with at most this many points also get a dot on each point, so that
// a four-episode curve is not mistaken for a continuous one.
constexpr std::size_t kMaxDottedPoints = 24;
constexpr double kDotRadius_px = 3.0;
constexpr double kRingRadius_px = 7.0;  // well outside a dot, so a dotted point stays visible inside
constexpr double kRingWidth_px = 2.5;
constexpr double kBarBandFill = 0.8;  // share of a category's width its bars take
constexpr double kAreaOpacity = 0.25;
// Rough glyph width of the sans-serif font relative to its size, for
// deciding when category labels must be slanted.
constexpr double kGlyphWidthPerFont = 0.6;
constexpr double kSlantedLabel_deg = -35.0;
// At most this share of the picture's height goes to slanted category names.
constexpr double kMaxSlantedLabelShare = 0.3;

struct PlotArea {
  double left_px, top_px, right_px, bottom_px;
};

struct LegendEntry {
  std::string label;
  std::string colour;
  std::string dash;
  bool box = false;  // a filled swatch (bars, areas) rather than a line
};

std::string colour_for(const std::string& given, std::size_t index) {
  return given.empty() ? std::string(chart_colour(index)) : given;
}

// Cut to max_chars characters (UTF-8 code points, never inside one), the last an ellipsis.
std::string shortened(const std::string& text, std::size_t max_chars) {
  const auto continuation = [](char c) { return (static_cast<unsigned char>(c) & 0xC0U) == 0x80U; };
  std::size_t chars = 0;
  std::size_t cut = std::string::npos;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (continuation(text[i])) continue;
    if (chars + 1 == max_chars) cut = i;
    ++chars;
  }
  if (chars <= max_chars || cut == std::string::npos) return text;
  return text.substr(0, cut) + "\u2026";
}

PlotArea plot_area(const ChartStyle& style, bool with_legend) {
  return {style.margin_left_px, style.margin_top_px,
          style.width_px - style.margin_right_px - (with_legend ? style.legend_width_px : 0.0),
          style.height_px - style.margin_bottom_px};
}

void draw_header(SvgDocument& svg, const std::string& title, const std::string& subtitle,
                 const ChartStyle& style) {
  svg.title(title);
  svg.background("#ffffff");
  svg.text(style.margin_left_px, 24.0, title, text_style(style.title_font_px, kTextColour, "start", "bold"));
  if (!subtitle.empty()) {
    svg.text(style.margin_left_px, 42.0, subtitle, text_style(style.subtitle_font_px, kMutedTextColour));
  }
  // A title longer than the chart is wide widens the picture rather than being cut off.
  svg.grow_to(style.margin_left_px + style.margin_right_px +
                  std::max(estimated_text_width_px(title, style.title_font_px),
                           estimated_text_width_px(subtitle, style.subtitle_font_px)),
              0.0);
}

// Horizontal grid lines, y ticks and the y axis label.
void draw_y_axis(SvgDocument& svg, const PlotArea& area, const AxisTicks& ticks, const LinearScale& y,
                 const ChartAxis& axis, const ChartStyle& style) {
  svg.begin_group({}, "y-axis");
  auto tick_text = text_style(style.tick_font_px, kMutedTextColour, "end");
  for (const double value : ticks.values) {
    const double py = y.px(value);
    svg.line({area.left_px, py}, {area.right_px, py}, stroke_style(kGridColour, 1.0));
    svg.line({area.left_px - kTickLength_px, py}, {area.left_px, py}, stroke_style(kAxisColour, 1.0));
    svg.text(area.left_px - kTickLength_px - 3.0, py + style.tick_font_px / 3.0, tick_label(value, ticks.step),
             tick_text);
  }
  svg.line({area.left_px, area.top_px}, {area.left_px, area.bottom_px}, stroke_style(kAxisColour, 1.0));
  auto label = text_style(style.label_font_px, kTextColour, "middle");
  label.rotate_deg = -90.0;
  svg.text(18.0, (area.top_px + area.bottom_px) / 2.0, axis_label(axis), label);
  svg.end_group();
}

void draw_x_axis(SvgDocument& svg, const PlotArea& area, const AxisTicks& ticks, const LinearScale& x,
                 const ChartAxis& axis, const ChartStyle& style) {
  svg.begin_group({}, "x-axis");
  const auto tick_text = text_style(style.tick_font_px, kMutedTextColour, "middle");
  for (const double value : ticks.values) {
    const double px = x.px(value);
    svg.line({px, area.bottom_px}, {px, area.bottom_px + kTickLength_px}, stroke_style(kAxisColour, 1.0));
    svg.text(px, area.bottom_px + kTickLength_px + style.tick_font_px + 2.0, tick_label(value, ticks.step),
             tick_text);
  }
  svg.line({area.left_px, area.bottom_px}, {area.right_px, area.bottom_px}, stroke_style(kAxisColour, 1.0));
  svg.text((area.left_px + area.right_px) / 2.0, style.height_px - 14.0, axis_label(axis),
           text_style(style.label_font_px, kTextColour, "middle"));
  svg.end_group();
}

void draw_legend(SvgDocument& svg, const PlotArea& area, const std::vector<LegendEntry>& entries,
                 const ChartStyle& style) {
  const double x = area.right_px + 16.0;
  double y = area.top_px + 4.0;
  const auto rows = static_cast<std::size_t>(std::max(1.0, (area.bottom_px - y) / kLegendRow_px));
  // Too many entries for the column: the last row says how many were left out.
  const std::size_t shown = entries.size() <= rows ? entries.size() : rows - 1;
  const auto entry_text = text_style(style.legend_font_px, kTextColour);
  svg.begin_group({}, "legend");
  for (std::size_t i = 0; i < shown; ++i) {
    const auto& e = entries[i];
    if (e.box) {
      svg.rect(x, y - 9.0, kLegendSwatch_px, 11.0, fill_style(e.colour, kAxisColour, 0.5));
    } else {
      auto stroke = stroke_style(e.colour, 2.5);
      stroke.dash_array = e.dash;
      svg.line({x, y - 4.0}, {x + kLegendSwatch_px, y - 4.0}, stroke);
    }
    svg.text(x + kLegendSwatch_px + 6.0, y, shortened(e.label, style.max_legend_chars), entry_text);
    y += kLegendRow_px;
  }
  if (shown < entries.size()) {
    svg.text(x, y, fmt::format("... and {} more", entries.size() - shown),
             text_style(style.legend_font_px, kMutedTextColour));
  }
  svg.end_group();
}

struct Range {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    min = std::min(min, v);
    max = std::max(max, v);
  }
  bool empty() const { return min > max; }
};

AxisTicks ticks_for(Range range, bool include_zero, const ChartStyle& style) {
  if (range.empty()) range = {0.0, 1.0};
  if (include_zero) {
    range.add(0.0);
  }
  return nice_ticks(range.min, range.max, style.target_ticks);
}

LinearScale x_scale(const AxisTicks& t, const PlotArea& a) {
  return {t.values.front(), t.values.back(), a.left_px, a.right_px};
}
LinearScale y_scale(const AxisTicks& t, const PlotArea& a) {
  return {t.values.front(), t.values.back(), a.bottom_px, a.top_px};
}

}  // namespace

std::string_view chart_colour(std::size_t i) { return kPalette[i % kPalette.size()]; }

std::string axis_label(const ChartAxis& axis) {
  return axis.unit.empty() ? axis.name : fmt::format("{} ({})", axis.name, axis.unit);
}

std::string render_line_chart(const LineChart& chart, const ChartStyle& style) {
  Range xs, ys;
  std::size_t legend_entries = 0;
  for (const auto& s : chart.series) {
    for (const auto* points : {&s.points, &s.rings}) {
      for (const auto& p : *points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
        xs.add(p.x);
        ys.add(p.y);
      }
    }
    legend_entries += s.in_legend ? 1 : 0;
  }
  const bool with_legend = legend_entries > 1;
  const PlotArea area = plot_area(style, with_legend);
  const auto x_ticks = ticks_for(xs, chart.x.include_zero, style);
  const auto y_ticks = ticks_for(ys, chart.y.include_zero, style);
  const auto x = x_scale(x_ticks, area);
  const auto y = y_scale(y_ticks, area);

  SvgDocument svg(style.width_px, style.height_px);
  draw_header(svg, chart.title, chart.subtitle, style);
  draw_y_axis(svg, area, y_ticks, y, chart.y, style);
  draw_x_axis(svg, area, x_ticks, x, chart.x, style);
  std::vector<LegendEntry> legend;
  svg.begin_group(fill_style("none"), "series");
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const auto& s = chart.series[i];
    const std::string colour = colour_for(s.colour, i);
    const std::string dash = s.colour.empty() ? std::string(kDashes[(i / kPalette.size()) % kDashes.size()]) : "";
    std::vector<SvgPoint> points;
    for (const auto& p : s.points) {
      if (std::isfinite(p.x) && std::isfinite(p.y)) points.push_back({x.px(p.x), y.px(p.y)});
    }
    auto stroke = stroke_style(colour, s.width_px);
    stroke.opacity = s.opacity;
    stroke.dash_array = dash;
    svg.polyline(points, stroke);
    if (points.size() <= kMaxDottedPoints) {
      for (const auto& p : points) svg.circle(p.x_px, p.y_px, kDotRadius_px, fill_style(colour));
    }
    if (s.in_legend) legend.push_back({s.label, colour, dash, false});
  }
  svg.end_group();
  const bool ringed = std::any_of(chart.series.begin(), chart.series.end(), [](auto& s) { return !s.rings.empty(); });
  if (ringed) svg.begin_group(fill_style("none"), "rings");
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const auto ring = stroke_style(colour_for(chart.series[i].colour, i), kRingWidth_px);
    for (const auto& p : chart.series[i].rings) {
      if (std::isfinite(p.x) && std::isfinite(p.y)) svg.circle(x.px(p.x), y.px(p.y), kRingRadius_px, ring);
    }
  }
  if (ringed) svg.end_group();
  if (with_legend) draw_legend(svg, area, legend, style);
  return svg.finish();
}

std::string render_bar_chart(const BarChart& chart, const ChartStyle& style) {
  const std::size_t n = chart.categories.size();
  for (const auto& s : chart.series) {
    if (s.values.size() != n || (!s.error_half_width.empty() && s.error_half_width.size() != n)) {
      throw std::invalid_argument(fmt::format("bar series '{}': one value (and error) per category", s.label));
    }
  }
  auto error_at = [](const BarSeries& s, std::size_t c) {
    return s.error_half_width.empty() || !std::isfinite(s.error_half_width[c]) ? 0.0 : s.error_half_width[c];
  };
  Range ys;
  for (std::size_t c = 0; c < n; ++c) {
    double stack = 0.0;
    for (const auto& s : chart.series) {
      const double v = std::isfinite(s.values[c]) ? s.values[c] : 0.0;
      if (chart.stacked) {
        stack += v;
        ys.add(stack);
      } else {
        ys.add(v + error_at(s, c));
        ys.add(v - error_at(s, c));
      }
    }
  }
  const bool with_legend = chart.series.size() > 1;
  PlotArea area = plot_area(style, with_legend);
  const double band_px = n == 0 ? 0.0 : (area.right_px - area.left_px) / static_cast<double>(n);
  std::size_t longest = 0;
  for (const auto& c : chart.categories) longest = std::max(longest, c.size());
  const bool slanted = static_cast<double>(longest) * kGlyphWidthPerFont * style.tick_font_px > 0.95 * band_px;
  if (slanted) {  // long slanted names need room below the plot, or they run off the picture
    const double drop_px = static_cast<double>(longest) * kGlyphWidthPerFont * style.tick_font_px *
                           std::sin(std::abs(kSlantedLabel_deg) * std::numbers::pi / 180.0);
    area.bottom_px -= std::min(drop_px, kMaxSlantedLabelShare * style.height_px);
  }
  const auto y_ticks = ticks_for(ys, true, style);
  const auto y = y_scale(y_ticks, area);

  SvgDocument svg(style.width_px, style.height_px);
  draw_header(svg, chart.title, chart.subtitle, style);
  draw_y_axis(svg, area, y_ticks, y, chart.y, style);
  svg.begin_group({}, "x-axis");
  auto category_text = text_style(style.tick_font_px, kTextColour, slanted ? "end" : "middle");
  category_text.rotate_deg = slanted ? kSlantedLabel_deg : 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const double cx = area.left_px + (static_cast<double>(c) + 0.5) * band_px;
    svg.text(cx, area.bottom_px + style.tick_font_px + 4.0, chart.categories[c], category_text);
  }
  svg.line({area.left_px, y.px(0.0)}, {area.right_px, y.px(0.0)}, stroke_style(kAxisColour, 1.0));
  svg.text((area.left_px + area.right_px) / 2.0, style.height_px - 8.0, chart.category_name,
           text_style(style.label_font_px, kTextColour, "middle"));
  svg.end_group();

  const std::size_t k = chart.series.size();
  const double bar_px = k == 0 ? 0.0 : band_px * kBarBandFill / (chart.stacked ? 1.0 : static_cast<double>(k));
  std::vector<LegendEntry> legend;
  svg.begin_group(stroke_style("#ffffff", 0.5), "bars");
  std::vector<double> stack(n, 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    const auto& s = chart.series[i];
    const std::string colour = colour_for(s.colour, i);
    for (std::size_t c = 0; c < n; ++c) {
      if (!std::isfinite(s.values[c])) continue;
      const double band_left = area.left_px + static_cast<double>(c) * band_px + band_px * (1.0 - kBarBandFill) / 2.0;
      const double left = chart.stacked ? band_left : band_left + static_cast<double>(i) * bar_px;
      const double base = chart.stacked ? stack[c] : 0.0;
      const double top = base + s.values[c];
      svg.rect(left, std::min(y.px(base), y.px(top)), bar_px, std::abs(y.px(base) - y.px(top)), fill_style(colour));
      if (chart.stacked) stack[c] = top;
    }
    legend.push_back({s.label, colour, "", true});
  }
  svg.end_group();
  // Error bars on top of every bar, so that a neighbour never hides one.
  svg.begin_group(stroke_style(kTextColour, 1.4), "error-bars");
  std::fill(stack.begin(), stack.end(), 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    const auto& s = chart.series[i];
    for (std::size_t c = 0; c < n; ++c) {
      if (!std::isfinite(s.values[c])) continue;
      const double top = (chart.stacked ? stack[c] : 0.0) + s.values[c];
      if (chart.stacked) stack[c] = top;
      const double e = error_at(s, c);
      if (e <= 0.0) continue;
      const double band_left = area.left_px + static_cast<double>(c) * band_px + band_px * (1.0 - kBarBandFill) / 2.0;
      const double cx = (chart.stacked ? band_left : band_left + static_cast<double>(i) * bar_px) + bar_px / 2.0;
      const double cap = std::min(bar_px * 0.3, 6.0);
      svg.line({cx, y.px(top - e)}, {cx, y.px(top + e)}, {});
      svg.line({cx - cap, y.px(top - e)}, {cx + cap, y.px(top - e)}, {});
      svg.line({cx - cap, y.px(top + e)}, {cx + cap, y.px(top + e)}, {});
    }
  }
  svg.end_group();
  if (with_legend) draw_legend(svg, area, legend, style);
  return svg.finish();
}

std::string render_step_chart(const StepChart& chart, const ChartStyle& style) {
  Range xs, ys;
  for (const auto& s : chart.series) {
    if (s.edges.size() != s.values.size() + 1) {
      throw std::invalid_argument(fmt::format("step series '{}': needs one edge more than values", s.label));
    }
    for (const double e : s.edges) xs.add(e);
    for (const double v : s.values) ys.add(v);
  }
  const bool with_legend = chart.series.size() > 1;
  const PlotArea area = plot_area(style, with_legend);
  const auto x_ticks = ticks_for(xs, chart.x.include_zero, style);
  const auto y_ticks = ticks_for(ys, true, style);
  const auto x = x_scale(x_ticks, area);
  const auto y = y_scale(y_ticks, area);

  SvgDocument svg(style.width_px, style.height_px);
  draw_header(svg, chart.title, chart.subtitle, style);
  draw_y_axis(svg, area, y_ticks, y, chart.y, style);
  draw_x_axis(svg, area, x_ticks, x, chart.x, style);
  std::vector<LegendEntry> legend;
  svg.begin_group({}, "series");
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const auto& s = chart.series[i];
    const std::string colour = colour_for(s.colour, i);
    std::vector<SvgPoint> outline;
    for (std::size_t b = 0; b < s.values.size(); ++b) {
      const double v = std::isfinite(s.values[b]) ? s.values[b] : 0.0;
      outline.push_back({x.px(s.edges[b]), y.px(v)});
      outline.push_back({x.px(s.edges[b + 1]), y.px(v)});
    }
    if (outline.empty()) continue;
    std::vector<SvgPoint> area_points;
    area_points.push_back({outline.front().x_px, y.px(0.0)});
    area_points.insert(area_points.end(), outline.begin(), outline.end());
    area_points.push_back({outline.back().x_px, y.px(0.0)});
    auto fill = fill_style(colour);
    fill.opacity = kAreaOpacity;
    svg.polyline(area_points, fill);
    auto stroke = stroke_style(colour, 2.0);
    stroke.fill = "none";
    svg.polyline(outline, stroke);
    legend.push_back({s.label, colour, "", true});
  }
  svg.end_group();
  if (with_legend) draw_legend(svg, area, legend, style);
  return svg.finish();
}

}  // namespace agvsim
