#include "support/scenario_builder.hpp"

#include "agvsim/core/trace_check.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

ScenarioBuilder line() {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 1.5, 0).node("c", 3, 0);
  s.edge("a", "b").edge("b", "c");
  return s;
}

TraceEvent ev(double t, TraceKind kind, std::size_t agv, NodeIndex node, NodeIndex to = kNoNode,
              AisleIndex aisle = kNoAisle) {
  return TraceEvent{t, kind, agv, node, to, aisle, 0.0};
}

TEST(TraceCheck, AcceptsAgvsThatTakeTurnsOnANode) {
  ScenarioBuilder s = line();
  const std::vector<TraceEvent> trace = {
      ev(0, TraceKind::place, 0, 1), ev(0, TraceKind::place, 1, 0),
      ev(1, TraceKind::depart, 0, 1, 2, 1), ev(2.5, TraceKind::arrive, 0, 2),
      ev(1, TraceKind::depart, 1, 0, 1, 0), ev(2.5, TraceKind::arrive, 1, 1)};
  EXPECT_TRUE(validate(s.layout, trace).empty());
}

TEST(TraceCheck, CatchesAPlantedCollisionOnANode) {
  ScenarioBuilder s = line();
  // AGV 2 arrives at b at 1.5 s while AGV 1 stands there until 3 s.
  const std::vector<TraceEvent> trace = {
      ev(0, TraceKind::place, 0, 1), ev(0, TraceKind::place, 1, 0),
      ev(0, TraceKind::depart, 1, 0, 1, 0), ev(1.5, TraceKind::arrive, 1, 1),
      ev(3, TraceKind::depart, 0, 1, 2, 1), ev(4.5, TraceKind::arrive, 0, 2)};
  const auto v = validate(s.layout, trace);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].what.find("at node b"), std::string::npos) << v[0].what;
}

TEST(TraceCheck, CatchesHeadOnTrafficOnAOneLaneAisle) {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 3, 0).edge("a", "b");
  const std::vector<TraceEvent> trace = {
      ev(0, TraceKind::place, 0, 0), ev(0, TraceKind::place, 1, 1),
      ev(0, TraceKind::depart, 0, 0, 1, 0), ev(0, TraceKind::depart, 1, 1, 0, 0),
      ev(3, TraceKind::arrive, 0, 1), ev(3, TraceKind::arrive, 1, 0)};
  const auto v = validate(s.layout, trace);
  ASSERT_FALSE(v.empty());
  bool head_on = false;
  for (const auto& x : v) head_on = head_on || x.what.find("head-on") != std::string::npos;
  EXPECT_TRUE(head_on);
}

TEST(TraceCheck, ReportsADepartureFromTheWrongNode) {
  ScenarioBuilder s = line();
  const std::vector<TraceEvent> trace = {ev(0, TraceKind::place, 0, 0),
                                         ev(1, TraceKind::depart, 0, 1, 2, 1)};
  EXPECT_FALSE(validate(s.layout, trace).empty());
}

// The cases the streaming sweep must get right on top of the ones above:
// ends that touch in either order within one instant, stays begun at one
// instant, the last event of a trace, and events fed one by one.

ScenarioBuilder chain() {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 1.5, 0).node("c", 3, 0).node("d", 4.5, 0).node("e", 6, 0);
  s.edge("a", "b").edge("b", "c").edge("c", "d").edge("d", "e");
  return s;
}

