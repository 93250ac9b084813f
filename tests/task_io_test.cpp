// tasks.csv: endpoints by id or alias, the 1-based agv column, optional
// columns, every problem refused with its line, and writing it back.
#include "agvsim/core/order_stream.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kSmallWarehouse = std::string(AGVSIM_TEST_DATA_DIR) + "/io/small_warehouse";
constexpr const char* kHeader = "id,type,load,unload,release_s,payload_kg,agv\n";

class TaskFileTest : public ::testing::Test {
 protected:
  std::vector<std::string> problems(const std::string& text, const Layout& layout) {
    const std::string path = dir_.write("tasks.csv", text);
    return diagnostics_of([&] { load_tasks(path, layout); });
  }
  std::vector<std::string> problems(const std::string& rows) {
    return problems(kHeader + rows, warehouse_);
  }
  std::string at(std::size_t line) const {
    return dir_.path("tasks.csv") + ":" + std::to_string(line) + ": ";
  }

  test::ScratchFolder dir_;
  Layout warehouse_ = load_layout_folder(kSmallWarehouse);
};

TEST_F(TaskFileTest, ReadsTasksWithAliasesAndOneBasedAgv) {
  const auto tasks = load_tasks(kSmallWarehouse + "/tasks.csv", warehouse_);
  ASSERT_EQ(tasks.size(), 3u);
  const Task& t1 = tasks[0];
  EXPECT_EQ(t1.id, "t1");
  EXPECT_EQ(t1.type, TaskType::delivered);
  EXPECT_EQ(t1.load_name, "Door");
  EXPECT_EQ(t1.load_nodes, (std::vector<NodeIndex>{*warehouse_.find("D1"), *warehouse_.find("D2")}));
  EXPECT_EQ(t1.unload_nodes, (std::vector<NodeIndex>{*warehouse_.find("A1"), *warehouse_.find("A2")}));
  EXPECT_EQ(t1.payload_kg, 50.0);
  EXPECT_FALSE(t1.agv.has_value());
  const Task& t2 = tasks[1];
  EXPECT_EQ(t2.type, TaskType::transported);
  EXPECT_EQ(t2.load_nodes, std::vector<NodeIndex>{*warehouse_.find("A1")});
  EXPECT_EQ(t2.release_s, 10.5);
  EXPECT_FALSE(t2.payload_kg.has_value());
  EXPECT_EQ(t2.agv, std::size_t{1});  // "2" in the file
  EXPECT_EQ(tasks[2].type, TaskType::relocated);
  EXPECT_EQ(tasks[2].release_s, 20.0);
}

TEST_F(TaskFileTest, OptionalColumnsMayBeLeftOutAndDueAndPriorityAreKept) {
  const std::string path = dir_.write(
      "tasks.csv", "unload,id,load,type,due_s,priority\nA2,t1,A1,relocated,30,2\nA1,t2,A2,relocated,,\n");
  const auto tasks = load_tasks(path, warehouse_);
  ASSERT_EQ(tasks.size(), 2u);
  EXPECT_EQ(tasks[0].release_s, 0.0);
  EXPECT_EQ(tasks[0].unload_name, "A2");
  EXPECT_EQ(tasks[0].due_s, 30.0);
  EXPECT_EQ(tasks[0].priority, 2);
  EXPECT_FALSE(tasks[1].due_s.has_value());
  EXPECT_EQ(tasks[1].priority, 0);
}

TEST_F(TaskFileTest, RefusesAPriorityBeyondTheRangeOfInt) {
  const auto lines = problems(
      "id,type,load,unload,priority\nt1,delivered,A1,A2,99999999999\nt2,delivered,A1,A2,-3\n",
      warehouse_);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, at(2), "priority 99999999999 is out of range"));
}

TEST_F(TaskFileTest, HeaderOnlyMeansNoTasks) {
  const std::string path = dir_.write("tasks.csv", kHeader);
  EXPECT_TRUE(load_tasks(path, warehouse_).empty());
}

TEST_F(TaskFileTest, RefusesAnUnknownTaskType) {
  EXPECT_TRUE(has_diagnostic(problems("t1,shipped,A1,A2,,,\n"), at(2), "unknown task type 'shipped'"));
}

