// Charts on the SVG writer: line charts (several series), grouped or stacked
// bar charts with error bars, and step (area) charts. Every chart has a
// title, axis labels with units and, with more than one series, a legend;
// colours come from the Okabe-Ito palette, which stays distinguishable with
// the common colour-vision deficiencies (Okabe & Ito, "Color Universal
// Design", 2008).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

// Sizes and fonts; the defaults read well at 100 % zoom and in a slide.
struct ChartStyle {
  double width_px = 880.0;
  double height_px = 460.0;
  double margin_left_px = 78.0;    // room for the y tick labels and the y axis label
  double margin_right_px = 24.0;
  double margin_top_px = 58.0;     // title and subtitle
  double margin_bottom_px = 62.0;  // x tick labels and the x axis label
  double legend_width_px = 250.0;  // column right of the plot, only with a legend
  double title_font_px = 17.0;
  double subtitle_font_px = 12.0;
  double label_font_px = 13.0;
  double tick_font_px = 11.0;
  double legend_font_px = 12.0;
  std::size_t target_ticks = 6;
  // Characters in a legend entry before it is cut with an ellipsis.
  std::size_t max_legend_chars = 32;
};

// The i-th colour of the palette (cycles); line charts add dashes when it repeats.
std::string_view chart_colour(std::size_t i);
inline constexpr std::size_t kChartPaletteSize = 8;

// An axis: what it measures and in which unit; the label reads "name (unit)".
struct ChartAxis {
  std::string name;
  std::string unit;
  bool include_zero = false;  // stretch the range to 0 (bars always do)
};

std::string axis_label(const ChartAxis& axis);

struct ChartPoint {
  double x = 0.0;
  double y = 0.0;
};

struct LineSeries {
  std::string label;
  std::vector<ChartPoint> points;  // drawn in the order given
  std::string colour;              // empty: the palette's colour for its index
  double width_px = 2.0;
  double opacity = 1.0;
  bool in_legend = true;  // false for one of many look-alike series (one line per AGV)
  // Points to single out (e.g. the best evaluation): an open ring in the
  // series' colour, drawn above every line so that no other series hides it.
  std::vector<ChartPoint> rings;
};

struct LineChart {
  std::string title;
  std::string subtitle;  // e.g. where the data comes from; empty: none
  ChartAxis x;
  ChartAxis y;
  std::vector<LineSeries> series;  // one <polyline> each
};

// Bars: one per category and series, side by side (grouped) or on top of
// each other (stacked); error bars are drawn when given.
struct BarSeries {
  std::string label;
  std::vector<double> values;           // one per category
  std::vector<double> error_half_width;  // empty, or one per category (NaN: no bar)
  std::string colour;                    // empty: the palette's colour for its index
};

struct BarChart {
  std::string title;
  std::string subtitle;
  std::string category_name;  // what the categories are, e.g. "policy"
  std::vector<std::string> categories;
  ChartAxis y;
  std::vector<BarSeries> series;
  bool stacked = false;
};

// Piecewise-constant values: values[i] holds on [edges[i], edges[i + 1]).
struct StepSeries {
  std::string label;
  std::vector<double> edges;   // ascending, values.size() + 1 of them
  std::vector<double> values;
  std::string colour;
};

struct StepChart {
  std::string title;
  std::string subtitle;
  ChartAxis x;
  ChartAxis y;
  std::vector<StepSeries> series;  // a filled, semi-transparent area and its outline each
};

// Whole SVG documents. A series that breaks its own shape (values and
// categories of different lengths, edges not one more than values) throws
// std::invalid_argument; NaN or infinite values are left out of a line.
std::string render_line_chart(const LineChart& chart, const ChartStyle& style = {});
std::string render_bar_chart(const BarChart& chart, const ChartStyle& style = {});
std::string render_step_chart(const StepChart& chart, const ChartStyle& style = {});

}  // namespace agvsim
