// The capacity-aware energy bound (core/capacity_lower_bound.hpp): the tight
// bound plus the standing that a shared service node forces. Two AGVs that
// reach one door at the same moment cost exactly one service of standing
// more; it is never below the tight bound and never above a completed run.
#include "agvsim/core/capacity_lower_bound.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/turn_aware_lower_bound.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "support/scenario_builder.hpp"
#include "support/shipped_scenarios.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;
using testing::fleet_setting;
using testing::shipped_scenarios;

// A door at the end of a spur, two arms to two parks, a rack on each arm;
// with the second park at x = 6 m both AGVs reach the door at one instant.
ScenarioBuilder two_arms_one_door(double second_park_x_m = 6.0) {
  ScenarioBuilder s;
  s.node("D", 0.0, 0.0, NodeKind::door).node("W", 0.0, 3.0);
  s.node("A", -3.0, 3.0).node("B", 3.0, 3.0);
  s.node("RA", -3.0, 6.0, NodeKind::rack).node("RB", 3.0, 6.0, NodeKind::rack);
  s.park("P1", -6.0, 3.0).park("P2", second_park_x_m, 3.0);
  s.edge("D", "W").edge("W", "A").edge("W", "B").edge("A", "RA").edge("B", "RB").edge("P1", "A").edge("P2", "B");
  s.task("D", "RA").task("D", "RB");
  return s;
}

std::vector<NodeIndex> homes_of(const ScenarioBuilder& s) { return {s.at("P1"), s.at("P2")}; }

TEST(CapacityLowerBound, TwoAgvsReachingOneDoorAtOnceCostOneServiceOfStandingMore) {
  const ScenarioBuilder s = two_arms_one_door();
  const MotionConfig motion;
  const EnergyModel energy;
  const double tight_j = turn_aware_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy);
  const double capacity_j = capacity_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy);
  // The second to load waits the first one's loading, whichever it is.
  // Within 0.01 J: the assignment's rounding margin (capacity_lower_bound.cpp).
  EXPECT_NEAR(capacity_j - tight_j, energy.stationary_j(motion.load_duration_s), 1e-2);
}

TEST(CapacityLowerBound, AddsNothingWhenTheAgvsShareNoServiceNode) {
  ScenarioBuilder s = two_arms_one_door();
  s.tasks.clear();
  s.task("RA", "A").task("RB", "B");
  const MotionConfig motion;
  const EnergyModel energy;
  EXPECT_DOUBLE_EQ(capacity_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy),
                   turn_aware_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy));
}

TEST(CapacityLowerBound, ArrivalsMoreThanOneServiceApartAddNothing) {
  // The second arm is 11 m longer: its AGV reaches the door 11 s after the
  // first, when the first one's 10 s of loading are over.
  const ScenarioBuilder s = two_arms_one_door(17.0);
  const MotionConfig motion;
  const EnergyModel energy;
  const double tight_j = turn_aware_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy);
  EXPECT_NEAR(capacity_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy), tight_j, 1e-2);
}

TEST(CapacityLowerBound, IsTheTightBoundWithAcceleration) {
  const ScenarioBuilder s = two_arms_one_door();
  MotionConfig motion;
  motion.acceleration_mps2 = 0.5;
  EnergyConfig physical;
  physical.preset = EnergyPreset::physical;
  const EnergyModel energy(physical);
  EXPECT_DOUBLE_EQ(capacity_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy),
                   turn_aware_energy_lower_bound_j(s.layout, s.tasks, homes_of(s), motion, energy));
}

