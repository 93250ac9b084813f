// Layout folders: what a good folder gives, every problem a bad one is refused
// for (with file:line), and a write -> load round trip.
#include "agvsim/graph/connectivity.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kSmallWarehouse = std::string(AGVSIM_TEST_DATA_DIR) + "/io/small_warehouse";

// A valid 3-node layout; tests replace one file to make it bad.
constexpr const char* kNodes =
    "id,kind,x_m,y_m,aliases\n"
    "P1,park,0,0,\n"
    "A,waypoint,3,0,\n"
    "B,rack,3,4,Rack\n";
constexpr const char* kEdges =
    "from,to,length_m,direction,max_speed_mps,lanes\n"
    "P1,A,,,,\n"
    "A,B,,,,\n";

class LayoutFolderTest : public ::testing::Test {
 protected:
  std::string write_layout(const std::string& nodes = kNodes, const std::string& edges = kEdges) {
    dir_.write("nodes.csv", nodes);
    dir_.write("edges.csv", edges);
    return dir_.path();
  }
  std::string file(const std::string& name) const { return dir_.path(name); }
  // The prefix a diagnostic on `line` of `name` must start with.
  std::string at(const std::string& name, std::size_t line) const {
    return file(name) + ":" + std::to_string(line) + ": ";
  }
  std::vector<std::string> problems(const std::string& nodes, const std::string& edges = kEdges) {
    const std::string folder = write_layout(nodes, edges);
    return diagnostics_of([&] { load_layout_folder(folder); });
  }
  std::vector<std::string> edge_problems(const std::string& edge_rows) {
    return problems(kNodes, "from,to,length_m,direction,max_speed_mps,lanes\n" + edge_rows);
  }

  test::ScratchFolder dir_;
};

TEST(LayoutFolder, LoadsTheSmallWarehouse) {
  const Layout layout = load_layout_folder(kSmallWarehouse);
  EXPECT_EQ(layout.node_count(), 12u);
  EXPECT_EQ(layout.aisle_count(), 14u);
  EXPECT_EQ(layout.arc_count(), 26u);  // two forward aisles give one arc each
  ASSERT_EQ(layout.obstacles().size(), 1u);
  EXPECT_EQ(layout.obstacles()[0].id, "R1");
  EXPECT_EQ(layout.obstacles()[0].width_m, 4.0);
  EXPECT_TRUE(layout.has_explicit_outline());
  EXPECT_EQ(layout.outline().width_m, 20.0);
  EXPECT_EQ(layout.outline().height_m, 10.0);
  EXPECT_EQ(layout.resolve("Door").size(), 2u);
  EXPECT_EQ(layout.resolve("Dock"), layout.resolve("D1"));
  EXPECT_EQ(layout.nodes_of_kind(NodeKind::park).size(), 1u);

  const NodeIndex p1 = *layout.find("P1");
  const NodeIndex w1 = *layout.find("W1");
  const NodeIndex c1 = *layout.find("C1");
  EXPECT_DOUBLE_EQ(layout.arc_between(p1, w1)->length_m, 3.0);  // straight line by default
  EXPECT_DOUBLE_EQ(layout.arc_between(p1, c1)->length_m, 7.5);   // as written
  const NodeIndex w2 = *layout.find("W2");
  const NodeIndex d1 = *layout.find("D1");
  ASSERT_TRUE(layout.arc_between(w2, d1).has_value());
  EXPECT_FALSE(layout.arc_between(d1, w2).has_value());
  const Aisle& forward = layout.aisle(layout.arc_between(w2, d1)->aisle);
  EXPECT_EQ(forward.direction, AisleDirection::forward);
  EXPECT_EQ(forward.max_speed_mps, 1.5);
  EXPECT_EQ(forward.lanes, 2);
  EXPECT_EQ(layout.aisle(layout.arc_between(p1, w1)->aisle).max_speed_mps, kNoSpeedLimit);
}

TEST(LayoutFolder, ConnectivityOfTheSmallWarehouse) {
  const Layout layout = load_layout_folder(kSmallWarehouse);
  const NodeIndex parks[] = {*layout.find("P1")};
  const auto reached = reachable_from(layout, parks);
  EXPECT_EQ(std::count(reached.begin(), reached.end(), true), 12);
  EXPECT_EQ(strong_component_count(layout), 1u);  // the one-way loop W2 -> D1 -> D2 -> W3 closes
  EXPECT_EQ(weak_component_count(layout), 1u);
}

