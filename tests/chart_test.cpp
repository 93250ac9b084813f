// Charts: nice tick values, the value-to-pixel scale, and line, bar and step
// charts that are well-formed SVG with one shape per series, axis labels
// with units, legends and error bars.
#include "agvsim/reports/chart.hpp"
#include "agvsim/reports/chart_scale.hpp"

#include "support/xml_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using test::group;
using test::parse_xml;
using test::XmlElement;

bool has_group(const XmlElement& root, const std::string& id) { return root.find_group(id) != nullptr; }

bool contains(const std::vector<std::string>& texts, const std::string& wanted) {
  for (const auto& t : texts) {
    if (t == wanted) return true;
  }
  return false;
}

double number_attribute(const XmlElement& e, const std::string& key) { return std::stod(e.attribute(key)); }

TEST(NiceTicks, StepsAreOneTwoOrFiveTimesAPowerOfTenAndCoverTheData) {
  const auto t = nice_ticks(0.0, 97.0);
  EXPECT_DOUBLE_EQ(t.step, 20.0);
  EXPECT_EQ(t.values, (std::vector<double>{0.0, 20.0, 40.0, 60.0, 80.0, 100.0}));

  const auto small = nice_ticks(0.13, 0.87);
  EXPECT_DOUBLE_EQ(small.step, 0.2);
  ASSERT_EQ(small.values.size(), 6u);
  EXPECT_DOUBLE_EQ(small.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(small.values[3], 0.6);
  EXPECT_DOUBLE_EQ(small.values.back(), 1.0);

  const auto negative = nice_ticks(-3.0, 12.0);
  EXPECT_DOUBLE_EQ(negative.step, 5.0);
  EXPECT_EQ(negative.values, (std::vector<double>{-5.0, 0.0, 5.0, 10.0, 15.0}));
}

TEST(NiceTicks, TwoAndAHalfIsANiceStepToo) {
  const auto t = nice_ticks(0.0, 11.0);
  EXPECT_DOUBLE_EQ(t.step, 2.5);
  EXPECT_DOUBLE_EQ(t.values.back(), 12.5);
}

TEST(NiceTicks, ABoundOnATickGetsNoExtraTick) {
  const auto t = nice_ticks(0.0, 100.0);
  EXPECT_DOUBLE_EQ(t.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.values.back(), 100.0);
}

TEST(NiceTicks, OneValueGetsARangeAroundIt) {
  const auto t = nice_ticks(5.0, 5.0);
  EXPECT_LT(t.values.front(), 5.0);
  EXPECT_GT(t.values.back(), 5.0);
}

TEST(NiceTicks, NonFiniteBoundsAreRefused) {
  EXPECT_THROW(nice_ticks(0.0, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(nice_ticks(-std::numeric_limits<double>::infinity(), 1.0), std::invalid_argument);
}

TEST(TickLabel, HasTheDecimalsTheStepNeedsAndNoMinusZero) {
  EXPECT_EQ(tick_label(200.0, 20.0), "200");
  EXPECT_EQ(tick_label(0.4, 0.2), "0.4");
  EXPECT_EQ(tick_label(7.5, 2.5), "7.5");
  EXPECT_EQ(tick_label(0.25, 0.05), "0.25");
  EXPECT_EQ(tick_label(-1e-12, 1.0), "0");
}

TEST(LinearScale, MapsTheDomainOntoTheRangeEvenBackwards) {
  const LinearScale x{0.0, 10.0, 100.0, 200.0};
  EXPECT_DOUBLE_EQ(x.px(5.0), 150.0);
  const LinearScale y{0.0, 10.0, 400.0, 100.0};  // y grows upwards on a y-down canvas
  EXPECT_DOUBLE_EQ(y.px(0.0), 400.0);
  EXPECT_DOUBLE_EQ(y.px(10.0), 100.0);
}

LineChart three_lines() {
  LineChart chart;
  chart.title = "Reward per episode";
  chart.x = {"episode", "number", false};
  chart.y = {"reward", "dimensionless", false};
  for (int s = 0; s < 3; ++s) {
    LineSeries series;
    series.label = "learner " + std::to_string(s);
    for (int e = 0; e < 5; ++e) series.points.push_back({static_cast<double>(e), static_cast<double>(s * 10 + e)});
    chart.series.push_back(series);
  }
  return chart;
}

TEST(LineChart, IsWellFormedWithOnePolylinePerSeriesAndTheLegendLabels) {
  const auto svg = render_line_chart(three_lines());
  const auto xml = parse_xml(svg);
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_EQ(group(*xml.root, "series").all("polyline").size(), 3u);
  const auto legend = group(*xml.root, "legend").texts();
  EXPECT_EQ(legend, (std::vector<std::string>{"learner 0", "learner 1", "learner 2"}));
  const auto texts = xml.root->texts();
  EXPECT_TRUE(contains(texts, "Reward per episode"));
  EXPECT_TRUE(contains(texts, "episode (number)"));
  EXPECT_TRUE(contains(texts, "reward (dimensionless)"));
  EXPECT_EQ(xml.root->all("title").front()->text, "Reward per episode");
}

TEST(LineChart, PointsAreScaledSoTheHigherValueIsHigherUp) {
  LineChart chart = three_lines();
  chart.series.resize(1);
  const auto xml = parse_xml(render_line_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto lines = group(*xml.root, "series").all("polyline");
  ASSERT_EQ(lines.size(), 1u);
  // "x,y x,y ...": y of the first point (reward 0) is below y of the last (reward 4).
  const std::string points = lines.front()->attribute("points");
  const double first_y = std::stod(points.substr(points.find(',') + 1));
  const double last_y = std::stod(points.substr(points.rfind(',') + 1));
  EXPECT_GT(first_y, last_y);
}

TEST(LineChart, OneSeriesHasNoLegend) {
  LineChart chart = three_lines();
  chart.series.resize(1);
  const auto xml = parse_xml(render_line_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_FALSE(has_group(*xml.root, "legend"));
}

TEST(LineChart, LabelsWithMarkupCharactersAreEscaped) {
  LineChart chart = three_lines();
  chart.series[0].label = "a<b & \"c\"";
  const auto xml = parse_xml(render_line_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_TRUE(contains(group(*xml.root, "legend").texts(), "a<b & \"c\""));
}

TEST(LineChart, ALongLegendLabelIsCutBetweenCharactersWithAnEllipsis) {
  LineChart chart = three_lines();
  std::string label;
  for (int i = 0; i < 40; ++i) label += "\u03b5";  // two bytes each in UTF-8
  chart.series[0].label = label;
  const auto xml = parse_xml(render_line_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const ChartStyle style;
  std::string expected;
  for (std::size_t i = 0; i + 1 < style.max_legend_chars; ++i) expected += "\u03b5";
  expected += "\u2026";
  EXPECT_EQ(group(*xml.root, "legend").texts().front(), expected);
}

TEST(LineChart, ColoursThatComeRoundAgainAreDashed) {
  LineChart chart = three_lines();
  while (chart.series.size() <= kChartPaletteSize) chart.series.push_back(chart.series.front());
  const auto xml = parse_xml(render_line_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto lines = group(*xml.root, "series").all("polyline");
  ASSERT_EQ(lines.size(), kChartPaletteSize + 1);
  EXPECT_EQ(lines.front()->attribute("stroke"), lines.back()->attribute("stroke"));
  EXPECT_TRUE(lines.front()->attribute("stroke-dasharray").empty());
  EXPECT_FALSE(lines.back()->attribute("stroke-dasharray").empty());
}

TEST(LineChart, ALegendTooLongForTheColumnSaysHowManyAreLeftOut) {
  LineChart chart = three_lines();
  while (chart.series.size() < 60) chart.series.push_back(chart.series.front());
  const auto xml = parse_xml(render_line_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto legend = group(*xml.root, "legend").texts();
  ASSERT_FALSE(legend.empty());
  EXPECT_LT(legend.size(), 60u);
  EXPECT_EQ(legend.back(), "... and " + std::to_string(60 - (legend.size() - 1)) + " more");
}

BarChart grouped_bars() {
  BarChart chart;
  chart.title = "Energy by goods";
  chart.category_name = "policy";
  chart.categories = {"dstar-lite", "shortest"};
  chart.y = {"energy", "kJ", true};
  chart.series = {{"delivered", {10.0, 20.0}, {1.0, 2.0}, ""},
                  {"relocated", {5.0, 8.0}, {0.5, std::numeric_limits<double>::quiet_NaN()}, ""}};
  return chart;
}

TEST(BarChart, GroupedBarsHaveOneRectPerValueAndThreeLinesPerErrorBar) {
  const auto xml = parse_xml(render_bar_chart(grouped_bars()));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto bars = group(*xml.root, "bars").all("rect");
  ASSERT_EQ(bars.size(), 4u);
  // Bar heights are proportional to the values (all start at 0).
  EXPECT_NEAR(number_attribute(*bars[1], "height") / number_attribute(*bars[0], "height"), 2.0, 0.01);
  // The NaN half-width draws no error bar: 3 whiskers x 3 lines.
  EXPECT_EQ(group(*xml.root, "error-bars").all("line").size(), 9u);
  const auto texts = xml.root->texts();
  EXPECT_TRUE(contains(texts, "dstar-lite"));
  EXPECT_TRUE(contains(texts, "energy (kJ)"));
  EXPECT_TRUE(contains(texts, "policy"));
  EXPECT_EQ(group(*xml.root, "legend").texts(), (std::vector<std::string>{"delivered", "relocated"}));
}

TEST(BarChart, TheErrorBarSpansTheHalfWidthAboveAndBelowTheMean) {
  BarChart chart = grouped_bars();
  chart.series.resize(1);
  const auto xml = parse_xml(render_bar_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto bar = group(*xml.root, "bars").all("rect").front();
  const auto whisker = group(*xml.root, "error-bars").all("line").front();
  const double px_per_kj = number_attribute(*bar, "height") / 10.0;
  const double span_px = std::abs(number_attribute(*whisker, "y2") - number_attribute(*whisker, "y1"));
  EXPECT_NEAR(span_px, 2.0 * 1.0 * px_per_kj, 0.05);
  EXPECT_NEAR(std::min(number_attribute(*whisker, "y1"), number_attribute(*whisker, "y2")),
              number_attribute(*bar, "y") - px_per_kj, 0.05);
}

TEST(BarChart, StackedBarsSitOnEachOther) {
  BarChart chart = grouped_bars();
  chart.stacked = true;
  for (auto& s : chart.series) s.error_half_width.clear();
  const auto xml = parse_xml(render_bar_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto bars = group(*xml.root, "bars").all("rect");
  ASSERT_EQ(bars.size(), 4u);  // delivered x 2 categories, then relocated x 2
  const auto& lower = *bars[0];
  const auto& upper = *bars[2];
  EXPECT_NEAR(number_attribute(upper, "y") + number_attribute(upper, "height"), number_attribute(lower, "y"), 0.01);
  EXPECT_DOUBLE_EQ(number_attribute(upper, "x"), number_attribute(lower, "x"));
  EXPECT_TRUE(group(*xml.root, "error-bars").all("line").empty());
}

TEST(BarChart, ASeriesOfTheWrongLengthIsRefused) {
  BarChart chart = grouped_bars();
  chart.series[0].values.pop_back();
  EXPECT_THROW(render_bar_chart(chart), std::invalid_argument);
}

TEST(StepChart, EachSeriesIsAFilledAreaWithItsOutline) {
  StepChart chart;
  chart.title = "Orders per hour";
  chart.x = {"time", "h", true};
  chart.y = {"orders", "orders/h", true};
  chart.series = {{"completed", {0.0, 1.0, 2.0}, {30.0, 10.0}, ""}, {"refused", {0.0, 1.0, 2.0}, {2.0, 0.0}, ""}};
  const auto xml = parse_xml(render_step_chart(chart));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto shapes = group(*xml.root, "series").all("polyline");
  ASSERT_EQ(shapes.size(), 4u);
  EXPECT_FALSE(shapes[0]->attribute("fill").empty());
  EXPECT_EQ(shapes[1]->attribute("fill"), "none");
  EXPECT_EQ(group(*xml.root, "legend").texts(), (std::vector<std::string>{"completed", "refused"}));
  EXPECT_TRUE(contains(xml.root->texts(), "orders (orders/h)"));
}

TEST(StepChart, EdgesMustBeOneMoreThanValues) {
  StepChart chart;
  chart.series = {{"bad", {0.0, 1.0}, {1.0, 2.0}, ""}};
  EXPECT_THROW(render_step_chart(chart), std::invalid_argument);
}

TEST(XmlCheck, RefusesWhatIsNotWellFormed) {
  EXPECT_TRUE(parse_xml("<?xml version=\"1.0\"?>\n<a x=\"1\"><b/>t &amp; u</a>\n").ok());
  EXPECT_FALSE(parse_xml("<a><b></a></b>").ok());
  EXPECT_FALSE(parse_xml("<a x=1/>").ok());
  EXPECT_FALSE(parse_xml("<a x=\"1\" x=\"2\"/>").ok());
  EXPECT_FALSE(parse_xml("<a>&nbsp;</a>").ok());
  EXPECT_FALSE(parse_xml("<a>x & y</a>").ok());
  EXPECT_FALSE(parse_xml("<a/><b/>").ok());
  EXPECT_FALSE(parse_xml("<a>").ok());
  EXPECT_FALSE(parse_xml("<a x=\"<\"/>").ok());
  EXPECT_FALSE(parse_xml("text<a/>").ok());
}

}  // namespace
}  // namespace agvsim
