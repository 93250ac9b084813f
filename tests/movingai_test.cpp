// MovingAI grid maps as 4-connected waypoint grids, and .scen files as tasks.
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/connectivity.hpp"
#include "agvsim/policies/shortest_policy.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kData = std::string(AGVSIM_TEST_DATA_DIR) + "/io";
// tiny.map, 5 wide and 4 high:
//   ..@..
//   .T...
//   ...@.
//   @....
const std::string kTinyMap = kData + "/tiny.map";

std::string map_text(const std::string& rows, const std::string& size = "height 2\nwidth 3\n") {
  return "type octile\n" + size + "map\n" + rows;
}

TEST(MovingAiMap, PassableCellsBecomeWaypointsJoinedToTheirFourNeighbours) {
  const Layout layout = load_movingai_map(kTinyMap);
  EXPECT_EQ(layout.node_count(), 16u);
  EXPECT_EQ(layout.aisle_count(), 18u);  // 9 horizontal + 9 vertical neighbour pairs
  EXPECT_EQ(layout.outline().width_m, 5.0);
  EXPECT_EQ(layout.outline().height_m, 4.0);
  EXPECT_TRUE(layout.obstacles().empty());
  for (const auto& aisle : layout.aisles()) {
    EXPECT_EQ(aisle.length_m, 1.0);
    EXPECT_EQ(aisle.direction, AisleDirection::both);
    EXPECT_EQ(aisle.lanes, 1);
  }
  EXPECT_EQ(layout.nodes_of_kind(NodeKind::waypoint).size(), 16u);
}

TEST(MovingAiMap, NodeIdsNameRowAndColumnAndNorthIsUp) {
  const Layout layout = load_movingai_map(kTinyMap);
  ASSERT_TRUE(layout.find("r0c0").has_value());
  EXPECT_EQ(layout.node(*layout.find("r0c0")).position, (Point{0.0, 3.0}));
  EXPECT_EQ(layout.node(*layout.find("r3c4")).position, (Point{4.0, 0.0}));
  EXPECT_EQ(layout.node(*layout.find("r1c3")).position, (Point{3.0, 2.0}));
  for (const char* blocked : {"r0c2", "r1c1", "r2c3", "r3c0"}) {
    EXPECT_FALSE(layout.find(blocked).has_value()) << blocked;
  }
  EXPECT_TRUE(layout.arc_between(*layout.find("r0c0"), *layout.find("r0c1")).has_value());
  EXPECT_TRUE(layout.arc_between(*layout.find("r0c0"), *layout.find("r1c0")).has_value());
  EXPECT_FALSE(layout.arc_between(*layout.find("r0c1"), *layout.find("r1c2")).has_value());
}

TEST(MovingAiMap, SwampIsPassableAndWaterIsNot) {
  test::ScratchFolder dir;
  const auto path = dir.write("terrain.map", map_text("GSW\n@O.\n"));
  const Layout layout = load_movingai_map(path);
  EXPECT_EQ(layout.node_count(), 3u);
  EXPECT_TRUE(layout.find("r0c1").has_value());
  EXPECT_FALSE(layout.find("r0c2").has_value());
  EXPECT_EQ(weak_component_count(layout), 2u);  // r1c2 is cut off by the water
  EXPECT_EQ(strong_component_count(layout), 2u);
}

TEST(MovingAiMap, CrlfLinesReadLikeLf) {
  test::ScratchFolder dir;
  const auto path = dir.write("crlf.map", "type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n...\r\n.@.\r\n");
  EXPECT_EQ(load_movingai_map(path).node_count(), 5u);
}

TEST(MovingAiMap, LoadLayoutChoosesTheMapReaderByExtension) {
  EXPECT_EQ(load_layout(kTinyMap).node_count(), 16u);
}

class MovingAiMapErrors : public ::testing::Test {
 protected:
  std::vector<std::string> problems(const std::string& text, const LayoutLimits& limits = {}) {
    dir_.write("bad.map", text);
    return diagnostics_of([&] { load_movingai_map(path_, limits); });
  }
  std::string at(std::size_t line) const { return path_ + ":" + std::to_string(line) + ": "; }

  test::ScratchFolder dir_;
  std::string path_ = dir_.path("bad.map");
};

TEST_F(MovingAiMapErrors, RefusesAnotherMapType) {
  EXPECT_TRUE(has_diagnostic(problems("type tile\nheight 1\nwidth 1\nmap\n.\n"), at(1),
                             "map type 'tile' is not 'octile'"));
}

TEST_F(MovingAiMapErrors, RefusesAMissingHeightAndAnUnknownHeaderLine) {
  const auto lines = problems("type octile\nwidth 3\ndepth 4\nmap\n...\n");
  EXPECT_TRUE(has_diagnostic(lines, at(3), "unknown header line 'depth 4'"));
  EXPECT_TRUE(has_diagnostic(lines, at(4), "missing 'height' before 'map'"));
}

