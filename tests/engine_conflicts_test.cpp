// Conflict resolution on small hand-made layouts: what the safety layer
// refuses, how waits end, and how deadlocks are found and broken.
#include "support/scenario_builder.hpp"

#include "agvsim/policies/dstar_lite_policy.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;
using testing::run_scenario;

// Parks P1 (west) and P2 (east) as spurs at both ends of a one-lane corridor w0..w4.
ScenarioBuilder corridor(bool with_halt_bay) {
  ScenarioBuilder s;
  for (int i = 0; i < 5; ++i) s.node("w" + std::to_string(i), 1.5 * i, 0.0);
  s.park("P1", 0.0, -1.5).park("P2", 6.0, -1.5);
  s.edge("P1", "w0").edge("P2", "w4");
  for (int i = 0; i < 4; ++i) s.edge("w" + std::to_string(i), "w" + std::to_string(i + 1));
  if (with_halt_bay) s.node("h", 4.5, 1.5, NodeKind::halt).edge("w3", "h");
  return s;
}

std::size_t count_kind(const RunResult& r, ConflictKind kind) {
  return r.conflicts_by_kind[static_cast<std::size_t>(kind)];
}

TEST(EngineConflicts, HeadOnInNarrowCorridorWithoutHaltBayIsResolvedByBackingOff) {
  ScenarioBuilder s = corridor(false);
  s.task("w0", "w4").task("w4", "w0");
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 2u);
  EXPECT_GE(out.result.deadlocks.size(), 1u);
  EXPECT_GE(count_kind(out.result, ConflictKind::head_on), 1u);
  for (const auto& d : out.result.deadlocks) {
    ASSERT_TRUE(d.mover.has_value());
    EXPECT_EQ(*d.mover, 1u) << "the lower-priority AGV (the higher index) backs off";
    EXPECT_TRUE(d.resolved_s.has_value());
  }
}

TEST(EngineConflicts, HeadOnWithHaltBayBacksIntoTheBay) {
  ScenarioBuilder s = corridor(true);
  s.task("w0", "w4").task("w4", "w0");
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  const NodeIndex bay = s.at("h");
  const bool used_bay = std::any_of(out.trace.begin(), out.trace.end(), [&](const TraceEvent& e) {
    return e.kind == TraceKind::arrive && e.node == bay;
  });
  EXPECT_TRUE(used_bay);
  ASSERT_FALSE(out.result.deadlocks.empty());
  EXPECT_NE(out.result.deadlocks.front().resolution.find("halt h"), std::string::npos)
      << out.result.deadlocks.front().resolution;
}

TEST(EngineConflicts, FourWayCrossingLetsEveryoneThroughWithVertexConflicts) {
  ScenarioBuilder s;
  s.node("c", 0, 0);
  const std::pair<const char*, std::pair<double, double>> arms[] = {
      {"n", {0, 1}}, {"s", {0, -1}}, {"e", {1, 0}}, {"w", {-1, 0}}};
  for (const auto& [name, dir] : arms) {
    const std::string a = name;
    s.node(a + "1", 1.5 * dir.first, 1.5 * dir.second).node(a + "2", 3 * dir.first, 3 * dir.second);
    s.park("P" + a, 3 * dir.first + 1.5 * dir.second, 3 * dir.second + 1.5 * dir.first);
    s.edge("c", a + "1", 2).edge(a + "1", a + "2", 2).edge(a + "2", "P" + a, 2);
  }
  // Parks are sorted by id: Pe, Pn, Ps, Pw -> AGVs 1..4 cross straight over.
  s.task("e2", "w2").task("n2", "s2").task("s2", "n2").task("w2", "e2");
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 4u);
  EXPECT_GE(out.result.conflict_count(), 1u);
}

