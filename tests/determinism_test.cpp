// The same inputs and seed give the same results, to the byte: every table of
// the results store agrees row by row between two runs (wall-clock columns
// aside), and the order in which equal-time events or equal-release tasks
// were inserted does not change what happens.
#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/event_queue.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;
const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

// Columns that hold the wall clock, not the simulation.
bool is_wall_clock_column(const std::string& name) { return name == "wall_s" || name == "created_at"; }

// Every table of the store with its rows (wall-clock columns left out), in a
// fixed order so two stores compare table by table.
std::map<std::string, Rows> store_contents(const ResultStore& store) {
  std::map<std::string, Rows> contents;
  const auto tables = store.query(
      "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name");
  for (const auto& table : tables) {
    const std::string& name = table.at(0);
    std::string columns;
    for (const auto& column : store.query("SELECT name FROM pragma_table_info(?1) ORDER BY cid", {name})) {
      if (is_wall_clock_column(column.at(0))) continue;
      columns += (columns.empty() ? "\"" : ", \"") + column.at(0) + "\"";
    }
    // Ordered by every column: row order in the file is not a result.
    std::string order;
    for (std::size_t i = 1; i <= static_cast<std::size_t>(std::count(columns.begin(), columns.end(), ',')) + 1; ++i) {
      order += (i > 1 ? ", " : "") + std::to_string(i);
    }
    contents[name] = store.query("SELECT " + columns + " FROM \"" + name + "\" ORDER BY " + order);
  }
  return contents;
}

class Determinism : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_determinism_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string db(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
  Layout paper_ = load_layout(kPaper);
};

RunInfo info_for(const std::string& policy, std::uint64_t seed) {
  RunInfo info;
  info.policy = policy;
  info.layout = kPaper;
  info.seed = seed;
  info.energy_preset = "paper";
  info.scenario = "determinism";
  return info;
}

// The paper's 30 tasks with their trace, written to a fresh store.
void write_paper_run(const Layout& layout, const std::string& path, std::uint64_t seed) {
  const auto tasks = load_tasks(kPaper + "/tasks.csv", layout);
  auto policy = make_policy("dstar-lite", layout, seed);
  SimulationConfig config;
  config.seed = seed;
  Simulation sim(layout, tasks, config, *policy);
  TraceRecorder trace;
  sim.add_observer(trace);
  const RunResult result = sim.run();
  ResultStore store(path);
  store.write_run(info_for("dstar-lite", seed), result, layout, tasks, &trace.events);
}

// Half an hour of the paper's orders: dynamic dispatch, batteries and random
// breakdowns, so every drawing part of the engine takes part.
void write_shift_run(const Layout& layout, const std::string& path, std::uint64_t seed) {
  const auto orders = load_tasks(kPaper + "/orders.csv", layout);
  auto policy = make_policy("dstar-lite", layout, seed);
  SimulationConfig config;
  config.seed = seed;
  config.agv_count = 8;
  config.idle = IdleRule::nearest_park;
  config.shift_s = 1800.0;
  config.breakdowns.mtbf_s = 900.0;
  config.breakdowns.response_s = 60.0;
  config.breakdowns.repair_s = 120.0;
  config.unresolvable_deadlock_retry_s = 5.0;
  Simulation sim(layout, orders, config, *policy, nullptr, make_dispatcher("fifo-nearest"));
  const RunResult result = sim.run();
  ResultStore store(path);
  store.write_run(info_for("dstar-lite", seed), result, layout, orders);
}

void expect_same_contents(const std::string& first, const std::string& second) {
  const auto a = store_contents(ResultStore(first));
  const auto b = store_contents(ResultStore(second));
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [table, rows] : a) {
    const Rows& other = b.at(table);
    ASSERT_EQ(rows.size(), other.size()) << table;
    for (std::size_t r = 0; r < rows.size(); ++r) EXPECT_EQ(rows[r], other[r]) << table << " row " << r;
  }
}

