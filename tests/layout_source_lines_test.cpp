// The source map of the readers: which line of which file each node, aisle
// and task came from (LayoutSourceLines, the task_lines overloads), so
// checks on the built layout can say file:line.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace agvsim {
namespace {

using Lines = std::vector<std::size_t>;

TEST(LayoutSourceLines, AFolderGivesTheLineOfEveryNodeAndAisleRow) {
  test::ScratchFolder dir;
  // A blank line: lines are not row numbers. (A quoted field over two lines
  // would be too, but ids and aliases may not hold a line break.)
  dir.write("nodes.csv", "id,kind,x_m,y_m,aliases\nP1,park,0,0,\n\nA,waypoint,3,0,\"Dock\"\nB,rack,3,4,\"R\"\n");
  dir.write("edges.csv", "from,to\n\nP1,A\nA,B\n");
  LayoutSourceLines lines;
  const Layout layout = load_layout(dir.path(), {}, &lines);
  ASSERT_EQ(layout.node_count(), 3u);
  EXPECT_EQ(lines.nodes_file, dir.path("nodes.csv"));
  EXPECT_EQ(lines.edges_file, dir.path("edges.csv"));
  EXPECT_EQ(lines.node_line, (Lines{2, 4, 5}));
  EXPECT_EQ(lines.aisle_line, (Lines{3, 4}));
}

TEST(LayoutSourceLines, AMovingAiMapGivesTheLineOfEachCellsGridRow) {
  test::ScratchFolder dir;
  const auto map = dir.write("tiny.map", "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n");
  LayoutSourceLines lines;
  const Layout layout = load_layout(map, {}, &lines);
  EXPECT_EQ(lines.nodes_file, map);
  EXPECT_EQ(lines.edges_file, map);
  // Cells r0c0, r0c2 on line 5; r1c0..r1c2 on line 6.
  EXPECT_EQ(lines.node_line, (Lines{5, 5, 6, 6, 6}));
  // r0c0-r1c0 and r0c2-r1c2 from row 0, r1c0-r1c1 and r1c1-r1c2 from row 1.
  ASSERT_EQ(layout.aisle_count(), 4u);
  EXPECT_EQ(lines.aisle_line, (Lines{5, 5, 6, 6}));
}

TEST(LayoutSourceLines, TheOldSignaturesStillLoad) {
  test::ScratchFolder dir;
  dir.write("nodes.csv", "id,kind,x_m,y_m\nP1,park,0,0\nA,waypoint,3,0\n");
  dir.write("edges.csv", "from,to\nP1,A\n");
  EXPECT_EQ(load_layout(dir.path()).node_count(), 2u);
  EXPECT_EQ(load_layout_folder(dir.path(), LayoutLimits{}).aisle_count(), 1u);
}

TEST(TaskSourceLines, TasksCsvGivesEachTasksLine) {
  test::ScratchFolder dir;
  dir.write("nodes.csv", "id,kind,x_m,y_m\nP1,park,0,0\nA,waypoint,3,0\n");
  dir.write("edges.csv", "from,to\nP1,A\n");
  const Layout layout = load_layout(dir.path());
  const auto path = dir.write("tasks.csv", "id,type,load,unload\n\nt1,delivered,P1,A\nt2,delivered,A,P1\n");
  Lines lines{99};  // cleared first
  const auto tasks = load_tasks(path, layout, {}, &lines);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(lines, (Lines{3, 4}));
}

TEST(TaskSourceLines, AScenarioGivesEachEntrysLine) {
  test::ScratchFolder dir;
  const auto map = dir.write("tiny.map", "type octile\nheight 2\nwidth 3\nmap\n.@.\n...\n");
  const Layout layout = load_layout(map);
  const auto scen = dir.write("tiny.scen", "version 1\n0\ttiny.map\t3\t2\t0\t0\t2\t0\t4\n\n"
                                           "0\ttiny.map\t3\t2\t0\t1\t2\t1\t2\n");
  Lines lines;
  const auto tasks = load_movingai_scen(scen, layout, 0, &lines);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(lines, (Lines{2, 4}));
}

}  // namespace
}  // namespace agvsim
