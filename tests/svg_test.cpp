// The SVG writer and the layout map: escaped text, balanced elements, north up.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/reports/layout_map.hpp"
#include "agvsim/reports/svg.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace agvsim {
namespace {

// A minimal XML check: every element closes in order, the only '&' start
// entities, and text holds no raw '<'. Returns the first problem, if any.
std::optional<std::string> xml_problem(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t i = 0;
  int roots = 0;
  while (i < xml.size()) {
    if (xml[i] == '&') {
      static const std::regex entity("^&(amp|lt|gt|quot|apos);");
      if (!std::regex_search(xml.substr(i, 6), entity)) return "bare & at " + std::to_string(i);
      ++i;
      continue;
    }
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    const auto end = xml.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = xml.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty()) return "empty tag";
    if (tag.front() == '?') continue;  // <?xml ... ?>
    if (tag.find('<') != std::string::npos) return "'<' inside tag " + tag;
    if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return "unbalanced </" + tag.substr(1) + ">";
      open.pop_back();
      continue;
    }
    const auto name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (open.empty()) ++roots;
    if (tag.back() != '/') open.push_back(name);
  }
  if (!open.empty()) return "unclosed <" + open.back() + ">";
  if (roots != 1) return "expected one root element, got " + std::to_string(roots);
  return std::nullopt;
}

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