TEST_F(TaskFileTest, RefusesADuplicateTaskId) {
  EXPECT_TRUE(has_diagnostic(problems("t1,delivered,A1,A2,,,\nt1,delivered,A2,A1,,,\n"), at(3),
                             "duplicate task id 't1' (first on line 2)"));
}

TEST_F(TaskFileTest, RefusesAnEndpointThatDoesNotExist) {
  const auto lines = problems("t1,delivered,Gate,A2,,,\nt2,delivered,A1,Z9,,,\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "load 'Gate' is not a node id or alias"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "unload 'Z9' is not a node id or alias"));
}

TEST_F(TaskFileTest, RefusesAnAgvBelowOne) {
  const auto lines = problems("t1,delivered,A1,A2,,,0\nt2,delivered,A1,A2,,,-4\nt3,delivered,A1,A2,,,x\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "agv must be at least 1"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "agv must be at least 1"));
  EXPECT_TRUE(has_diagnostic(lines, at(4), "agv 'x' is not a whole number"));
}

TEST_F(TaskFileTest, RefusesNegativeReleaseAndPayload) {
  const auto lines = problems("t1,delivered,A1,A2,-1,,\nt2,delivered,A1,A2,,-5,\n");
  EXPECT_TRUE(has_diagnostic(lines, at(2), "release_s must not be negative"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "payload_kg must not be negative"));
}

TEST_F(TaskFileTest, ParsesDueAndPriorityStrictly) {
  const auto lines = problems(
      "id,type,load,unload,release_s,due_s,priority\n"
      "t1,delivered,A1,A2,10,5,\n"
      "t2,delivered,A1,A2,,soon,\n"
      "t3,delivered,A1,A2,,,high\n",
      warehouse_);
  EXPECT_TRUE(has_diagnostic(lines, at(2), "due_s 5 is before release_s 10"));
  EXPECT_TRUE(has_diagnostic(lines, at(3), "due_s 'soon' is not a finite number"));
  EXPECT_TRUE(has_diagnostic(lines, at(4), "priority 'high' is not a whole number"));
}

TEST_F(TaskFileTest, RefusesUnknownAndMissingColumnsAndWideRows) {
  EXPECT_TRUE(has_diagnostic(problems("id,type,load,unload,colour\n", warehouse_), at(1),
                             "unknown column 'colour'"));
  EXPECT_TRUE(has_diagnostic(problems("id,type,load\n", warehouse_), at(1),
                             "missing required column 'unload'"));
  EXPECT_TRUE(has_diagnostic(problems("t1,delivered,A1,A2,,,,9\n"), at(2), "too many fields"));
}

TEST_F(TaskFileTest, ReportsEveryBadRow) {
  const auto lines = problems("t1,shipped,A1,A2,,,\nt2,delivered,A1,A2,,,\nt3,delivered,Q,A2,,,\n");
  EXPECT_EQ(lines.size(), 2u);
  EXPECT_TRUE(has_diagnostic(lines, at(2), "unknown task type"));
  EXPECT_TRUE(has_diagnostic(lines, at(4), "load 'Q'"));
}

// P -> A <-> B, and C joined to B one way only (C -> B): C cannot be reached
// from the park; Z is on its own.
Layout one_way_layout() {
  Layout layout;
  for (const char* id : {"P", "A", "B", "C", "Z"}) {
    layout.add_node({id, id == std::string("P") ? NodeKind::park : NodeKind::rack, {0, 0}, {}});
  }
  layout.add_aisle({0, 1, 1.0, AisleDirection::forward, kNoSpeedLimit, 1});
  layout.add_aisle({1, 2, 1.0, AisleDirection::both, kNoSpeedLimit, 1});
  layout.add_aisle({3, 2, 1.0, AisleDirection::forward, kNoSpeedLimit, 1});
  return layout;
}

TEST_F(TaskFileTest, RefusesAnEndpointTheParksCannotReach) {
  const auto lines = problems(std::string(kHeader) + "t1,delivered,A,B,,,\nt2,delivered,C,B,,,\n",
                              one_way_layout());
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(has_diagnostic(lines, at(3), "load 'C' cannot be reached from any park node"));
}

TEST_F(TaskFileTest, RefusesAnUnloadThatCannotBeReachedFromTheLoad) {
  const auto lines = problems(std::string(kHeader) + "t1,delivered,A,P,,,\n", one_way_layout());
  EXPECT_TRUE(has_diagnostic(lines, at(2), "unload 'P' cannot be reached from load 'A'"));
}

TEST_F(TaskFileTest, NamesTheAliasAndTheNodeWhenOneCandidateIsUnreachable) {
  Layout layout = one_way_layout();
  layout.add_node({"D", NodeKind::door, {0, 0}, {"Door"}});
  layout.add_node({"E", NodeKind::door, {0, 0}, {"Door"}});
  layout.add_aisle({2, 5, 1.0, AisleDirection::both, kNoSpeedLimit, 1});
  const auto lines = problems(std::string(kHeader) + "t1,delivered,A,Door,,,\n", layout);
  EXPECT_TRUE(has_diagnostic(lines, at(2), "unload 'Door' (node 'E') cannot be reached"));
}

TEST(TaskFile, MissingFileIsNamedAsGiven) {
  const Layout layout = load_layout_folder(kSmallWarehouse);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_tasks("no/such/tasks.csv", layout); }),
                             "no/such/tasks.csv: ", "no such file"));
}

