// check_task_plan (task_plan_check.hpp): every start-up refusal of the
// Simulation constructor is found first and tied to its task, and a plan it
// passes is one the constructor accepts.
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/task_plan_check.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

// Two park spots and a rack on two-way aisles; U is reached one way only, and
// from U only W: an AGV that unloads there never gets home.
ScenarioBuilder warehouse() {
  ScenarioBuilder s;
  s.park("P1", 0, 0).park("P2", 0, 2).node("A", 2, 1).node("B", 4, 1).node("R", 6, 1, NodeKind::rack);
  s.node("U", 2, 3).node("W", 2, 5);
  s.edge("P1", "A").edge("P2", "A").edge("A", "B").edge("B", "R");
  s.edge("A", "U", 1, AisleDirection::forward).edge("U", "W");
  return s;
}

Task task(const ScenarioBuilder& s, const std::string& id, const std::string& load, const std::string& unload,
          std::optional<std::size_t> agv = std::nullopt) {
  Task t;
  t.id = id;
  t.load_name = load;
  t.unload_name = unload;
  t.load_nodes = {s.at(load)};
  t.unload_nodes = {s.at(unload)};
  t.agv = agv;
  return t;
}

// Whether the engine refuses the same plan (fixed dispatch, the given fleet).
bool simulation_refuses(const ScenarioBuilder& s, std::size_t agv_count = 0) {
  const auto policy = make_policy("shortest", s.layout, 1);
  SimulationConfig config;
  config.agv_count = agv_count;
  try {
    Simulation sim(s.layout, s.tasks, config, *policy);
  } catch (const std::invalid_argument&) {
    return true;
  }
  return false;
}

std::string listed(const TaskPlanCheck& check) {
  std::string text;
  for (const auto& p : check.problems) text += "\n  " + (p.task ? std::to_string(*p.task) : "-") + ": " + p.message;
  return text;
}

TEST(TaskPlanCheck, PassesAPlanTheSimulationAccepts) {
  auto s = warehouse();
  s.tasks = {task(s, "1", "R", "B"), task(s, "2", "B", "R")};
  const auto check = check_task_plan(s.layout, s.tasks);
  EXPECT_TRUE(check.problems.empty()) << listed(check);
  EXPECT_EQ(check.fleet, 2u);
  EXPECT_EQ(check.homes, (std::vector<NodeIndex>{s.at("P1"), s.at("P2")}));
  EXPECT_FALSE(simulation_refuses(s));
}

TEST(TaskPlanCheck, RefusesAnUnloadFromWhichTheAgvCannotGetHome) {
  auto s = warehouse();
  s.tasks = {task(s, "1", "R", "B"), task(s, "2", "R", "U")};
  const auto check = check_task_plan(s.layout, s.tasks);
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_EQ(check.problems[0].task, 1u);
  EXPECT_EQ(check.problems[0].message,
            "AGV 2 cannot get back to its park spot 'P2' after task '2': no route from unload 'U'");
  EXPECT_TRUE(simulation_refuses(s));
}

TEST(TaskPlanCheck, RefusesATaskTheUnloadOfThePreviousOneCannotReach) {
  auto s = warehouse();
  s.tasks = {task(s, "1", "R", "U", 0), task(s, "2", "R", "B", 0)};
  s.tasks[1].release_s = 10.0;
  const auto check = check_task_plan(s.layout, s.tasks);
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_EQ(check.problems[0].task, 1u);
  EXPECT_EQ(check.problems[0].message,
            "task '2' cannot be carried out by AGV 1: no route from the unload of its previous task '1' to load 'R'");
  EXPECT_TRUE(simulation_refuses(s));
}