TEST_F(LayoutFolderTest, ColumnsMayComeInAnyOrderAndOptionalOnesMayBeLeftOut) {
  const Layout layout =
      load_layout_folder(write_layout("y_m,x_m,kind,id\n0,0,park,P1\n0,3,waypoint,A\n",
                                      "to,from\nA,P1\n"));
  EXPECT_EQ(layout.node(*layout.find("A")).position, (Point{3.0, 0.0}));
  EXPECT_EQ(layout.aisle(0).direction, AisleDirection::both);
  EXPECT_EQ(layout.aisle(0).lanes, 1);
}

TEST_F(LayoutFolderTest, WithoutLayoutCsvTheOutlineIsTheBoundingBoxWithItsMargin) {
  const Layout layout = load_layout_folder(write_layout());
  EXPECT_FALSE(layout.has_explicit_outline());
  EXPECT_EQ(layout.outline(), (Outline{3.0 + 2.0 * kOutlineMargin_m, 4.0 + 2.0 * kOutlineMargin_m,
                                       -kOutlineMargin_m, -kOutlineMargin_m}));
}

TEST_F(LayoutFolderTest, RefusesADuplicateNodeId) {
  const auto lines = problems(std::string(kNodes) + "A,waypoint,5,5,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 5), "duplicate node id 'A' (first on line 3)"));
}

TEST_F(LayoutFolderTest, RefusesAnUnknownNodeKind) {
  const auto lines = problems(std::string(kNodes) + "S,shelf,5,5,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 5), "unknown node kind 'shelf'"));
}

TEST_F(LayoutFolderTest, RefusesANonNumericCoordinate) {
  const auto lines = problems(std::string(kNodes) + "S,rack,five,5,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 5), "x_m 'five' is not a finite number"));
}

TEST_F(LayoutFolderTest, RefusesAnAliasThatIsANodeId) {
  const auto lines = problems(std::string(kNodes) + "C,rack,3,3,A\n");
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 5), "alias 'A' is also a node id (line 3)"));
}

TEST_F(LayoutFolderTest, RefusesAnEdgeToAnUnknownNode) {
  const auto lines = edge_problems("P1,A,,,,\nA,Z,,,,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 3), "to names an unknown node 'Z'"));
}

TEST_F(LayoutFolderTest, RefusesANonFiniteLength) {
  EXPECT_TRUE(has_diagnostic(edge_problems("P1,A,inf,,,\n"), at("edges.csv", 2),
                             "length_m 'inf' is not a finite number"));
}

TEST_F(LayoutFolderTest, RefusesANegativeOrZeroLength) {
  const auto lines = edge_problems("P1,A,-3,,,\nA,B,0,,,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 2), "length_m must be positive, got -3"));
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 3), "length_m must be positive, got 0"));
}

TEST_F(LayoutFolderTest, RefusesADefaultLengthOfZeroBetweenNodesAtOnePlace) {
  const auto lines = problems(std::string(kNodes) + "A2,waypoint,3,0,\n",
                              std::string(kEdges) + "A,A2,,,,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 4), "at the same position"));
}

TEST_F(LayoutFolderTest, RefusesALengthShorterThanTheStraightLine) {
  EXPECT_TRUE(has_diagnostic(edge_problems("P1,A,2.5,,,\n"), at("edges.csv", 2),
                             "length_m 2.5 is shorter than the straight-line distance 3.000"));
}

TEST_F(LayoutFolderTest, AcceptsALengthShorterOnlyByRounding) {
  // A-B is 4 m; P1-B is 5 m, written rounded down by less than the tolerance.
  const Layout layout = load_layout_folder(write_layout(kNodes, std::string(kEdges) + "P1,B,4.9995,,,\n"));
  EXPECT_DOUBLE_EQ(layout.aisle(2).length_m, 4.9995);
}

TEST_F(LayoutFolderTest, RefusesASelfLoop) {
  EXPECT_TRUE(has_diagnostic(edge_problems("P1,A,,,,\nA,A,1,,,\n"), at("edges.csv", 3),
                             "self-loop"));
}

TEST_F(LayoutFolderTest, RefusesABadDirection) {
  EXPECT_TRUE(has_diagnostic(edge_problems("P1,A,,backward,,\n"), at("edges.csv", 2),
                             "direction 'backward' is neither 'both' nor 'forward'"));
}

TEST_F(LayoutFolderTest, RefusesFewerThanOneLane) {
  const auto lines = edge_problems("P1,A,,,,0\nA,B,,,,1.5\n");
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 2), "lanes must be at least 1, got 0"));
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 3), "lanes '1.5' is not a whole number"));
}

TEST_F(LayoutFolderTest, RefusesANegativeOrZeroSpeedLimit) {
  const auto lines = edge_problems("P1,A,,,-1,\nA,B,,,0,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 2), "max_speed_mps must be positive, got -1"));
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 3), "max_speed_mps must be positive, got 0"));
}