bool same_tasks(const std::vector<Task>& a, const std::vector<Task>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Task& x = a[i];
    const Task& y = b[i];
    if (x.id != y.id || x.type != y.type || x.load_name != y.load_name ||
        x.unload_name != y.unload_name || x.load_nodes != y.load_nodes ||
        x.unload_nodes != y.unload_nodes || x.release_s != y.release_s ||
        x.payload_kg != y.payload_kg || x.agv != y.agv || x.due_s != y.due_s ||
        x.priority != y.priority) {
      return false;
    }
  }
  return true;
}

TEST_F(TaskFileTest, FormattedTasksReadBackUnchanged) {
  const auto original = load_tasks(kSmallWarehouse + "/tasks.csv", warehouse_);
  auto tasks = original;
  tasks[0].id = "t1, \"first\"";  // needs quoting
  tasks[0].due_s = 0.1 + 0.2;      // no short decimal form
  tasks[0].priority = -3;
  tasks[1].due_s = 1e7;
  tasks[2].priority = 5;
  tasks[2].release_s = 1.0 / 3.0;
  const std::string path = dir_.write("written.csv", format_tasks_csv(tasks));
  EXPECT_TRUE(same_tasks(load_tasks(path, warehouse_), tasks));
}

TEST_F(TaskFileTest, FormatWritesPayloadAndAgvColumnsOnlyWhenATaskHasThem) {
  auto tasks = load_tasks(kSmallWarehouse + "/tasks.csv", warehouse_);
  const std::string with = format_tasks_csv(tasks);
  EXPECT_EQ(with.substr(0, with.find('\n')), "id,type,load,unload,release_s,due_s,priority,payload_kg,agv");
  EXPECT_NE(with.find("\nt2,transported,A1,A2,10.5,,0,,2\n"), std::string::npos) << with;
  for (auto& t : tasks) {
    t.payload_kg.reset();
    t.agv.reset();
  }
  const std::string without = format_tasks_csv(tasks);
  EXPECT_EQ(without.substr(0, without.find('\n')), "id,type,load,unload,release_s,due_s,priority");
  EXPECT_EQ(format_tasks_csv({}), "id,type,load,unload,release_s,due_s,priority\n");
}

TEST(TaskFile, GeneratedOrdersRoundTripThroughTheFile) {
  const Layout paper = load_layout_folder(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  OrderStreamConfig config;
  config.hours = 2.0;
  const auto orders = generate_orders(paper, config);
  ASSERT_FALSE(orders.empty());
  test::ScratchFolder dir;
  const std::string path = dir.write("orders.csv", format_tasks_csv(orders));
  EXPECT_TRUE(same_tasks(load_tasks(path, paper), orders));
}

}  // namespace
}  // namespace agvsim
