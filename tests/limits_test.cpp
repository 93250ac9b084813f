// Inputs that would exhaust memory or time end with a message instead: the
// readers check sizes before they allocate, and a scenario no route can
// serve is refused before the run starts.
#include "agvsim/core/simulation.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "io_test_files.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

// A file of `bytes` bytes that takes no disk space: the readers must refuse it
// from its size alone, or the test would read (and hold) all of it.
std::string sparse_file(const test::ScratchFolder& dir, const std::string& name,
                        std::uintmax_t bytes) {
  const std::string path = dir.write(name, "");
  std::filesystem::resize_file(path, bytes);
  return path;
}

TEST(MapLimits, AHeaderClaimingTenThousandByTenThousandCellsIsRefusedAtTheMapLine) {
  test::ScratchFolder dir;
  // 10^8 cells would be 10^8 nodes and 2 * 10^8 aisles; the file itself is 40 bytes.
  const auto path = dir.write("huge.map", "type octile\nheight 10000\nwidth 10000\nmap\n");
  const auto lines = diagnostics_of([&] { load_movingai_map(path); });
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, path + ":4: ",
                             "map of 10000 x 10000 cells is larger than the limit of 2000000 cells"));
}

TEST(MapLimits, SizesWhoseProductOverflowsAreRefusedNotWrappedAround) {
  test::ScratchFolder dir;
  // 2^32 x 2^32 is 0 in 64-bit arithmetic: a product check alone would let it through.
  const auto path =
      dir.write("wrap.map", "type octile\nheight 4294967296\nwidth 4294967296\nmap\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_movingai_map(path); }), path + ":4: ",
                             "is larger than the limit of 2000000 cells"));
}

TEST(MapLimits, AMapFileLargerThanTheByteLimitIsRefusedUnread) {
  test::ScratchFolder dir;
  const std::uintmax_t bytes = LayoutLimits{}.max_map_bytes + 1;
  const auto path = sparse_file(dir, "big.map", bytes);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_movingai_map(path); }), path + ": ",
                             "file has " + std::to_string(bytes) + " bytes, more than the limit"));
}

TEST(TaskLimits, ATasksFileLargerThanTheByteLimitIsRefusedUnread) {
  test::ScratchFolder dir;
  const Layout layout = load_layout(kPaper);
  const std::uintmax_t bytes = CsvLimits{}.max_bytes + 1;  // 256 MiB + 1
  const auto path = sparse_file(dir, "tasks.csv", bytes);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_tasks(path, layout); }), path + ": ",
                             "more than the limit of " + std::to_string(CsvLimits{}.max_bytes)));
}

TEST(TaskLimits, AMillionLineTasksFileStopsAtTheRowLimitWithTheLineWhereItWasReached) {
  test::ScratchFolder dir;
  const Layout layout = load_layout(kPaper);
  const std::string path = dir.path("million.csv");
  {
    std::ofstream out(path, std::ios::binary);
    out << "id,type,load,unload,release_s\n";
    for (int i = 0; i < 1'000'000; ++i) out << 'T' << i << ",delivered,Door,A24," << i << '\n';
  }
  CsvLimits limits;
  limits.max_rows = 10'000;  // header + 9 999 tasks; the splitter stops at row 10 001
  const auto lines = diagnostics_of([&] { load_tasks(path, layout, limits); });
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, path + ":10001: ", "more than 10000 rows"));
}

TEST(TaskLimits, RowsWithTooManyFieldsAreRefusedAtTheFieldLimit) {
  test::ScratchFolder dir;
  const Layout layout = load_layout(kPaper);
  std::string row = "1,delivered,Door,A24";
  for (int i = 0; i < 100'000; ++i) row += ",";
  const auto path = dir.write("wide.csv", "id,type,load,unload\n" + row + "\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_tasks(path, layout); }), path + ":2: ",
                             "more than 64 fields in one row"));
}

// P1 - W1 - R1 is the part the fleet lives in; R2 - D2 is an island.
Layout layout_with_an_island() {
  Layout layout;
  const NodeIndex p1 = layout.add_node({"P1", NodeKind::park, {0.0, 0.0}, {}});
  const NodeIndex w1 = layout.add_node({"W1", NodeKind::waypoint, {2.0, 0.0}, {}});
  const NodeIndex r1 = layout.add_node({"R1", NodeKind::rack, {4.0, 0.0}, {}});
  const NodeIndex r2 = layout.add_node({"R2", NodeKind::rack, {0.0, 6.0}, {}});
  const NodeIndex d2 = layout.add_node({"D2", NodeKind::door, {4.0, 6.0}, {}});
  layout.add_aisle({p1, w1, 2.0});
  layout.add_aisle({w1, r1, 2.0});
  layout.add_aisle({r2, d2, 4.0});
  return layout;
}

TEST(UnreachableTasks, TheTaskReaderNamesEndpointsNoParkReaches) {
  test::ScratchFolder dir;
  const Layout layout = layout_with_an_island();
  const auto path = dir.write("tasks.csv", "id,type,load,unload\n1,relocated,R1,D2\n2,relocated,R2,D2\n");
  const auto lines = diagnostics_of([&] { load_tasks(path, layout); });
  EXPECT_TRUE(has_diagnostic(lines, path + ":2: ", "unload 'D2' cannot be reached from any park node"));
  EXPECT_TRUE(has_diagnostic(lines, path + ":2: ", "unload 'D2' cannot be reached from load 'R1'"));
  EXPECT_TRUE(has_diagnostic(lines, path + ":3: ", "load 'R2' cannot be reached from any park node"));
}

TEST(UnreachableTasks, TheEngineRefusesATaskNoRouteServesBeforeTheRunStarts) {
  const Layout layout = layout_with_an_island();
  Task task;
  task.id = "island";
  task.type = TaskType::relocated;
  task.load_name = "R1";
  task.unload_name = "D2";
  task.load_nodes = {*layout.find("R1")};
  task.unload_nodes = {*layout.find("D2")};
  task.agv = 0;
  auto policy = make_policy("dstar-lite", layout, 1);
  try {
    Simulation sim(layout, {task}, SimulationConfig{}, *policy);
    FAIL() << "a task whose unload no route reaches was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("task 'island' cannot be carried out"), std::string::npos)
        << error.what();
  }
}

class UnreachableTasksCli : public testing::CliTest {};

TEST_F(UnreachableTasksCli, SimulateExitsOneWithTheLineOfTheTaskAndRunsNothing) {
  write_layout_folder(layout_with_an_island(), path("island"));
  {
    std::ofstream(path("tasks.csv")) << "id,type,load,unload,agv\n1,relocated,R1,D2,1\n";
  }
  const auto run = agvsim("simulate --layout " + testing::quoted(path("island")) + " --tasks " +
                          testing::quoted(path("tasks.csv")) + " --db " +
                          testing::quoted(path("runs.db")));
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("tasks.csv:2: unload 'D2' cannot be reached"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(path("runs.db")));
}

}  // namespace
}  // namespace agvsim