TEST_F(LayoutFolderTest, RefusesTooManyFieldsInARow) {
  EXPECT_TRUE(has_diagnostic(edge_problems("P1,A,,,,,extra\n"), at("edges.csv", 2),
                             "too many fields: 7 in this row, the header names 6 columns"));
}

TEST_F(LayoutFolderTest, RefusesAMissingRequiredColumn) {
  EXPECT_TRUE(has_diagnostic(problems("id,x_m,y_m\nP1,0,0\n"), at("nodes.csv", 1),
                             "missing required column 'kind'"));
}

TEST_F(LayoutFolderTest, RefusesAnUnknownColumn) {
  EXPECT_TRUE(has_diagnostic(problems(kNodes, "from,to,width_m\nP1,A,1\n"), at("edges.csv", 1),
                             "unknown column 'width_m'"));
}

TEST_F(LayoutFolderTest, RefusesANodeInsideAnObstacle) {
  dir_.write("obstacles.csv", "id,kind,x_m,y_m,width_m,height_m\nO1,office,2,3,2,2\n");
  const auto lines = problems(kNodes, "from,to\nP1,A\n");
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 4), "node 'B' at (3, 4) is inside obstacle 'O1'"));
}

TEST_F(LayoutFolderTest, ANodeOnAnObstacleBorderIsOutsideIt) {
  dir_.write("obstacles.csv", "id,kind,x_m,y_m,width_m,height_m\nR1,rack,3,4,1,1\n");
  EXPECT_NO_THROW(load_layout_folder(write_layout()));
}

TEST_F(LayoutFolderTest, RefusesAnEdgeThroughAnObstacle) {
  dir_.write("obstacles.csv", "id,kind,x_m,y_m,width_m,height_m\nW,wall,1,-1,1,2\n");
  EXPECT_TRUE(has_diagnostic(problems(kNodes), at("edges.csv", 2),
                             "aisle 'P1'-'A' passes through obstacle 'W'"));
}

TEST_F(LayoutFolderTest, RefusesANodeOutsideTheOutline) {
  dir_.write("layout.csv", "width_m,height_m\n3,3\n");
  EXPECT_TRUE(has_diagnostic(problems(kNodes), at("nodes.csv", 4),
                             "node 'B' at (3, 4) is outside the outline 3 m x 3 m"));
}

TEST_F(LayoutFolderTest, AcceptsANegativeCoordinateWithoutAnOutline) {
  EXPECT_TRUE(problems(std::string(kNodes) + "N,waypoint,-1,0,\n").empty());
}

TEST_F(LayoutFolderTest, RefusesANegativeCoordinateOutsideAnOutlineFromTheOrigin) {
  dir_.write("layout.csv", "width_m,height_m\n5,5\n");
  EXPECT_TRUE(has_diagnostic(problems(std::string(kNodes) + "N,waypoint,-1,0,\n"),
                             at("nodes.csv", 5), "is outside the outline 5 m x 5 m from (0, 0) to (5, 5)"));
}

TEST_F(LayoutFolderTest, RefusesABadOutline) {
  dir_.write("layout.csv", "width_m,height_m\n0,10\n5,5\n");
  const auto lines = problems(kNodes);
  EXPECT_TRUE(has_diagnostic(lines, at("layout.csv", 2), "width_m must be positive"));
  EXPECT_TRUE(has_diagnostic(lines, at("layout.csv", 3), "only one row"));
}

TEST_F(LayoutFolderTest, RefusesABadObstacle) {
  dir_.write("obstacles.csv",
             "id,kind,x_m,y_m,width_m,height_m\nO1,rack,5,5,-1,1\nO1,rack,7,7,1,1\n");
  const auto lines = problems(kNodes);
  EXPECT_TRUE(has_diagnostic(lines, at("obstacles.csv", 2), "width_m must be positive"));
  EXPECT_TRUE(has_diagnostic(lines, at("obstacles.csv", 3), "duplicate obstacle id 'O1'"));
}

TEST_F(LayoutFolderTest, ReportsEveryProblemOfEveryFile) {
  const auto lines = problems(std::string(kNodes) + "A,waypoint,1,1,\nX,tower,1,1,\n",
                              std::string(kEdges) + "A,Q,,,,\nB,A,,sideways,,\n");
  EXPECT_EQ(lines.size(), 4u);
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 5), "duplicate node id"));
  EXPECT_TRUE(has_diagnostic(lines, at("nodes.csv", 6), "unknown node kind"));
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 4), "unknown node 'Q'"));
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 5), "direction 'sideways'"));
}

