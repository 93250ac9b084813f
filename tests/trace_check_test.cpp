#include "support/scenario_builder.hpp"

#include "agvsim/core/trace_check.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace agvsim