TEST(TaskPlanCheck, RefusesATaskFixedToAnAgvBeyondTheFleet) {
  auto s = warehouse();
  s.tasks = {task(s, "1", "R", "B"), task(s, "2", "B", "R", 4)};
  const auto check = check_task_plan(s.layout, s.tasks, 2);
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_EQ(check.problems[0].task, 1u);
  EXPECT_EQ(check.problems[0].message, "task '2' is fixed to AGV 5 but the fleet has 2");
  EXPECT_TRUE(simulation_refuses(s, 2));
}

TEST(TaskPlanCheck, PinsTooFewParkSpotsOnTheFirstTaskNeedingAnotherAgv) {
  auto s = warehouse();
  s.tasks = {task(s, "1", "R", "B"), task(s, "2", "B", "R"), task(s, "3", "R", "B")};
  const auto check = check_task_plan(s.layout, s.tasks);
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_EQ(check.problems[0].task, 2u);
  EXPECT_EQ(check.problems[0].message,
            "task '3' needs AGV 3 (one AGV per task without one), but the layout has 2 park spots, one per AGV");
  EXPECT_TRUE(simulation_refuses(s));
}

TEST(TaskPlanCheck, AnAgvColumnBeyondTheParkSpotsIsPinnedOnItsTask) {
  auto s = warehouse();
  s.tasks = {task(s, "1", "R", "B", 6)};
  const auto check = check_task_plan(s.layout, s.tasks);
  EXPECT_EQ(check.fleet, 7u);  // fleet_size_for: the highest agv column
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_EQ(check.problems[0].task, 0u);
  EXPECT_NE(check.problems[0].message.find("needs AGV 7 (its agv column)"), std::string::npos);
  EXPECT_TRUE(simulation_refuses(s));
}

TEST(TaskPlanCheck, AFleetLargerThanTheParkSpotsWithoutATaskForItIsAFleetProblem) {
  auto s = warehouse();
  s.tasks = {task(s, "1", "R", "B")};
  const auto check = check_task_plan(s.layout, s.tasks, 3);
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_FALSE(check.problems[0].task.has_value());
  EXPECT_EQ(check.problems[0].message, "the fleet of 3 AGVs needs as many park spots; the layout has 2");
  EXPECT_TRUE(simulation_refuses(s, 3));
}

TEST(TaskPlanCheck, WithoutParkSpotsTwoAgvsMayNotStartOnOneNode) {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 1, 0).node("c", 2, 0).edge("a", "b").edge("b", "c");
  s.tasks = {task(s, "s1", "a", "c"), task(s, "s2", "b", "c"), task(s, "s3", "a", "b")};
  const auto check = check_task_plan(s.layout, s.tasks);
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_EQ(check.problems[0].task, 2u);
  EXPECT_NE(check.problems[0].message.find("task 's3' would start AGV 3 at node 'a', where AGV 1 starts (task 's1')"),
            std::string::npos)
      << check.problems[0].message;
  EXPECT_TRUE(simulation_refuses(s));
}

TEST(TaskPlanCheck, WithoutParkSpotsEveryAgvNeedsATask) {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 1, 0).edge("a", "b");
  s.tasks = {task(s, "s1", "a", "b")};
  const auto check = check_task_plan(s.layout, s.tasks, 2);
  ASSERT_EQ(check.problems.size(), 1u) << listed(check);
  EXPECT_FALSE(check.problems[0].task.has_value());
  EXPECT_NE(check.problems[0].message.find("1 of the 2 AGVs (first AGV 2) have no task"), std::string::npos);
  EXPECT_TRUE(simulation_refuses(s, 2));
}

TEST(TaskPlanCheck, ThePaperTasksChainFromTheirParkSpotsAndBack) {
  const std::string paper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
  const auto layout = load_layout(paper);
  const auto tasks = load_tasks(paper + "/tasks.csv", layout);
  const auto check = check_task_plan(layout, tasks);
  EXPECT_EQ(check.fleet, 30u);
  EXPECT_EQ(check.homes.size(), 30u);
  EXPECT_TRUE(check.problems.empty()) << listed(check);
}

}  // namespace
}  // namespace agvsim