TEST(EngineConflicts, FollowingOnOneLaneKeepsTheGap) {
  ScenarioBuilder s;
  for (int i = 0; i < 6; ++i) s.node("w" + std::to_string(i), 1.5 * i, 0.0);
  for (int i = 0; i < 5; ++i) s.edge("w" + std::to_string(i), "w" + std::to_string(i + 1));
  s.park("P1", 0, 1.5).park("P2", 0, -1.5).edge("P1", "w0").edge("P2", "w0");
  s.task("w5", "w4").task("w5", "w4");
  ShortestPolicy policy(s.layout);
  SimulationConfig config;
  const auto out = run_scenario(s, policy, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_GE(count_kind(out.result, ConflictKind::following), 1u);
  // The second AGV enters a node only after the first has left it by the gap.
  const double clear_s = config.motion.following_gap_m / config.motion.max_speed_mps;
  for (const auto& a : out.trace) {
    if (a.kind != TraceKind::depart || a.agv != 0) continue;
    for (const auto& b : out.trace) {
      if (b.kind == TraceKind::depart && b.agv == 1 && b.to_node == a.node && b.time_s >= a.time_s &&
          b.time_s < a.time_s + clear_s - 1e-9) {
        ADD_FAILURE() << "AGV 2 entered " << s.layout.node(a.node).id << " too soon";
      }
    }
  }
}

TEST(EngineConflicts, SwapOfTwoNeighboursIsADeadlockResolved) {
  ScenarioBuilder s = corridor(false);
  // Both load next to each other and unload where the other stands.
  s.task("w2", "w3").task("w3", "w2");
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_GE(out.result.deadlocks.size(), 1u);
}

TEST(EngineConflicts, ThreeAgvRotationCycleIsDetectedAndBroken) {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 3, 0).node("c", 1.5, 2.6);
  s.edge("a", "b").edge("b", "c").edge("c", "a");
  s.park("P1", -1.5, 0).park("P2", 4.5, 0).park("P3", 1.5, 4.1);
  s.edge("P1", "a").edge("P2", "b").edge("P3", "c");
  // Each AGV loads at its own corner and must unload at the next one, at the same moment.
  s.task("a", "b").task("b", "c").task("c", "a");
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  ASSERT_GE(out.result.deadlocks.size(), 1u);
  EXPECT_EQ(out.result.deadlocks.front().agvs.size(), 3u);
}

TEST(EngineConflicts, WaitingAgvResumesExactlyWhenTheNodeClears) {
  // Both start at the west end; AGV 1 loads at w2 for 10 s while AGV 2, behind
  // it, must pass w2 to reach w4.
  ScenarioBuilder s;
  for (int i = 0; i < 6; ++i) s.node("w" + std::to_string(i), 1.5 * i, 0.0);
  for (int i = 0; i < 5; ++i) s.edge("w" + std::to_string(i), "w" + std::to_string(i + 1));
  s.park("P1", 0, 1.5).park("P2", 0, -1.5).edge("P1", "w0").edge("P2", "w0");
  s.node("h", 7.5, 1.5, NodeKind::halt).edge("w5", "h");
  s.task("w2", "w5").task("w4", "w3");
  SimulationConfig config;
  ShortestPolicy policy(s.layout);
  const auto out = run_scenario(s, policy, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  const NodeIndex w2 = s.at("w2");
  double agv1_leaves = -1, agv2_enters = -1, agv2_waits = -1;
  for (const auto& e : out.trace) {
    if (e.kind == TraceKind::depart && e.agv == 0 && e.node == w2 && agv1_leaves < 0) agv1_leaves = e.time_s;
    if (e.kind == TraceKind::wait_begin && e.agv == 1 && e.to_node == w2 && agv2_waits < 0) agv2_waits = e.time_s;
    if (e.kind == TraceKind::depart && e.agv == 1 && e.to_node == w2 && agv2_enters < 0) agv2_enters = e.time_s;
  }
  ASSERT_GT(agv1_leaves, 0);
  ASSERT_GE(agv2_waits, 0) << "AGV 2 should have waited behind the loading AGV 1";
  const double clear_s = config.motion.following_gap_m / config.motion.max_speed_mps;
  EXPECT_DOUBLE_EQ(agv2_enters, agv1_leaves + clear_s);
}

TEST(EngineConflicts, DStarLiteDetoursAroundALoadingAgvWhenADetourExists) {
  // A ring: the short way passes the node where AGV 1 loads for 10 s.
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 1.5, 0).node("c", 3, 0).node("d", 3, 1.5).node("e", 1.5, 1.5)
      .node("f", 0, 1.5);
  s.edge("a", "b").edge("b", "c").edge("c", "d").edge("d", "e").edge("e", "f").edge("f", "a");
  s.park("P1", 1.5, -1.5).park("P2", -1.5, 0).edge("P1", "b").edge("P2", "a");
  s.task("b", "e").task("c", "a");
  DStarLitePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 2u);
}

}  // namespace
}  // namespace agvsim