TEST_F(MovingAiMapErrors, RefusesANonPositiveSize) {
  EXPECT_TRUE(has_diagnostic(problems(map_text("", "height 0\nwidth 3\n")), at(2),
                             "'0' is not a positive whole number"));
}

TEST_F(MovingAiMapErrors, RefusesAFileWithoutAMapLine) {
  EXPECT_TRUE(has_diagnostic(problems("type octile\nheight 1\nwidth 1\n"), path_ + ": ",
                             "no 'map' line"));
}

TEST_F(MovingAiMapErrors, RefusesARowOfTheWrongLength) {
  EXPECT_TRUE(has_diagnostic(problems(map_text("...\n....\n")), at(6),
                             "map row 1 has 4 characters, expected 3"));
}

TEST_F(MovingAiMapErrors, RefusesAnUnknownCharacter) {
  EXPECT_TRUE(has_diagnostic(problems(map_text(".x.\n...\n")), at(5),
                             "unknown map character 'x' in column 1"));
}

TEST_F(MovingAiMapErrors, RefusesTooFewRowsAndTextAfterTheRows) {
  EXPECT_TRUE(has_diagnostic(problems(map_text("...\n")), at(5), "the map ends after 1 of 2 rows"));
  EXPECT_TRUE(has_diagnostic(problems(map_text("...\n...\n\n...\n")), at(8),
                             "text after the 2 map rows"));
}

TEST_F(MovingAiMapErrors, RefusesAHugeDeclaredSizeBeforeAllocating) {
  EXPECT_TRUE(has_diagnostic(problems(map_text("", "height 100000\nwidth 100000\n")), at(4),
                             "larger than the limit of 2000000 cells"));
  LayoutLimits limits;
  limits.max_grid_cells = 5;
  EXPECT_TRUE(has_diagnostic(problems(map_text("...\n...\n"), limits), at(4),
                             "map of 2 x 3 cells is larger than the limit of 5 cells"));
}

TEST_F(MovingAiMapErrors, ReportsEveryBadRow) {
  const auto lines = problems(map_text("..\n.?.\n", "height 2\nwidth 3\n"));
  EXPECT_EQ(lines.size(), 2u);
  EXPECT_TRUE(has_diagnostic(lines, at(5), "has 2 characters"));
  EXPECT_TRUE(has_diagnostic(lines, at(6), "unknown map character '?'"));
}

TEST_F(MovingAiMapErrors, QuotesAGarbledHeaderLineWithItsControlCharactersAsCodesAndCutShort) {
  const std::string garbled = "de\x1b[2Jpth " + std::string(500, 'x');
  const auto lines = problems("type octile\n" + garbled + "\nheight 1\nwidth 1\nmap\n.\n");
  ASSERT_TRUE(has_diagnostic(lines, at(2), "unknown header line 'deU+001B[2Jpth xxx"));
  for (const std::string& line : lines) {
    EXPECT_EQ(line.find('\x1b'), std::string::npos) << "the escape reached the message";
    EXPECT_LT(line.size(), at(2).size() + 150) << line;
  }
  EXPECT_TRUE(has_diagnostic(lines, at(2), "... (510 bytes)"));
}

TEST(MovingAiScen, EachLineBecomesARelocationFromStartToGoal) {
  const Layout layout = load_movingai_map(kTinyMap);
  const auto tasks = load_movingai_scen(kData + "/tiny.scen", layout);
  ASSERT_EQ(tasks.size(), 3u);
  EXPECT_EQ(tasks[0].id, "s1");
  EXPECT_EQ(tasks[0].type, TaskType::relocated);
  EXPECT_EQ(tasks[0].load_name, "r0c0");  // x = column 0, y = row 0
  EXPECT_EQ(tasks[0].unload_name, "r3c4");
  EXPECT_EQ(tasks[0].load_nodes, std::vector<NodeIndex>{*layout.find("r0c0")});
  EXPECT_EQ(tasks[0].unload_nodes, std::vector<NodeIndex>{*layout.find("r3c4")});
  EXPECT_EQ(tasks[2].id, "s3");
  EXPECT_EQ(tasks[2].load_name, "r2c2");
  EXPECT_EQ(tasks[2].unload_name, "r1c3");
}

TEST(MovingAiScen, MaxTasksKeepsTheFirstLines) {
  const Layout layout = load_movingai_map(kTinyMap);
  const auto tasks = load_movingai_scen(kData + "/tiny.scen", layout, 2);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[1].id, "s2");
}

TEST(MovingAiScen, SpaceSeparatedLinesAndVersionOnePointZeroAreAccepted) {
  test::ScratchFolder dir;
  const auto path = dir.write("spaces.scen", "version 1.0\n0 tiny.map 5 4  1 0   4 0 3\n");
  const auto tasks = load_movingai_scen(path, load_movingai_map(kTinyMap));
  ASSERT_EQ(tasks.size(), 1u);
  EXPECT_EQ(tasks[0].unload_name, "r0c4");
}