TEST_F(Determinism, ThePaperScenarioTwiceWithOneSeedGivesIdenticalTables) {
  write_paper_run(paper_, db("first.db"), 7);
  write_paper_run(paper_, db("second.db"), 7);
  const auto contents = store_contents(ResultStore(db("first.db")));
  ASSERT_EQ(contents.at("tasks").size(), 30u);
  ASSERT_GT(contents.at("events").size(), 1000u);  // the trace is compared too
  expect_same_contents(db("first.db"), db("second.db"));
}

TEST_F(Determinism, AShiftWithBreakdownsTwiceWithOneSeedGivesIdenticalTables) {
  write_shift_run(paper_, db("first.db"), 11);
  write_shift_run(paper_, db("second.db"), 11);
  const auto contents = store_contents(ResultStore(db("first.db")));
  ASSERT_FALSE(contents.at("breakdowns").empty());  // the random part really ran
  ASSERT_FALSE(contents.at("battery_samples").empty());
  expect_same_contents(db("first.db"), db("second.db"));
}

TEST_F(Determinism, ADifferentSeedChangesTheBreakdowns) {
  // Guards the two tests above: were the seed ignored, they would pass for the wrong reason.
  write_shift_run(paper_, db("first.db"), 11);
  write_shift_run(paper_, db("second.db"), 12);
  EXPECT_NE(store_contents(ResultStore(db("first.db"))).at("breakdowns"),
            store_contents(ResultStore(db("second.db"))).at("breakdowns"));
}

// Independent AGVs driven through the event queue: AGV a's step k takes
// durations[a][k] seconds (whole seconds, so many steps end at one time).
struct Step {
  std::size_t agv;
  std::size_t step;
};

using Log = std::vector<std::pair<double, std::size_t>>;  // (time, step) per AGV

std::vector<Log> drive(const std::vector<std::vector<double>>& durations,
                       const std::vector<std::size_t>& insertion_order) {
  EventQueue<Step> queue;
  for (const std::size_t agv : insertion_order) queue.schedule(0.0, 0, Step{agv, 0});
  std::vector<Log> logs(durations.size());
  while (!queue.empty()) {
    const auto event = queue.pop();
    const Step s = event.payload;
    logs[s.agv].emplace_back(event.time_s, s.step);
    if (s.step < durations[s.agv].size()) {
      queue.schedule(event.time_s + durations[s.agv][s.step], 0, Step{s.agv, s.step + 1});
    }
  }
  return logs;
}

TEST(EventQueueOrder, EqualTimeEventsOfIndependentAgvsGiveTheSameOutcomeInAnyInsertionOrder) {
  std::mt19937 random(5);
  std::uniform_int_distribution<int> seconds(1, 3);
  std::vector<std::vector<double>> durations(6);
  for (auto& steps : durations) {
    for (int k = 0; k < 20; ++k) steps.push_back(seconds(random));
  }
  std::vector<std::size_t> order = {0, 1, 2, 3, 4, 5};
  const auto reference = drive(durations, order);
  std::size_t ties = 0;
  for (const auto& log : reference) {
    for (const auto& other : reference) ties += &log != &other && log[5].first == other[5].first;
  }
  ASSERT_GT(ties, 0u) << "no equal-time events: the test would prove nothing";
  for (int trial = 0; trial < 50; ++trial) {
    std::shuffle(order.begin(), order.end(), random);
    EXPECT_EQ(drive(durations, order), reference);
  }
}

TEST(EventQueueOrder, EqualTimesRunByPriorityThenInsertionWhateverTheHeapDoes) {
  EventQueue<int> queue;
  queue.schedule(1.0, 2, 0);
  queue.schedule(1.0, 1, 1);
  queue.schedule(0.5, 9, 2);
  queue.schedule(1.0, 1, 3);
  queue.schedule(1.0, 2, 4);
  std::vector<int> ran;
  while (!queue.empty()) ran.push_back(queue.pop().payload);
  EXPECT_EQ(ran, (std::vector<int>{2, 1, 3, 0, 4}));
}