TEST(TraceCheckSweep, CatchesAFollowerReachingANodeBeforeItsLeaderLeft) {
  ScenarioBuilder s = chain();
  // AGV 1 leaves c for d at 5 s; AGV 2, behind it on the aisle, reaches c at 4.5 s.
  const std::vector<TraceEvent> trace = {
      ev(0, TraceKind::place, 0, 2),       ev(0, TraceKind::place, 1, 0),
      ev(1, TraceKind::depart, 1, 0, 1, 0), ev(2.5, TraceKind::arrive, 1, 1),
      ev(3, TraceKind::depart, 1, 1, 2, 1), ev(4.5, TraceKind::arrive, 1, 2),
      ev(5, TraceKind::depart, 0, 2, 3, 2), ev(6.5, TraceKind::arrive, 0, 3)};
  const auto v = validate(s.layout, trace);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].what, "AGV 1 and AGV 2 both at node c at 4.500 s");
  EXPECT_EQ(v[0].agv_a, 0u);
  EXPECT_EQ(v[0].agv_b, 1u);
  EXPECT_DOUBLE_EQ(v[0].time_s, 4.5);
}

TEST(TraceCheckSweep, AcceptsStaysThatTouchInEitherOrderWithinAnInstant) {
  ScenarioBuilder s = chain();
  // AGV 2 reaches c at the instant AGV 1 leaves it, listed before and after
  // the departure; and on the one-lane aisle c-d AGV 3 starts back towards c
  // at the instant AGV 1 arrives at d, also listed first.
  for (const bool arrival_first : {true, false}) {
    std::vector<TraceEvent> trace = {ev(0, TraceKind::place, 0, 2), ev(0, TraceKind::place, 1, 1),
                                     ev(0, TraceKind::place, 2, 4), ev(3.5, TraceKind::depart, 1, 1, 2, 1),
                                     ev(4, TraceKind::depart, 2, 4, 3, 3), ev(5.5, TraceKind::arrive, 2, 3)};
    const TraceEvent arrive_c = ev(5, TraceKind::arrive, 1, 2), leave_c = ev(5, TraceKind::depart, 0, 2, 3, 2);
    trace.push_back(arrival_first ? arrive_c : leave_c);
    trace.push_back(arrival_first ? leave_c : arrive_c);
    const TraceEvent leave_d = ev(6.5, TraceKind::depart, 2, 3, 2, 2), arrive_d = ev(6.5, TraceKind::arrive, 0, 3);
    trace.push_back(arrival_first ? leave_d : arrive_d);
    trace.push_back(arrival_first ? arrive_d : leave_d);
    const auto v = validate(s.layout, trace);
    EXPECT_TRUE(v.empty()) << v.front().what;
  }
}

TEST(TraceCheckSweep, CatchesACollisionInTheTracesLastEvent) {
  ScenarioBuilder s = line();
  const std::vector<TraceEvent> trace = {ev(0, TraceKind::place, 0, 1), ev(0, TraceKind::place, 1, 0),
                                         ev(7, TraceKind::depart, 1, 0, 1, 0), ev(8.5, TraceKind::arrive, 1, 1)};
  const auto v = validate(s.layout, trace);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].what, "AGV 1 and AGV 2 both at node b at 8.500 s");
}

TEST(TraceCheckSweep, CatchesHeadOnDrivesTheTraceEndsDuring) {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 30, 0).edge("a", "b");
  // Cut off by the clock mid-aisle: neither drive has an arrival.
  const std::vector<TraceEvent> trace = {ev(0, TraceKind::place, 0, 0), ev(0, TraceKind::place, 1, 1),
                                         ev(1, TraceKind::depart, 0, 0, 1, 0), ev(2, TraceKind::depart, 1, 1, 0, 0)};
  const auto v = validate(s.layout, trace);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].what, "AGV 1 and AGV 2 both head-on on the one-lane aisle a-b at 2.000 s");
}

