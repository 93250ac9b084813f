// Specification of the `reserve` policy inside the engine: routes planned
// against the reservation table are executed as planned, so crossing AGVs
// give way by halting instead of being refused by the safety layer.
#include "support/scenario_builder.hpp"

#include "agvsim/policies/reserve_policy.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;
using testing::run_scenario;

// A 3 x 3 grid of one-lane aisles, 3 m apart, with a park spot as a spur in
// the middle of each side: P1 west, P2 east, P3 south, P4 north.
ScenarioBuilder grid_with_parks() {
  ScenarioBuilder s;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) s.node("g" + std::to_string(x) + std::to_string(y), 3.0 * x, 3.0 * y);
  }
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      const std::string here = "g" + std::to_string(x) + std::to_string(y);
      if (x + 1 < 3) s.edge(here, "g" + std::to_string(x + 1) + std::to_string(y));
      if (y + 1 < 3) s.edge(here, "g" + std::to_string(x) + std::to_string(y + 1));
    }
  }
  s.park("P1", -3.0, 3.0).park("P2", 9.0, 3.0).park("P3", 3.0, -3.0).park("P4", 3.0, 9.0);
  s.edge("P1", "g01").edge("P2", "g21").edge("P3", "g10").edge("P4", "g12");
  return s;
}

double first_time(const std::vector<TraceEvent>& trace, TraceKind kind, std::size_t agv) {
  const auto it = std::find_if(trace.begin(), trace.end(), [&](const TraceEvent& e) {
    return e.kind == kind && e.agv == agv;
  });
  return it == trace.end() ? -1.0 : it->time_s;
}

TEST(ReservePolicy, PlannedArrivalIsTheEnginesArrival) {
  ScenarioBuilder s = grid_with_parks();
  s.task("g22", "g20");  // one AGV, from P1: turns and a long way round
  SimulationConfig config;
  config.motion.acceleration_mps2 = 0.5;
  config.motion.max_turn_rate_radps = 0.8;
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);

  // The same plan made outside the engine, from P1 facing the way out.
  SafeIntervalPlanner planner(s.layout, config.motion);
  const ReservationTable empty(s.layout);
  const NodeIndex p1 = s.at("P1");
  const double heading = heading_rad_of(s.layout, p1, s.at("g01"));
  const auto plan = planner.plan({0, p1, heading, 0.0, s.at("g22")}, empty);
  ASSERT_TRUE(plan.has_value());
  EXPECT_DOUBLE_EQ(first_time(out.trace, TraceKind::load_begin, 0), plan->arrival_s());
  EXPECT_EQ(policy.stats().replans, 0u);
  EXPECT_EQ(policy.stats().fallbacks, 0u);
}

TEST(ReservePolicy, CrossingAgvsGiveWayWithoutConflicts) {
  // Two AGVs cross the grid's centre at the same time; the shortest-route
  // policy makes one of them be refused there, the reservations do not.
  const auto scenario = [] {
    ScenarioBuilder s = grid_with_parks();
    s.task("g21", "g20");  // AGV 0 from the west, straight through g11
    s.task("g01", "g00");  // AGV 1 from the east, straight through g11
    s.task("g12", "g02");  // AGV 2 from the south, straight through g11
    return s;
  };
  ScenarioBuilder baseline = scenario();
  ShortestPolicy shortest(baseline.layout);
  const auto crowded = run_scenario(baseline, shortest);
  ASSERT_EQ(crowded.result.status, RunStatus::completed);
  ASSERT_GT(crowded.result.conflict_count(), 0u) << "the scenario must make routes meet";

  ScenarioBuilder s = scenario();
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 3u);
  EXPECT_EQ(out.result.conflict_count(), 0u);
  EXPECT_TRUE(out.result.deadlocks.empty());
  EXPECT_EQ(policy.stats().fallbacks, 0u);
  EXPECT_EQ(policy.stats().replans, 0u);
  // Somebody gave way by halting on its plan.
  const bool halted = std::any_of(out.trace.begin(), out.trace.end(), [](const TraceEvent& e) {
    return e.kind == TraceKind::halt;
  });
  EXPECT_TRUE(halted);
}

TEST(ReservePolicy, FourAgvsWithCrossingRoutesCompleteEveryTask) {
  ScenarioBuilder s = grid_with_parks();
  s.task("g21", "g02");  // P1 (west) -> east -> north-west corner
  s.task("g01", "g20");  // P2 (east) -> west -> south-east corner
  s.task("g12", "g00");  // P3 (south) -> north -> south-west corner
  s.task("g10", "g22");  // P4 (north) -> south -> north-east corner
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 4u);
  EXPECT_LE(out.result.conflict_count(), 2u);
  EXPECT_GE(policy.stats().plans, 12u);  // to load, to unload, home: for each AGV
}

TEST(ReservePolicy, AgvsWaitingForEachOthersGoalsCompleteEveryTask) {
  // Each unload node is another AGV's load node. A goal is reserved for the
  // service and the way out, not until its AGV plans again, so everybody
  // plans around everybody else's service and nobody is refused.
  ScenarioBuilder s = grid_with_parks();
  s.task("g21", "g12");
  s.task("g01", "g10");
  s.task("g12", "g01");
  s.task("g10", "g21");
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 4u);
  EXPECT_EQ(out.result.conflict_count(), 0u);
  EXPECT_EQ(policy.stats().fallbacks, 0u);
  EXPECT_EQ(policy.stats().unplanned_halts, 0u);
}

