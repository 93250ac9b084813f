// Maps people can read: negative coordinates, legends and labels never cut
// off (every text inside the viewBox), texts in screen pixels (>= 9 px at the
// default scale), speed limits drawn beside their aisles without covering a
// label, control characters in ids still giving valid XML, and a layout at
// 1e200 m drawn quickly with a bounded number of ticks.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/reports/layout_map.hpp"
#include "support/figure_store.hpp"
#include "support/xml_check.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace agvsim {
namespace {

using test::expect_inside_view_box;
using test::parse_xml;
using test::XmlElement;

const std::string kCross = std::string(AGVSIM_TEST_DATA_DIR) + "/io/cross";
const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

double font_of(const XmlElement* text) { return std::stod(text->attribute("font-size")); }

void expect_readable(const XmlElement& root, double least_font_px) {
  for (const auto* text : root.all("text")) EXPECT_GE(font_of(text), least_font_px) << "'" << text->text << "'";
}

// The picture's box of an unrotated text as expect_inside_view_box guesses it.
struct Box {
  double left, top, right, bottom;
};
Box box_of(const XmlElement* t) {
  std::size_t characters = 0;
  for (const char c : t->text) characters += (static_cast<unsigned char>(c) & 0xC0U) == 0x80U ? 0 : 1;
  const double font = font_of(t), width = 0.6 * font * static_cast<double>(characters);
  const std::string anchor = t->attribute("text-anchor");
  const double x = std::stod(t->attribute("x")), y = std::stod(t->attribute("y"));
  const double left = anchor == "end" ? x - width : anchor == "middle" ? x - width / 2.0 : x;
  return {left, y - font, left + width, y};
}
bool overlap(const Box& a, const Box& b) {
  return a.left < b.right && b.left < a.right && a.top < b.bottom && b.top < a.bottom;
}

TEST(ReadableMap, TheCrossOnTheOriginIsWholeAndReadable) {
  const Layout layout = load_layout_folder(kCross);
  const auto tasks = load_tasks(kCross + "/tasks.csv", layout);
  const auto xml = parse_xml(render_layout_svg(layout, tasks));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_GT(expect_inside_view_box(*xml.root), 50u);
  expect_readable(*xml.root, 9.0);
  // Ticks on both sides of the origin, and the outline's origin in the summary.
  EXPECT_TRUE(test::shows(*xml.root, "-8"));
  EXPECT_TRUE(test::shows(*xml.root, "8"));
  EXPECT_TRUE(test::mentions(*xml.root, "18 x 18 m from (-9, -9)"));
  EXPECT_TRUE(test::shows(*xml.root, "DW"));
  EXPECT_TRUE(test::shows(*xml.root, "speed limit (m/s)"));
}

TEST(ReadableMap, SpeedLimitsStandBesideTheirAislesAndCoverNoLabel) {
  const Layout layout = load_layout_folder(kCross);
  const auto xml = parse_xml(render_layout_svg(layout));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto limits = test::group(*xml.root, "speed-limits").texts();
  EXPECT_EQ(limits, (std::vector<std::string>{"0.5", "0.8"}));
  EXPECT_EQ(test::group(*xml.root, "aisles").all("line").size(), layout.aisle_count() + 2);  // + 2 dashed limits
  for (const auto* limit : test::group(*xml.root, "speed-limits").all("text")) {
    for (const auto* label : test::group(*xml.root, "labels").all("text")) {
      EXPECT_FALSE(overlap(box_of(limit), box_of(label))) << limit->text << " covers " << label->text;
    }
  }
}

TEST(ReadableMap, ThePaperWarehouseAtTheDefaultScaleIsWholeAndReadable) {
  const Layout layout = load_layout_folder(kPaper);
  const auto tasks = load_tasks(kPaper + "/tasks.csv", layout);
  const auto xml = parse_xml(render_layout_svg(layout, tasks));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  expect_inside_view_box(*xml.root);
  expect_readable(*xml.root, 9.0);
  // Rack ids run along the racks, big enough to read.
  EXPECT_TRUE(test::shows(test::group(*xml.root, "obstacles"), "R13-3"));
}

TEST(ReadableMap, ASmallLayoutKeepsItsLegendAndBorderLabelsInside) {
  // The issue's case: a legend taller than the map, an obstacle kind at the
  // bottom of it, long ids on the outline's west and north border.
  Layout layout;
  layout.add_node({"PARK-WEST-LONG-NAME", NodeKind::park, {-3.0, 0.0}, {}});
  layout.add_node({"DOOR-NORTH-LONG-NAME", NodeKind::door, {0.0, 2.0}, {}});
  layout.add_node({"J", NodeKind::waypoint, {0.0, 0.0}, {}});
  layout.add_aisle({0, 2, 3.0});
  layout.add_aisle({2, 1, 2.0});
  layout.add_obstacle({"R", "rack", 1.0, 0.5, 1.0, 1.0});
  layout.add_obstacle({"O", "a very long obstacle kind from the file", 1.0, -1.0, 1.0, 1.0});
  Task task;
  task.id = "1";
  task.load_nodes = {0};
  task.unload_nodes = {1};
  const std::vector<Task> tasks = {task};
  for (const double scale : {4.0, 12.0, 40.0}) {
    LayoutMapOptions options;
    options.px_per_m = scale;
    const auto xml = parse_xml(render_layout_svg(layout, tasks, options));
    ASSERT_TRUE(xml.ok()) << xml.problem;
    SCOPED_TRACE(scale);
    expect_inside_view_box(*xml.root);
    expect_readable(*xml.root, 9.0);
    EXPECT_TRUE(test::shows(*xml.root, "rack"));
  }
}

TEST(ReadableMap, ControlCharactersInIdsGiveValidXml) {
  Layout layout;
  layout.add_node({std::string("A\x01" "B"), NodeKind::park, {0.0, 0.0}, {}});
  layout.add_node({std::string("C\x1F\x7F"), NodeKind::rack, {4.0, 0.0}, {std::string("bad\xFF" "utf8")}});
  layout.add_aisle({0, 1, 4.0});
  layout.add_obstacle({std::string("R\x02"), std::string("wall\x03"), 1.0, 1.0, 2.0, 1.0});
  LayoutMapOptions options;
  options.title = std::string("title\x04");
  const std::string svg = render_layout_svg(layout, {}, options);
  const auto xml = parse_xml(svg);
  ASSERT_TRUE(xml.ok()) << xml.problem;
  for (char c = 0x01; c < 0x20; ++c) {
    if (c != '\t' && c != '\n' && c != '\r') {
      EXPECT_EQ(svg.find(c), std::string::npos) << int(c);
    }
  }
  EXPECT_TRUE(test::shows(*xml.root, "A\xE2\x90\x81" "B"));  // U+2401, the picture of 0x01
  EXPECT_TRUE(test::shows(*xml.root, "bad\xEF\xBF\xBD" "utf8"));
  expect_inside_view_box(*xml.root);
}

TEST(ReadableMap, AFarAwayLayoutDrawsQuicklyWithFewTicks) {
  // The readers refuse this (kMaxCoordinate_m); the renderer must still not hang on a built layout.
  Layout layout;
  layout.add_node({"near", NodeKind::park, {0.0, 0.0}, {}});
  layout.add_node({"far", NodeKind::rack, {1e200, 0.0}, {}});
  layout.add_aisle({0, 1, 1e200});
  const auto started = std::chrono::steady_clock::now();
  const std::string svg = render_layout_svg(layout);
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(2));
  const auto xml = parse_xml(svg);
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_LT(xml.root->all("line").size(), 100u);
}

TEST(ReadableMap, TicksFollowTheExtent) {
  for (const double width_m : {3.0, 18.0, 82.0, 2000.0, 1.5e6}) {
    Layout layout;
    layout.add_node({"a", NodeKind::park, {-width_m / 2.0, 0.0}, {}});
    layout.add_node({"b", NodeKind::rack, {width_m / 2.0, 1.0}, {}});
    layout.add_aisle({0, 1, width_m + 1.0});
    const auto xml = parse_xml(render_layout_svg(layout));
    ASSERT_TRUE(xml.ok()) << xml.problem;
    SCOPED_TRACE(width_m);
    expect_inside_view_box(*xml.root);
    // Ticks: one short line per tick, some on each side, at most 20 + 1 per side.
    const auto lines = xml.root->all("line").size() - 1;  // the aisle
    EXPECT_GE(lines, 2u);
    EXPECT_LE(lines, 2u * 21u);
  }
}

}  // namespace
}  // namespace agvsim