TEST(XmlEscape, ReplacesTheFiveMarkupCharacters) {
  EXPECT_EQ(xml_escape(R"(a<b & "c" 'd'>)"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  EXPECT_EQ(xml_escape("Z01 -> W09 ü"), "Z01 -&gt; W09 ü");
  EXPECT_EQ(xml_escape(""), "");
}

TEST(SvgDocument, StartsWithTheXmlDeclarationAndDeclaresItsViewBox) {
  SvgDocument svg(120, 80);
  const auto out = svg.finish();
  EXPECT_EQ(out.rfind("<?xml", 0), 0u);
  EXPECT_NE(out.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"120\" height=\"80\" "
                     "viewBox=\"0 0 120 80\""),
            std::string::npos);
  EXPECT_EQ(xml_problem(out), std::nullopt);
}

TEST(SvgDocument, EscapesTextTitlesAndAttributeValues) {
  SvgDocument svg(100, 100);
  svg.title("R&D <lab>");
  svg.text(1, 2, "<script>alert('x')</script>", text_style(10, "#000"));
  svg.rect(0, 0, 5, 5, fill_style("\"red\""));
  const auto out = svg.finish();
  EXPECT_EQ(out.find("<script>"), std::string::npos);
  EXPECT_NE(out.find("&lt;script&gt;alert(&apos;x&apos;)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(out.find("<title>R&amp;D &lt;lab&gt;</title>"), std::string::npos);
  EXPECT_NE(out.find("fill=\"&quot;red&quot;\""), std::string::npos);
  EXPECT_EQ(xml_problem(out), std::nullopt);
}

TEST(SvgDocument, WritesEveryShapeAsOneBalancedElement) {
  SvgDocument svg(50, 50);
  svg.arrow_marker("arrow", "#00f", 6);
  svg.begin_group(stroke_style("#000", 1), "shapes");
  svg.rect(1, 2, 3, 4, fill_style("#eee", "#000", 0.5));
  svg.circle(10, 10, 2.5, fill_style("#f00"));
  svg.line({0, 0}, {5, 5}, stroke_style("#0f0", 1));
  const std::vector<SvgPoint> points = {{0, 0}, {2.25, 1}, {4, 0}};
  auto arrowed = stroke_style("#00f", 1);
  arrowed.marker_mid = "arrow";
  svg.polyline(points, arrowed);
  svg.text(3, 3, "label", text_style(8, "#222", "middle", "bold"));
  svg.end_group();
  const auto out = svg.finish();
  EXPECT_EQ(xml_problem(out), std::nullopt);
  EXPECT_NE(out.find("<rect x=\"1\" y=\"2\" width=\"3\" height=\"4\""), std::string::npos);
  EXPECT_NE(out.find("<circle cx=\"10\" cy=\"10\" r=\"2.5\""), std::string::npos);
  EXPECT_NE(out.find("points=\"0,0 2.25,1 4,0\""), std::string::npos);
  EXPECT_NE(out.find("marker-mid=\"url(#arrow)\""), std::string::npos);
  EXPECT_NE(out.find("<marker id=\"arrow\""), std::string::npos);
  EXPECT_NE(out.find("text-anchor=\"middle\""), std::string::npos);
}

TEST(SvgDocument, ClosesGroupsLeftOpenWhenFinished) {
  SvgDocument svg(10, 10);
  svg.begin_group();
  svg.begin_group();
  svg.circle(1, 1, 1, fill_style("#000"));
  const auto out = svg.finish();
  EXPECT_EQ(count(out, "<g"), 2u);
  EXPECT_EQ(count(out, "</g>"), 2u);
  EXPECT_EQ(xml_problem(out), std::nullopt);
}

TEST(XmlProblem, CatchesTheMistakesItIsMeantToCatch) {
  EXPECT_NE(xml_problem("<svg><g></svg>"), std::nullopt);
  EXPECT_NE(xml_problem("<svg>a & b</svg>"), std::nullopt);
  EXPECT_NE(xml_problem("<svg></svg><svg></svg>"), std::nullopt);
  EXPECT_EQ(xml_problem("<svg><g/><text>a &amp; b</text></svg>"), std::nullopt);
}

// Two nodes 10 m apart north-south joined one way, and a rack beside them.
Layout small_layout() {
  Layout layout;
  const auto south = layout.add_node({"S<1>", NodeKind::door, {2.0, 0.0}, {"Door"}});
  const auto north = layout.add_node({"N1", NodeKind::rack, {2.0, 10.0}, {}});
  Aisle aisle;
  aisle.from = south;
  aisle.to = north;
  aisle.length_m = 10.0;
  aisle.direction = AisleDirection::forward;
  layout.add_aisle(aisle);
  layout.add_obstacle({"R1", "rack", 3.0, 2.0, 2.0, 6.0});
  layout.set_outline({6.0, 12.0});
  return layout;
}

std::vector<double> circle_cy(const std::string& svg) {
  std::vector<double> out;
  static const std::regex circle("<circle cx=\"[-0-9.]+\" cy=\"([-0-9.]+)\"");
  for (std::sregex_iterator it(svg.begin(), svg.end(), circle), end; it != end; ++it) {
    out.push_back(std::stod((*it)[1].str()));
  }
  return out;
}

TEST(LayoutMap, DrawsNorthUpWithOneWayArrowsAndEscapedIds) {
  const auto layout = small_layout();
  LayoutMapOptions options;
  options.title = "small & simple";
  options.legend_width_px = 0.0;
  const auto out = render_layout_svg(layout, {}, options);
  ASSERT_EQ(xml_problem(out), std::nullopt);
  EXPECT_NE(out.find("<title>small &amp; simple</title>"), std::string::npos);
  EXPECT_NE(out.find("S&lt;1&gt;"), std::string::npos);
  EXPECT_NE(out.find(">N1<"), std::string::npos);
  EXPECT_NE(out.find(">R1<"), std::string::npos);
  EXPECT_NE(out.find("marker-mid=\"url(#one-way)\""), std::string::npos);
  // The first two circles are the nodes, in layout order: south must be drawn lower.
  const auto cy = circle_cy(out);
  ASSERT_GE(cy.size(), 2u);
  EXPECT_NEAR(cy[0] - cy[1], 10.0 * options.px_per_m, 1e-6);
}

TEST(LayoutMap, RingsTaskEndpointsWithTheTaskId) {
  const auto layout = small_layout();
  Task task;
  task.id = "07";
  task.load_nodes = {0};
  task.unload_nodes = {1};
  const std::vector<Task> tasks = {task};
  const auto with_tasks = render_layout_svg(layout, tasks);
  const auto without = render_layout_svg(layout);
  ASSERT_EQ(xml_problem(with_tasks), std::nullopt);
  EXPECT_EQ(count(with_tasks, ">T07<"), 2u);  // one label at the load, one at the unload
  EXPECT_EQ(count(without, ">T07<"), 0u);
  EXPECT_GT(count(with_tasks, "<circle"), count(without, "<circle"));
}

TEST(LayoutMap, RendersThePaperWarehouseAsWellFormedSvg) {
  const std::string folder = AGVSIM_SOURCE_DIR "/data/paper";
  const auto layout = load_layout_folder(folder);
  const auto tasks = load_tasks(folder + "/tasks.csv", layout);
  const auto out = render_layout_svg(layout, tasks);
  ASSERT_EQ(xml_problem(out), std::nullopt);
  EXPECT_GE(count(out, "<circle"), layout.node_count());
  EXPECT_NE(out.find(">A24<"), std::string::npos);
  EXPECT_NE(out.find(">R13-3<"), std::string::npos);
  EXPECT_NE(out.find(">T01-T12<"), std::string::npos);  // the doors load tasks 01..12
}

}  // namespace
}  // namespace agvsim
