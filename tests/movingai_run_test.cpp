// MovingAI maps that run: a .scen's first N entries as tasks with the AGVs at
// their start cells, through the run pipeline with every classical policy,
// and the sidecar MAP.map.kinds.csv that makes cells park spots, doors...
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/runner/run_pipeline.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

// 8 wide, 6 high: two rack rows with a gap, open aisles round them.
constexpr const char* kSmallMap =
    "type octile\nheight 6\nwidth 8\nmap\n"
    "........\n"
    ".@@.@@@.\n"
    "........\n"
    "........\n"
    ".@@@.@@.\n"
    "........\n";
// Four agents from the corners across the racks: start x/y, goal x/y (x the column, y the row from the top).
constexpr const char* kSmallScen =
    "version 1\n"
    "0\tsmall.map\t8\t6\t0\t0\t7\t3\t10\n"
    "0\tsmall.map\t8\t6\t7\t0\t0\t2\t9\n"
    "0\tsmall.map\t8\t6\t0\t5\t7\t2\t10\n"
    "0\tsmall.map\t8\t6\t7\t5\t3\t0\t9\n"
    "0\tsmall.map\t8\t6\t3\t2\t4\t3\t2\n";

class MovingAiScenRun : public ::testing::Test {
 protected:
  MovingAiScenRun() {
    map_ = dir_.write("small.map", kSmallMap);
    scen_ = dir_.write("small.scen", kSmallScen);
  }
  RunSpec spec(const char* policy, std::size_t agents) const {
    RunSpec s;
    s.layout = map_;
    s.tasks = scen_;
    s.policy = policy;
    s.shift.agvs = agents;
    return s;
  }
  test::ScratchFolder dir_;
  std::string map_, scen_;
};

TEST_F(MovingAiScenRun, TheFirstNEntriesRunToCompletionWithEveryClassicalPolicy) {
  for (const char* policy : {"shortest", "dstar-lite", "reserve"}) {
    SCOPED_TRACE(policy);
    PreparedRun prepared = prepare(spec(policy, 4));
    ASSERT_EQ(prepared.scenario->tasks.size(), 4u);
    EXPECT_EQ(prepared.scenario->agents, 4u);
    const ExecutedRun run = execute(prepared, nullptr);
    EXPECT_EQ(run.result.status, RunStatus::completed);
    EXPECT_EQ(run.result.tasks_completed, 4u);
    EXPECT_TRUE(run.violations.empty());
    EXPECT_TRUE(finished(run));
    // Each AGV starts at its entry's start cell.
    const Layout& layout = prepared.scenario->layout;
    const char* starts[] = {"r0c0", "r0c7", "r5c0", "r5c7"};
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(layout.node(run.result.agvs[i].home_node).id, starts[i]);
  }
}

TEST_F(MovingAiScenRun, LoadTasksReadsAScenNotAsCsv) {
  const Layout layout = load_movingai_map(map_);
  std::vector<std::size_t> lines;
  const auto tasks = load_tasks(scen_, layout, {}, &lines);
  ASSERT_EQ(tasks.size(), 5u);
  EXPECT_EQ(tasks[0].load_name, "r0c0");
  EXPECT_EQ(tasks[0].unload_name, "r3c7");
  EXPECT_EQ(lines, (std::vector<std::size_t>{2, 3, 4, 5, 6}));
}

TEST_F(MovingAiScenRun, SidecarKindsMakeCellsParksAndDoorsAndAgentsStillStartAtTheirStartCells) {
  dir_.write("small.map.kinds.csv", "x,y,kind\n3,1,park\n4,4,door\n7,1,charger\n");
  const Layout layout = load_movingai_map(map_);
  EXPECT_EQ(layout.node(*layout.find("r1c3")).kind, NodeKind::park);
  EXPECT_EQ(layout.node(*layout.find("r4c4")).kind, NodeKind::door);
  EXPECT_EQ(layout.node(*layout.find("r1c7")).kind, NodeKind::charger);
  EXPECT_EQ(layout.node(*layout.find("r0c0")).kind, NodeKind::waypoint);
  PreparedRun prepared = prepare(spec("reserve", 4));
  const ExecutedRun run = execute(prepared, nullptr);
  EXPECT_TRUE(finished(run));
  EXPECT_EQ(prepared.scenario->layout.node(run.result.agvs[3].home_node).id, "r5c7");
}

TEST_F(MovingAiScenRun, SidecarRefusalsNameTheirLine) {
  const std::string kinds = dir_.write("small.map.kinds.csv",
                                       "x,y,kind\n1,1,park\n9,0,park\n0,0,garage\n0,0,park\n0,0,door\n-1,2,park\n");
  const auto lines = diagnostics_of([&] { load_movingai_map(map_); });
  EXPECT_TRUE(has_diagnostic(lines, kinds + ":2: ", "cell (1, 1) is blocked on the map"));
  EXPECT_TRUE(has_diagnostic(lines, kinds + ":3: ", "cell (9, 0) is outside the 8 x 6 map"));
  EXPECT_TRUE(has_diagnostic(lines, kinds + ":4: ", "unknown node kind 'garage'"));
  EXPECT_TRUE(has_diagnostic(lines, kinds + ":6: ", "cell (0, 0) is given twice (first on line 5)"));
  EXPECT_TRUE(has_diagnostic(lines, kinds + ":7: ", "cell (-1, 2) is outside"));
  dir_.write("small.map.kinds.csv", "x,kind\n1,park\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_movingai_map(map_); }), kinds + ":1: ",
                             "missing required column 'y'"));
}

// The public benchmark (read from where the project keeps it, never copied).
TEST(MovingAiBenchmark, AWarehouseScenRunsItsFirstAgentsWithReserve) {
  const std::string dir = "/work/shared/benchmarks/movingai/";
  if (!std::filesystem::exists(dir + "warehouse-10-20-10-2-1.map")) GTEST_SKIP() << "benchmark maps not here";
  RunSpec spec;
  spec.layout = dir + "warehouse-10-20-10-2-1.map";
  spec.tasks = dir + "warehouse-10-20-10-2-1-even-1.scen";
  spec.policy = "reserve";
  spec.shift.agvs = 30;
  PreparedRun prepared = prepare(spec);
  const ExecutedRun run = execute(prepared, nullptr);
  EXPECT_EQ(run.result.tasks_completed, 30u);
  EXPECT_TRUE(finished(run));
}

}  // namespace
}  // namespace agvsim
