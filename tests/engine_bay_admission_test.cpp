// Admission to bays (SimulationConfig::cul_de_sac_admission_max_nodes): an
// AGV bound for an occupied bay waits one node short of its mouth instead of
// closing the bay's only exit.
#include "support/scenario_builder.hpp"

#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;
using testing::run_scenario;

// A one-way loop a0 -> a1 -> ... -> a5 -> a0 (two lanes), a door bay D off the
// corner a2, park bays P1 off a0 and P2 off a5. Both AGVs load at D, AGV 2 one
// node behind AGV 1, so it arrives while AGV 1 is loading.
ScenarioBuilder loop_with_door() {
  ScenarioBuilder s;
  const double xy[6][2] = {{0, 0}, {3, 0}, {6, 0}, {6, 3}, {3, 3}, {0, 3}};
  for (int i = 0; i < 6; ++i) s.node("a" + std::to_string(i), xy[i][0], xy[i][1]);
  for (int i = 0; i < 6; ++i) {
    s.edge("a" + std::to_string(i), "a" + std::to_string((i + 1) % 6), 2, AisleDirection::forward);
  }
  s.node("D", 6, -2, NodeKind::door).edge("a2", "D");
  s.park("P1", -2, 0).edge("P1", "a0");
  s.park("P2", -2, 3).edge("P2", "a5");
  s.task("D", "a3").task("D", "a4");
  return s;
}

bool waited_at(const std::vector<TraceEvent>& trace, std::size_t agv, NodeIndex at, NodeIndex to) {
  return std::any_of(trace.begin(), trace.end(), [&](const TraceEvent& e) {
    return e.kind == TraceKind::wait_begin && e.agv == agv && e.node == at && e.to_node == to;
  });
}

TEST(BayAdmission, AgvBoundForAnOccupiedBayWaitsShortOfItsMouthAndNoDeadlockArises) {
  ScenarioBuilder s = loop_with_door();
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 2u);
  EXPECT_TRUE(out.result.deadlocks.empty()) << out.result.deadlocks.front().resolution;
  EXPECT_TRUE(waited_at(out.trace, 1, s.at("a1"), s.at("a2"))) << "AGV 2 waits at a1 for the mouth";
  EXPECT_FALSE(waited_at(out.trace, 1, s.at("a2"), s.at("D"))) << "nobody waits on the mouth for the bay";
}

TEST(BayAdmission, WithoutItTheSecondAgvClosesTheExitAndTheResolverMustBackItOff) {
  ScenarioBuilder s = loop_with_door();
  ShortestPolicy policy(s.layout);
  SimulationConfig config;
  config.cul_de_sac_admission_max_nodes = 0;
  const auto out = run_scenario(s, policy, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_TRUE(waited_at(out.trace, 1, s.at("a2"), s.at("D")));
  ASSERT_FALSE(out.result.deadlocks.empty()) << "the swap between the door and its mouth";
  EXPECT_EQ(out.result.deadlocks.front().agvs.size(), 2u);
}

TEST(BayAdmission, AgvsPassingTheMouthAreNotHeldUp) {
  ScenarioBuilder s = loop_with_door();
  s.tasks[1].load_name = "a4";
  s.tasks[1].load_nodes = {s.at("a4")};
  s.tasks[1].unload_name = "a3";
  s.tasks[1].unload_nodes = {s.at("a3")};
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_FALSE(waited_at(out.trace, 1, s.at("a1"), s.at("a2")));
  // ... and it drove onto the mouth while AGV 1 stood in the bay.
  double in_bay_s = -1, out_of_bay_s = -1, onto_mouth_s = -1;
  for (const auto& e : out.trace) {
    if (e.kind == TraceKind::arrive && e.agv == 0 && e.node == s.at("D") && in_bay_s < 0) in_bay_s = e.time_s;
    if (e.kind == TraceKind::depart && e.agv == 0 && e.node == s.at("D") && out_of_bay_s < 0) out_of_bay_s = e.time_s;
    if (e.kind == TraceKind::depart && e.agv == 1 && e.to_node == s.at("a2") && onto_mouth_s < 0) onto_mouth_s = e.time_s;
  }
  EXPECT_GT(onto_mouth_s, in_bay_s);
  EXPECT_LT(onto_mouth_s, out_of_bay_s);
}

}  // namespace
}  // namespace agvsim