TEST(ReservePolicy, SharedLoadNodeIsServedInTurn) {
  // AGVs 2 and 3 load at the same node: the later one plans to arrive once
  // the first has loaded and left, instead of finding no plan.
  ScenarioBuilder s = grid_with_parks();
  s.task("g21", "g20");
  s.task("g01", "g00");
  s.task("g11", "g12");
  s.task("g11", "g10");
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 4u);
  EXPECT_EQ(out.result.conflict_count(), 0u);
  EXPECT_EQ(policy.stats().fallbacks, 0u);
  const double first_leaves_s = first_time(out.trace, TraceKind::load_end, 2);
  const double second_loads_s = first_time(out.trace, TraceKind::load_begin, 3);
  ASSERT_GT(first_leaves_s, 0.0);
  EXPECT_GT(second_loads_s, first_leaves_s);
}

// A one-lane corridor w - a - l - b - e with park spurs at both ends: AGV 0
// loads at l, in the middle of the corridor; AGV 1 drives the corridor from
// end to end, through l.
ScenarioBuilder corridor_through_a_load_node() {
  ScenarioBuilder s;
  s.node("w", 0.0, 0.0).node("a", 3.0, 0.0).node("l", 6.0, 0.0).node("b", 9.0, 0.0);
  s.node("e", 12.0, 0.0);
  s.park("P1", 0.0, 3.0).park("P2", 12.0, -3.0).park("Q", 12.0, 3.0);
  s.edge("w", "a").edge("a", "l").edge("l", "b").edge("b", "e");
  s.edge("P1", "w").edge("P2", "e").edge("Q", "e");
  return s;
}

TEST(ReservePolicy, RouteThroughAnotherAgvsLoadNodeIsPlanned) {
  ScenarioBuilder s = corridor_through_a_load_node();
  s.task("l", "a");  // AGV 0 from P1 (west): loads at l, unloads at a
  s.task("e", "w");  // AGV 1 from P2 (east): passes l on its way west
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 2u);
  EXPECT_EQ(out.result.conflict_count(), 0u);
  EXPECT_TRUE(out.result.deadlocks.empty());
  EXPECT_EQ(policy.stats().fallbacks, 0u);
  EXPECT_EQ(policy.stats().unplanned_halts, 0u);
  EXPECT_GE(policy.stats().plans, 6u);  // three legs each
  // AGV 1 really went through l, so it gave way to AGV 0's service there.
  const bool passed_l = std::any_of(out.trace.begin(), out.trace.end(), [&](const TraceEvent& e) {
    return e.kind == TraceKind::arrive && e.agv == 1 && e.node == s.at("l");
  });
  EXPECT_TRUE(passed_l);
}

// A wide one-way ring (s0 -> s3 along the south, back along the north) with
// two narrow two-way aisles across it, s1 - r1 - r2 - t1 and s2 - q1 - q2 - t2,
// and three park spurs.
ScenarioBuilder ring_with_narrow_aisles() {
  ScenarioBuilder s;
  for (int i = 0; i < 4; ++i) {
    s.node("s" + std::to_string(i), 3.0 * i, 0.0).node("t" + std::to_string(i), 3.0 * i, 6.0);
  }
  s.node("r1", 3.0, 2.0).node("r2", 3.0, 4.0).node("q1", 6.0, 2.0).node("q2", 6.0, 4.0);
  s.park("P1", 0.0, -3.0).park("P2", 9.0, -3.0).park("P3", 9.0, 9.0);
  const auto one_way = [&](const std::string& a, const std::string& b) {
    s.edge(a, b, 2, AisleDirection::forward);
  };
  one_way("s0", "s1"), one_way("s1", "s2"), one_way("s2", "s3"), one_way("s3", "t3");
  one_way("t3", "t2"), one_way("t2", "t1"), one_way("t1", "t0"), one_way("t0", "s0");
  s.edge("s1", "r1").edge("r1", "r2").edge("r2", "t1");
  s.edge("s2", "q1").edge("q1", "q2").edge("q2", "t2");
  s.edge("P1", "s0").edge("P2", "s3").edge("P3", "t3");
  return s;
}

TEST(ReservePolicy, ReservesTheWayOutOfANarrowAisleWithEachServiceLeg) {
  ScenarioBuilder s = ring_with_narrow_aisles();
  s.task("r1", "q2");
  s.task("r2", "q1");
  s.task("q1", "r2");
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 3u);
  EXPECT_EQ(out.result.conflict_count(), 0u);
  EXPECT_TRUE(out.result.deadlocks.empty());
  EXPECT_EQ(policy.stats().fallbacks, 0u);
  // Every load and unload node lies in a narrow aisle: six services, six ways out.
  EXPECT_EQ(policy.stats().exits, 6u);
}

TEST(ReservePolicy, ParkedAgvKeepsItsSpotForever) {
  ScenarioBuilder s = corridor_through_a_load_node();
  s.task("a", "b");
  ReservePolicy policy(s.layout);
  const auto out = run_scenario(s, policy);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  const auto at_home = policy.table().node_reservations(s.at("P1"));
  ASSERT_FALSE(at_home.empty());
  EXPECT_EQ(at_home.back().agv, 0u);
  EXPECT_EQ(at_home.back().during.end_s, kForever_s);
  // Its load and unload nodes were held for a while only.
  for (const char* node : {"a", "b"}) {
    for (const Reservation& r : policy.table().node_reservations(s.at(node))) {
      EXPECT_LT(r.during.end_s, kForever_s) << node;
    }
  }
}

}  // namespace
}  // namespace agvsim