TEST(TraceCheckSweep, LetsAgvsFollowOnAOneLaneAisleAndMeetOnAWideOne) {
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 30, 0).node("c", 0, 10).node("d", 30, 10).edge("a", "b").edge("c", "d", 2);
  const std::vector<TraceEvent> trace = {
      ev(0, TraceKind::place, 0, 0),        ev(0, TraceKind::place, 1, 0),  // placed together: one clash
      ev(0, TraceKind::place, 2, 2),        ev(0, TraceKind::place, 3, 3),
      ev(1, TraceKind::depart, 0, 0, 1, 0), ev(2, TraceKind::depart, 1, 0, 1, 0),
      ev(1, TraceKind::depart, 2, 2, 3, 1), ev(1, TraceKind::depart, 3, 3, 2, 1),
      ev(31, TraceKind::arrive, 0, 1),      ev(31, TraceKind::arrive, 2, 3),
      ev(31, TraceKind::arrive, 3, 2),      ev(32, TraceKind::arrive, 1, 1)};
  const auto v = validate(s.layout, trace);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].what, "AGV 1 and AGV 2 both at node a at 0.000 s");  // AGV 1 left first
  EXPECT_EQ(v[1].what, "AGV 1 and AGV 2 both at node b at 32.000 s");  // following is fine, catching up is not
}

TEST(TraceCheckSweep, NamesFirstTheAgvThatLeavesFirstOfTwoThatArriveAtOnce) {
  ScenarioBuilder s = line();
  const auto placed_together = [&](bool second_leaves) {
    std::vector<TraceEvent> trace = {ev(0, TraceKind::place, 0, 1), ev(0, TraceKind::place, 1, 1)};
    if (second_leaves) trace.push_back(ev(1, TraceKind::depart, 1, 1, 2, 1));
    return validate(s.layout, trace);
  };
  const auto left = placed_together(true);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].what, "AGV 2 and AGV 1 both at node b at 0.000 s");
  EXPECT_EQ(left[0].agv_a, 1u);
  const auto stayed = placed_together(false);
  ASSERT_EQ(stayed.size(), 1u);
  EXPECT_EQ(stayed[0].what, "AGV 1 and AGV 2 both at node b at 0.000 s") << "neither left: the lower AGV first";
}

TEST(TraceCheckSweep, ReportsEveryPairOfOverlappingStaysAStayWithinAnInstantToo) {
  ScenarioBuilder s = chain();
  // AGV 1 stands on c throughout. AGV 2 passes over it, arriving and leaving
  // at 2 s; AGV 3 arrives at 5 s, once AGV 2 has gone.
  const std::vector<TraceEvent> trace = {
      ev(0, TraceKind::place, 0, 2),          ev(0, TraceKind::place, 1, 1),
      ev(0, TraceKind::place, 2, 0),          ev(0.5, TraceKind::depart, 1, 1, 2, 1),
      ev(1, TraceKind::depart, 2, 0, 1, 0),   ev(2, TraceKind::arrive, 1, 2),
      ev(2, TraceKind::depart, 1, 2, 3, 2),   ev(2.5, TraceKind::arrive, 2, 1),
      ev(3.5, TraceKind::arrive, 1, 3),       ev(3.5, TraceKind::depart, 2, 1, 2, 1),
      ev(5, TraceKind::arrive, 2, 2)};
  const auto v = validate(s.layout, trace);
  std::vector<std::string> what;
  for (const auto& x : v) what.push_back(x.what);
  EXPECT_EQ(what, (std::vector<std::string>{"AGV 1 and AGV 2 both at node c at 2.000 s",
                                            "AGV 1 and AGV 3 both at node c at 5.000 s"}));
}

TEST(TraceCheckSweep, ReportsEventsFedOutOfTimeOrder) {
  ScenarioBuilder s = line();
  TraceChecker checker(s.layout);
  checker.on_trace(ev(0, TraceKind::place, 0, 0));
  checker.on_trace(ev(2, TraceKind::depart, 0, 0, 1, 0));
  checker.on_trace(ev(1, TraceKind::arrive, 0, 1));
  EXPECT_EQ(checker.events_seen(), 3u);
  const auto v = checker.finish();
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].what.find("out of time order"), std::string::npos) << v[0].what;
}

}  // namespace
}  // namespace agvsim