TEST_F(LayoutFolderTest, AnEdgeToARejectedNodeIsNotCalledUnknown) {
  const auto lines = problems(std::string(kNodes) + "X,tower,1,1,\n",
                              std::string(kEdges) + "A,X,,,,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("edges.csv", 4), "has problems in"));
}

TEST_F(LayoutFolderTest, CapsTheListAtFiftyAndSaysHowManyMore) {
  std::string nodes = kNodes;
  for (int i = 0; i < 80; ++i) nodes += "N" + std::to_string(i) + ",tower,1,1,\n";
  const auto lines = problems(nodes);
  ASSERT_EQ(lines.size(), 51u);
  EXPECT_NE(lines.back().find("30 more problems not shown"), std::string::npos) << lines.back();
}

TEST_F(LayoutFolderTest, RefusesMoreNodesThanTheLimit) {
  const std::string folder = write_layout();
  LayoutLimits limits;
  limits.max_nodes = 2;
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_layout_folder(folder, limits); }),
                             file("nodes.csv") + ": ", "more than the limit of 2"));
}

TEST_F(LayoutFolderTest, MissingEdgesFileIsNamed) {
  dir_.write("nodes.csv", kNodes);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_layout_folder(dir_.path()); }),
                             file("edges.csv") + ": ", "no such file"));
}

TEST_F(LayoutFolderTest, LoadLayoutRefusesWhatIsNeitherFolderNorMap) {
  const std::string text_file = dir_.write("layout.txt", "hello");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_layout(text_file); }), text_file + ": ",
                             "not a layout folder or .map file"));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_layout(dir_.path("nowhere")); }),
                             dir_.path("nowhere") + ": ", "not a layout folder or .map file"));
  EXPECT_EQ(load_layout(write_layout()).node_count(), 3u);
}

void expect_same_layout(const Layout& a, const Layout& b) {
  ASSERT_EQ(a.node_count(), b.node_count());
  for (NodeIndex n = 0; n < a.node_count(); ++n) {
    EXPECT_EQ(a.node(n).id, b.node(n).id);
    EXPECT_EQ(a.node(n).kind, b.node(n).kind);
    EXPECT_EQ(a.node(n).position, b.node(n).position);
    EXPECT_EQ(a.node(n).aliases, b.node(n).aliases);
  }
  ASSERT_EQ(a.aisle_count(), b.aisle_count());
  for (AisleIndex i = 0; i < a.aisle_count(); ++i) {
    EXPECT_EQ(a.aisle(i).from, b.aisle(i).from);
    EXPECT_EQ(a.aisle(i).to, b.aisle(i).to);
    EXPECT_EQ(a.aisle(i).length_m, b.aisle(i).length_m);
    EXPECT_EQ(a.aisle(i).direction, b.aisle(i).direction);
    EXPECT_EQ(a.aisle(i).max_speed_mps, b.aisle(i).max_speed_mps);
    EXPECT_EQ(a.aisle(i).lanes, b.aisle(i).lanes);
  }
  ASSERT_EQ(a.obstacles().size(), b.obstacles().size());
  for (std::size_t i = 0; i < a.obstacles().size(); ++i) {
    EXPECT_EQ(a.obstacles()[i].id, b.obstacles()[i].id);
    EXPECT_EQ(a.obstacles()[i].kind, b.obstacles()[i].kind);
    EXPECT_EQ(a.obstacles()[i].x_m, b.obstacles()[i].x_m);
    EXPECT_EQ(a.obstacles()[i].height_m, b.obstacles()[i].height_m);
  }
  EXPECT_EQ(a.has_explicit_outline(), b.has_explicit_outline());
  EXPECT_EQ(a.outline(), b.outline());
}

TEST(LayoutRoundTrip, WrittenFolderLoadsBackTheSame) {
  test::ScratchFolder dir;
  const Layout original = load_layout_folder(kSmallWarehouse);
  write_layout_folder(original, dir.path("copy"));
  expect_same_layout(original, load_layout_folder(dir.path("copy")));
}

TEST(LayoutRoundTrip, KeepsAwkwardIdsAndExactNumbers) {
  Layout layout;
  layout.add_node({"dock, \"north\"", NodeKind::door, {0.1, 1.0 / 3.0}, {"Door", "Bay 1"}});
  layout.add_node({" spaced ", NodeKind::park, {2.0, 0.0}, {}});
  layout.add_aisle({0, 1, 2.5, AisleDirection::forward, 0.8, 2});
  layout.add_obstacle({"wall,1", "concrete wall", 5.0, 5.0, 0.25, 3.0});
  test::ScratchFolder dir;
  write_layout_folder(layout, dir.path());
  EXPECT_FALSE(std::filesystem::exists(dir.path("layout.csv")));
  expect_same_layout(layout, load_layout_folder(dir.path()));

  layout.set_outline({12.0, 9.0});
  write_layout_folder(layout, dir.path());
  expect_same_layout(layout, load_layout_folder(dir.path()));
}

}  // namespace
}  // namespace agvsim