TEST(CapacityLowerBound, IsAtLeastTheTightBoundAndAtMostEveryCompletedRunOfTheScenarioSuite) {
  std::size_t completed = 0, above_tight = 0;
  for (const std::filesystem::path& folder : shipped_scenarios()) {
    const Layout layout = load_layout(folder.string());
    const std::vector<Task> tasks = load_tasks((folder / "tasks.csv").string(), layout);
    for (const char* policy_name : {"shortest", "dstar-lite", "reserve", "eco"}) {
      for (const EnergyPreset preset : {EnergyPreset::paper, EnergyPreset::physical}) {
        SimulationConfig config;
        config.energy.preset = preset;
        config.agv_count = fleet_setting(folder);
        auto policy = make_policy(policy_name, layout, 1);
        Simulation sim(layout, tasks, config, *policy);
        const RunResult r = sim.run();
        std::vector<NodeIndex> homes;
        for (const AgvRecord& a : r.agvs) homes.push_back(a.home_node);
        const EnergyModel energy(config.energy);
        const double tight_j = turn_aware_energy_lower_bound_j(layout, tasks, homes, config.motion, energy);
        const double capacity_j = capacity_energy_lower_bound_j(layout, tasks, homes, config.motion, energy);
        const std::string what = folder.filename().string() + " / " + policy_name + " / " + std::string(to_string(preset));
        EXPECT_GE(capacity_j, tight_j) << what;
        if (capacity_j > tight_j + 1.0) ++above_tight;
        if (r.status != RunStatus::completed) continue;
        ++completed;
        EXPECT_LE(capacity_j, r.total_energy_j * (1 + 1e-12)) << what;
      }
    }
  }
  EXPECT_GE(completed, shipped_scenarios().size() * 4);  // most runs finish
  EXPECT_GT(above_tight, 0u);  // the paper's doors, at least
}

// An AGV that stays where its last task ends (or parks at the nearest free
// spot) never drives home: the fixed-task bounds then end each chain at the
// last unload, so they stay below such runs, and below the paper's rule.
TEST(CapacityLowerBound, EveryFixedTaskBoundLeavesOutTheDriveHomeWhenIdleAgvsDoNotGoHome) {
  std::size_t completed = 0;
  for (const std::filesystem::path& folder : shipped_scenarios()) {
    const Layout layout = load_layout(folder.string());
    const std::vector<Task> tasks = load_tasks((folder / "tasks.csv").string(), layout);
    for (const IdleRule idle : {IdleRule::stay, IdleRule::nearest_park}) {
      for (const char* policy_name : {"shortest", "reserve"}) {
        SimulationConfig config;
        config.idle = idle;
        config.agv_count = fleet_setting(folder);
        auto policy = make_policy(policy_name, layout, 1);
        Simulation sim(layout, tasks, config, *policy);
        const RunResult r = sim.run();
        const std::string what = folder.filename().string() + " / " + policy_name + " / " + std::string(to_string(idle));
        if (r.status != RunStatus::completed) continue;
        ++completed;
        ASSERT_TRUE(r.energy_lower_bound_tight_j && r.energy_lower_bound_capacity_j) << what;
        EXPECT_LE(r.energy_lower_bound_j, r.total_energy_j * (1 + 1e-12)) << what;
        EXPECT_LE(*r.energy_lower_bound_tight_j, r.total_energy_j * (1 + 1e-12)) << what;
        EXPECT_LE(*r.energy_lower_bound_capacity_j, r.total_energy_j * (1 + 1e-12)) << what;
      }
    }
  }
  EXPECT_GE(completed, shipped_scenarios().size() * 2);
  const std::string paper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
  const Layout layout = load_layout(paper);
  const std::vector<Task> tasks = load_tasks(paper + "/tasks.csv", layout);
  std::vector<NodeIndex> homes;
  for (NodeIndex n : layout.nodes_of_kind(NodeKind::park)) homes.push_back(n);
  homes.resize(tasks.size());
  const MotionConfig motion;
  const EnergyModel energy;
  EXPECT_LT(energy_lower_bound_j(layout, tasks, homes, motion, energy, ChainEnd::last_unload),
            energy_lower_bound_j(layout, tasks, homes, motion, energy));
  EXPECT_LT(turn_aware_energy_lower_bound_j(layout, tasks, homes, motion, energy, ChainEnd::last_unload),
            turn_aware_energy_lower_bound_j(layout, tasks, homes, motion, energy));
}

}  // namespace
}  // namespace agvsim
