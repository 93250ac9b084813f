// Coordinates anywhere: a layout centred on the origin loads, an outline may
// have an origin of its own (layout.csv's min_x_m, min_y_m) and round-trips
// through write_layout_folder, old layout.csv files still mean (0, 0), and an
// absurd coordinate is refused at its line, quickly.
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/geometry.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kCross = std::string(AGVSIM_TEST_DATA_DIR) + "/io/cross";

constexpr const char* kNodes =
    "id,kind,x_m,y_m\n"
    "P1,park,-30,-5\n"
    "A,waypoint,-24,-5\n"
    "B,rack,31,12\n";
constexpr const char* kEdges = "from,to\nP1,A\nA,B\n";

class OutlineOrigin : public ::testing::Test {
 protected:
  std::string folder(const std::string& nodes = kNodes) {
    dir_.write("nodes.csv", nodes);
    dir_.write("edges.csv", kEdges);
    return dir_.path();
  }
  std::string at(const std::string& name, std::size_t line) const {
    return dir_.path(name) + ":" + std::to_string(line) + ": ";
  }
  test::ScratchFolder dir_;
};

TEST(CrossLayout, CentredOnTheOriginLoadsWithTheBoundingBoxAndItsMargin) {
  const Layout layout = load_layout_folder(kCross);
  EXPECT_EQ(layout.node_count(), 15u);
  EXPECT_FALSE(layout.has_explicit_outline());
  const Outline outline = layout.outline();
  EXPECT_EQ(outline.min_x_m, -8.0 - kOutlineMargin_m);
  EXPECT_EQ(outline.min_y_m, -8.0 - kOutlineMargin_m);
  EXPECT_EQ(outline.width_m, 16.0 + 2.0 * kOutlineMargin_m);
  EXPECT_EQ(outline.height_m, 16.0 + 2.0 * kOutlineMargin_m);
  for (const auto& node : layout.nodes()) EXPECT_TRUE(inside_outline(node.position, outline)) << node.id;
}

TEST(CrossLayout, TwelveTasksOnSixAgvsMeanAFleetOfSix) {
  Task named;
  named.agv = 5;  // AGV 6 in the file
  std::vector<Task> tasks(12, named);
  for (std::size_t t = 0; t < tasks.size(); ++t) tasks[t].agv = t % 6;
  EXPECT_EQ(fleet_size_for(tasks), 6u);
  // One task without an AGV: task i goes on AGV i, so one AGV per task again.
  tasks[3].agv.reset();
  EXPECT_EQ(fleet_size_for(tasks), 12u);
  tasks.resize(2);
  tasks[0].agv = 8;
  tasks[1].agv.reset();
  EXPECT_EQ(fleet_size_for(tasks), 9u);  // the highest named when it is more
  EXPECT_EQ(fleet_size_for({}), 0u);
}

TEST_F(OutlineOrigin, TheDefaultOutlineHoldsNegativeCoordinates) {
  const Layout layout = load_layout_folder(folder());
  const Outline outline = layout.outline();
  EXPECT_EQ(outline.min_x_m, -31.0);
  EXPECT_EQ(outline.min_y_m, -6.0);
  EXPECT_EQ(outline.max_x_m(), 32.0);
  EXPECT_EQ(outline.max_y_m(), 13.0);
}

TEST_F(OutlineOrigin, LayoutCsvGivesTheOriginAndItRoundTrips) {
  dir_.write("layout.csv", "min_x_m,min_y_m,width_m,height_m\n-40,-10,80,30\n");
  const Layout layout = load_layout_folder(folder());
  ASSERT_TRUE(layout.has_explicit_outline());
  EXPECT_EQ(layout.outline(), (Outline{80.0, 30.0, -40.0, -10.0}));
  test::ScratchFolder copy;
  write_layout_folder(layout, copy.path("copy"));
  const Layout back = load_layout_folder(copy.path("copy"));
  ASSERT_TRUE(back.has_explicit_outline());
  EXPECT_EQ(back.outline(), layout.outline());
  EXPECT_EQ(back.node(*back.find("P1")).position, (Point{-30.0, -5.0}));
}

TEST_F(OutlineOrigin, AnOldLayoutCsvMeansTheFloorFromTheOrigin) {
  dir_.write("layout.csv", "width_m,height_m\n40,20\n");
  const auto lines = diagnostics_of([&] { load_layout_folder(folder()); });
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 2),
                             "node 'P1' at (-30, -5) is outside the outline 40 m x 20 m from (0, 0) to (40, 20)"));
}

TEST_F(OutlineOrigin, ANodeOutsideAnOutlineWithAnOriginIsRefusedAtItsLine) {
  dir_.write("layout.csv", "width_m,height_m,min_x_m,min_y_m\n60,20,-25,-6\n");
  const auto lines = diagnostics_of([&] { load_layout_folder(folder()); });
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 2), "from (-25, -6) to (35, 14)"));
}

TEST_F(OutlineOrigin, AnAbsurdCoordinateIsRefusedQuicklyAtItsLine) {
  const auto started = std::chrono::steady_clock::now();
  const auto lines = diagnostics_of([&] { load_layout_folder(folder(std::string(kNodes) + "far,waypoint,1e200,0\n")); });
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(2));
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 5), "x_m 1e+200 is farther than 1e+06 m from the origin"));
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 5), "kMaxCoordinate_m"));
}

TEST_F(OutlineOrigin, AnAbsurdOutlineOrObstacleIsRefusedAtItsLine) {
  dir_.write("layout.csv", "width_m,height_m,min_x_m\n10,10,-2e6\n");
  dir_.write("obstacles.csv", "id,kind,x_m,y_m,width_m,height_m\nR,rack,0,0,1,1\nW,wall,999999,0,5,1\n");
  const auto lines = diagnostics_of([&] { load_layout_folder(folder()); });
  EXPECT_TRUE(has_diagnostic(lines, at("layout.csv", 2), "min_x_m -2000000 is farther than"));
  EXPECT_TRUE(has_diagnostic(lines, at("obstacles.csv", 3), "width_m 5 reaches 1000004 m from the origin"));
}

TEST(OutlineGeometry, InsideOutlineUsesTheOrigin) {
  const Outline outline{10.0, 4.0, -5.0, -2.0};
  EXPECT_TRUE(inside_outline({-5.0, -2.0}, outline));
  EXPECT_TRUE(inside_outline({5.0, 2.0}, outline));
  EXPECT_FALSE(inside_outline({5.1, 0.0}, outline));
  EXPECT_FALSE(inside_outline({0.0, -2.1}, outline));
}

TEST(OutlineGeometry, AnEmptyLayoutHasAnEmptyOutline) { EXPECT_EQ(Layout().outline(), Outline{}); }

}  // namespace
}  // namespace agvsim