class MovingAiScenErrors : public ::testing::Test {
 protected:
  std::vector<std::string> problems(const std::string& text, const Layout& layout) {
    dir_.write("bad.scen", text);
    return diagnostics_of([&] { load_movingai_scen(path_, layout); });
  }
  std::vector<std::string> problems(const std::string& text) { return problems(text, tiny_); }
  std::string at(std::size_t line) const { return path_ + ":" + std::to_string(line) + ": "; }

  test::ScratchFolder dir_;
  std::string path_ = dir_.path("bad.scen");
  Layout tiny_ = load_movingai_map(kTinyMap);
};

TEST_F(MovingAiScenErrors, RefusesAMissingVersionLine) {
  EXPECT_TRUE(has_diagnostic(problems("0\ttiny.map\t5\t4\t0\t0\t4\t3\t7\n"), at(1),
                             "expected 'version 1'"));
}

TEST_F(MovingAiScenErrors, RefusesABlockedCell) {
  EXPECT_TRUE(has_diagnostic(problems("version 1\n0\ttiny.map\t5\t4\t2\t0\t4\t3\t7\n"), at(2),
                             "start cell (2, 0) is blocked"));
}

TEST_F(MovingAiScenErrors, RefusesACellOutsideTheMap) {
  EXPECT_TRUE(has_diagnostic(problems("version 1\n0\ttiny.map\t5\t4\t0\t0\t5\t3\t7\n"), at(2),
                             "goal (5, 3) is outside the 5 x 4 map"));
}

TEST_F(MovingAiScenErrors, RefusesAScenarioForAnotherMapSize) {
  EXPECT_TRUE(has_diagnostic(problems("version 1\n0\tother.map\t6\t4\t0\t0\t1\t0\t1\n"), at(2),
                             "scenario is for a 6 x 4 map but the layout is 5 x 4"));
}

TEST_F(MovingAiScenErrors, RefusesAWrongFieldCountAndBadNumbers) {
  const auto lines = problems("version 1\n0\ttiny.map\t5\t4\t0\t0\t4\t3\n"
                              "0\ttiny.map\t5\t4\t0\t-1\t4\t3\t7\n"
                              "0\ttiny.map\t5\t4\t0\t0\t4\t3\tfar\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "expected 9 fields"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "field 6 '-1' is not a whole number >= 0"));
  EXPECT_TRUE(has_diagnostic(lines, at(4), "optimal length 'far' is not a finite number"));
}

TEST_F(MovingAiScenErrors, RefusesAGoalThatCannotBeReached) {
  test::ScratchFolder maps;
  const Layout split = load_movingai_map(maps.write("split.map", map_text(".@.\n.@.\n")));
  EXPECT_TRUE(has_diagnostic(problems("version 1\n0\tsplit.map\t3\t2\t0\t0\t2\t1\t3\n", split),
                             at(2), "goal r1c2 cannot be reached from start r0c0"));
}

}  // namespace
}  // namespace agvsim

namespace agvsim {
namespace {

TEST(MovingAiRun, WithoutParkSpotsEachAgvStartsWhereItsFirstTaskLoads) {
  const Layout layout = load_movingai_map(kTinyMap);
  const auto tasks = load_movingai_scen(kData + "/tiny.scen", layout);
  const auto homes = home_nodes_for(layout, tasks, tasks.size());
  ASSERT_EQ(homes.size(), 3u);
  EXPECT_EQ(homes[0], *layout.find("r0c0"));
  EXPECT_EQ(homes[2], *layout.find("r2c2"));
}

TEST(MovingAiRun, AnAgentDrivesFromItsStartCellToItsGoalAndBack) {
  const Layout layout = load_movingai_map(kTinyMap);
  const auto tasks = load_movingai_scen(kData + "/tiny.scen", layout, 1);
  ShortestPolicy policy(layout);
  Simulation sim(layout, tasks, SimulationConfig{}, policy);
  const RunResult result = sim.run();
  EXPECT_EQ(result.status, RunStatus::completed);
  EXPECT_EQ(result.tasks_completed, 1u);
  // r0c0 -> r3c4 is 7 cells of 1 m; there and back.
  EXPECT_DOUBLE_EQ(result.agvs[0].distance_m, 14.0);
}

TEST(MovingAiRun, TwoAgvsCannotStartOnOneCell) {
  const Layout layout = load_movingai_map(kTinyMap);
  auto tasks = load_movingai_scen(kData + "/tiny.scen", layout, 2);
  tasks[1].load_nodes = tasks[0].load_nodes;
  EXPECT_THROW((void)home_nodes_for(layout, tasks, 2), std::invalid_argument);
}

}  // namespace
}  // namespace agvsim