struct Totals {
  std::size_t tasks_completed;
  double makespan_s;
  double total_energy_j;
  std::size_t conflicts;
  std::size_t deadlocks;
  std::map<std::string, double> completion_by_task;
  bool operator==(const Totals&) const = default;
};

Totals totals_of(const Layout& layout, const std::vector<Task>& tasks, const std::string& dispatch,
                 std::size_t agvs) {
  auto policy = make_policy("dstar-lite", layout, 3);
  SimulationConfig config;
  config.seed = 3;
  config.agv_count = agvs;
  Simulation sim(layout, tasks, config, *policy, nullptr, make_dispatcher(dispatch));
  const RunResult r = sim.run();
  Totals t{r.tasks_completed, r.makespan_s, r.total_energy_j, r.conflicts.size(), r.deadlocks.size(), {}};
  for (const TaskRecord& record : r.tasks) {
    t.completion_by_task[tasks[record.task].id] = record.complete_s.value_or(-1.0);
  }
  return t;
}

TEST_F(Determinism, TheRowOrderOfEqualReleaseTasksWithFixedAgvsDoesNotChangeTheRun) {
  auto tasks = load_tasks(kPaper + "/tasks.csv", paper_);  // all released at 0, each on its own AGV
  const Totals reference = totals_of(paper_, tasks, "fixed", 0);
  ASSERT_EQ(reference.tasks_completed, 30u);
  std::mt19937 random(9);
  for (int trial = 0; trial < 3; ++trial) {
    std::shuffle(tasks.begin(), tasks.end(), random);
    EXPECT_EQ(totals_of(paper_, tasks, "fixed", 0), reference) << "trial " << trial;
  }
}

// With dynamic dispatch the row order is the tie-break among orders released
// at one time: first listed, first served. It is part of the input, so a run
// still repeats exactly; but reordering equal-release rows of an orders file
// is a different scenario (the paper's 30 tasks as orders for 10 AGVs with
// fifo-nearest: makespan 598 s in file order, 516 s in one shuffled order).
TEST_F(Determinism, WithDynamicDispatchTheFirstListedOfEqualReleaseOrdersIsServedFirst) {
  Layout layout;
  const NodeIndex p1 = layout.add_node({"P1", NodeKind::park, {0.0, 0.0}, {}});
  const NodeIndex w = layout.add_node({"W", NodeKind::waypoint, {2.0, 0.0}, {}});
  const NodeIndex r1 = layout.add_node({"R1", NodeKind::rack, {2.0, 2.0}, {}});
  const NodeIndex r2 = layout.add_node({"R2", NodeKind::rack, {2.0, -2.0}, {}});
  const NodeIndex d = layout.add_node({"D", NodeKind::door, {4.0, 0.0}, {}});
  for (const NodeIndex n : {p1, r1, r2, d}) layout.add_aisle({w, n, 2.0});
  auto order = [&](std::string id, NodeIndex load) {
    Task t;
    t.id = std::move(id);
    t.load_name = layout.node(load).id;
    t.unload_name = "D";
    t.load_nodes = {load};
    t.unload_nodes = {d};
    return t;
  };
  auto first_started = [&](const std::vector<Task>& orders) {
    auto policy = make_policy("dstar-lite", layout, 1);
    SimulationConfig config;
    config.agv_count = 1;
    Simulation sim(layout, orders, config, *policy, nullptr, make_dispatcher("fifo-nearest"));
    const RunResult r = sim.run();
    EXPECT_EQ(r.tasks_completed, 2u);
    const TaskRecord& a = r.tasks[0];
    const TaskRecord& b = r.tasks[1];
    return orders[a.start_s.value_or(1e9) < b.start_s.value_or(1e9) ? a.task : b.task].id;
  };
  EXPECT_EQ(first_started({order("a", r1), order("b", r2)}), "a");
  EXPECT_EQ(first_started({order("b", r2), order("a", r1)}), "b");
}

}  // namespace
}  // namespace agvsim
