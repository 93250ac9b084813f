// The lower bound of the work a run did, and which bound a run is held
// against: a run cut short never shows a ratio below 1 (issue 14: "0.784 x
// the lower bound" for a run that stopped early).
#include "support/scenario_builder.hpp"

#include "agvsim/core/lower_bound.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

// P (park) south of a; a - b - c in a line, 3 m apart. Paper preset: 100 J
// per metre at the default 1 m/s, 30 W standing, 10 s to load and unload.
ScenarioBuilder line() {
  ScenarioBuilder s;
  s.park("P", 0, -1.5).node("a", 0, 0).node("b", 3, 0).node("c", 6, 0);
  s.edge("P", "a").edge("a", "b").edge("b", "c");
  return s;
}

constexpr double kPerMetreJ = 100.0;
constexpr double kServiceJ = 30.0 * 10.0;

TaskRecord record(std::size_t task, NodeIndex load, NodeIndex unload, double pickup_s,
                  std::optional<double> complete_s) {
  TaskRecord r;
  r.task = task;
  r.agv = 0;
  r.load_node = load;
  r.unload_node = complete_s ? unload : kNoNode;
  r.start_s = pickup_s - 5.0;
  r.pickup_s = pickup_s;
  r.complete_s = complete_s;
  return r;
}

// AGV 1 carried a -> b, then loaded at c for c -> a and the run ended.
RunResult one_done_one_loaded(const ScenarioBuilder& s) {
  RunResult r;
  r.status = RunStatus::gridlock;
  r.dispatcher = "fixed";
  r.agvs.resize(1);
  r.agvs[0].home_node = s.at("P");
  r.tasks = {record(0, s.at("a"), s.at("b"), 12.0, 30.0), record(1, s.at("c"), s.at("a"), 50.0, std::nullopt)};
  r.tasks_completed = 1;
  return r;
}

std::vector<Task> two_tasks(ScenarioBuilder s) {
  s.task("a", "b").task("c", "a");
  for (Task& t : s.tasks) t.agv = 0;
  return s.tasks;
}

TEST(WorkDoneBound, CountsCompletedLegsTheirServiceAndTheLoadingOfALoadedOrder) {
  const ScenarioBuilder s = line();
  const std::vector<Task> tasks = two_tasks(s);
  const RunResult r = one_done_one_loaded(s);
  const SimulationConfig config;
  const EnergyModel energy(config.energy);
  // Loaded a -> b (3 m), loading and unloading, and the loading at c; no empty leg.
  EXPECT_NEAR(energy_lower_bound_done_j(s.layout, tasks, r, config.motion, energy, false),
              3 * kPerMetreJ + 3 * kServiceJ, 1e-9);
  // With fixed dispatch also P -> a (1.5 m) and b -> c (3 m) empty; never the way home.
  EXPECT_NEAR(energy_lower_bound_done_j(s.layout, tasks, r, config.motion, energy, true),
              (1.5 + 3 + 3) * kPerMetreJ + 3 * kServiceJ, 1e-9);
}

TEST(WorkDoneBound, IsZeroWhenNothingWasLoaded) {
  const ScenarioBuilder s = line();
  RunResult r = one_done_one_loaded(s);
  for (TaskRecord& t : r.tasks) {
    t.pickup_s.reset();
    t.complete_s.reset();
  }
  const SimulationConfig config;
  EXPECT_EQ(energy_lower_bound_done_j(s.layout, two_tasks(s), r, config.motion, EnergyModel(config.energy), true),
            0.0);
}

TEST(CompareWithLowerBound, AFinishedRunIsHeldAgainstTheBoundOfEveryTask) {
  RunResult r;
  r.status = RunStatus::completed;
  r.tasks_completed = 2;
  r.total_energy_j = 1500.0;
  r.energy_lower_bound_j = 1000.0;
  const LowerBoundComparison c = compare_with_lower_bound(r, 2, 400.0);
  EXPECT_EQ(c.basis, BoundBasis::every_task);
  EXPECT_EQ(c.bound_j, 1000.0);
  EXPECT_EQ(c.ratio, 1.5);
}

TEST(CompareWithLowerBound, ARunCutShortIsHeldAgainstItsWorkOrIsNotComparable) {
  RunResult r;
  r.status = RunStatus::gridlock;
  r.tasks_completed = 1;
  r.total_energy_j = 784.0;
  r.energy_lower_bound_j = 1000.0;  // against it: 0.784, the number
  const LowerBoundComparison work = compare_with_lower_bound(r, 2, 392.0);
  EXPECT_EQ(work.basis, BoundBasis::work_done);
  EXPECT_EQ(work.ratio, 2.0);
  const LowerBoundComparison unknown = compare_with_lower_bound(r, 2, std::nullopt);
  EXPECT_EQ(unknown.basis, BoundBasis::not_comparable);
  EXPECT_FALSE(unknown.ratio);
  // A bound of the work above the energy, or of no work: no ratio rather than one below 1.
  EXPECT_FALSE(compare_with_lower_bound(r, 2, 900.0).ratio);
  EXPECT_FALSE(compare_with_lower_bound(r, 2, 0.0).ratio);
}

TEST(CompareWithLowerBound, EveryTaskDoneButARefusedOrderOrAGridlockOnTheWayHomeIsNotFinished) {
  RunResult refused;
  refused.status = RunStatus::completed;
  refused.tasks_completed = 1;
  refused.orders_refused = 1;
  refused.total_energy_j = 500.0;
  refused.energy_lower_bound_j = 1000.0;
  EXPECT_EQ(compare_with_lower_bound(refused, 2, 250.0).basis, BoundBasis::work_done);
  RunResult home = refused;
  home.status = RunStatus::gridlock;
  home.orders_refused = 0;
  home.tasks_completed = 2;
  EXPECT_EQ(compare_with_lower_bound(home, 2, 250.0).basis, BoundBasis::work_done);
}

// The symptom, simulated: the second task is released after the
// time limit, so the run stops having done a small part of its bound.
TEST(CompareWithLowerBound, ASimulatedRunCutShortNeverShowsARatioBelowOne) {
  ScenarioBuilder s;
  s.park("P1", 0, -1.5).node("a", 0, 0).node("b", 3, 0).node("c", 103, 0).node("d", 203, 0).park("P2", 3, -1.5);
  s.edge("P1", "a").edge("a", "b").edge("b", "c").edge("c", "d").edge("P2", "b");
  s.task("a", "b").task("c", "d", 200.0);
  ShortestPolicy policy(s.layout);
  SimulationConfig config;
  config.max_sim_time_s = 100.0;
  const auto out = testing::run_scenario(s, policy, config);
  const RunResult& r = out.result;
  ASSERT_EQ(r.status, RunStatus::sim_time_limit);
  ASSERT_EQ(r.tasks_completed, 1u);
  ASSERT_LT(r.total_energy_j / r.energy_lower_bound_j, 1.0) << "the scenario no longer shows the old bug";
  const LowerBoundComparison c =
      compare_with_lower_bound(s.layout, s.tasks, r, config.motion, EnergyModel(config.energy));
  EXPECT_EQ(c.basis, BoundBasis::work_done);
  // AGV 1's P1 -> a empty, a -> b loaded, its loading and unloading.
  EXPECT_NEAR(c.bound_j, 4.5 * kPerMetreJ + 2 * kServiceJ, 1e-9);
  ASSERT_TRUE(c.ratio);
  EXPECT_GE(*c.ratio, 1.0);
}

}  // namespace
}  // namespace agvsim
