// Traffic zones (openTCS blocks) in the safety layer and the engine: who a
// single_vehicle or same_direction zone admits, who waits and when they are
// woken, and that runs keep the rules (the trace checker proves it, and
// finds the breach in the same run without the zone).
#include "support/scenario_builder.hpp"

#include "agvsim/core/safety_layer.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

// a - b - c - d - e, one lane, 2 m apart; the zone is b, c, d.
struct Line {
  Line() {
    for (int i = 0; i < 5; ++i) s.node(std::string(1, static_cast<char>('a' + i)), 2.0 * i, 0.0);
    s.edge("a", "b").edge("b", "c").edge("c", "d").edge("d", "e");
  }
  Arc arc(const std::string& from, const std::string& to) const { return *s.layout.arc_between(s.at(from), s.at(to)); }
  TrafficZone zone(ZoneRule rule) const { return TrafficZone{"Z", rule, {s.at("b"), s.at("c"), s.at("d")}, {}}; }
  // A granted move from -> to driven to its end: the AGV stands at `to` and has cleared `from`.
  void drive(SafetyLayer& safety, std::size_t agv, const std::string& from, const std::string& to) const {
    ASSERT_FALSE(safety.check(agv, s.at(from), arc(from, to))) << from << " -> " << to;
    safety.begin_move(agv, s.at(from), arc(from, to));
    safety.end_move(agv, s.at(from), arc(from, to));
    safety.release_node(agv, s.at(from));
  }
  ScenarioBuilder s;
};

TEST(TrafficZone, SingleVehicleZoneRefusesSecondAgv) {
  Line line;
  SafetyLayer safety(line.s.layout, {line.zone(ZoneRule::single_vehicle)});
  ASSERT_TRUE(safety.place(0, line.s.at("a")));
  ASSERT_TRUE(safety.place(1, line.s.at("e")));
  line.drive(safety, 0, "a", "b");
  const auto refusal = safety.check(1, line.s.at("e"), line.arc("e", "d"));
  ASSERT_TRUE(refusal.has_value());
  EXPECT_EQ(refusal->blocker, 0u);
  EXPECT_EQ(refusal->zone, 0u);
  EXPECT_EQ(refusal->node, kNoNode);  // d itself is free: the zone refuses
  EXPECT_EQ(safety.zone_users(0), std::vector<std::size_t>{0});
}

TEST(TrafficZone, OwnZoneNeverRefuses) {
  Line line;
  SafetyLayer safety(line.s.layout, {line.zone(ZoneRule::single_vehicle)});
  ASSERT_TRUE(safety.place(0, line.s.at("a")));
  line.drive(safety, 0, "a", "b");
  line.drive(safety, 0, "b", "c");
  line.drive(safety, 0, "c", "d");
  EXPECT_FALSE(safety.check(0, line.s.at("d"), line.arc("d", "c")));
}

TEST(TrafficZone, WaiterIsWokenWhenTheZoneEmpties) {
  Line line;
  SafetyLayer safety(line.s.layout, {line.zone(ZoneRule::single_vehicle)});
  ASSERT_TRUE(safety.place(0, line.s.at("a")));
  ASSERT_TRUE(safety.place(1, line.s.at("e")));
  line.drive(safety, 0, "a", "b");
  const auto refusal = safety.check(1, line.s.at("e"), line.arc("e", "d"));
  ASSERT_TRUE(refusal.has_value());
  safety.wait_for(1, *refusal);
  // AGV 0 drives back out: on the aisle b-a it still holds b, so it is inside.
  safety.begin_move(0, line.s.at("b"), line.arc("b", "a"));
  safety.end_move(0, line.s.at("b"), line.arc("b", "a"));
  EXPECT_TRUE(safety.take_zone_waiters().empty());
  EXPECT_TRUE(safety.check(1, line.s.at("e"), line.arc("e", "d")).has_value());
  safety.release_node(0, line.s.at("b"));
  EXPECT_EQ(safety.take_zone_waiters(), std::vector<std::size_t>{1});
  EXPECT_TRUE(safety.take_zone_waiters().empty()) << "a waiter is woken once";
  EXPECT_FALSE(safety.check(1, line.s.at("e"), line.arc("e", "d")));
}

TEST(TrafficZone, SameDirectionRefusesOppositeEntryButAdmitsAFollower) {
  Line line;
  SafetyLayer safety(line.s.layout, {line.zone(ZoneRule::same_direction)});
  ASSERT_TRUE(safety.place(0, line.s.at("a")));
  ASSERT_TRUE(safety.place(1, line.s.at("e")));
  line.drive(safety, 0, "a", "b");
  line.drive(safety, 0, "b", "c");
  const auto opposite = safety.check(1, line.s.at("e"), line.arc("e", "d"));
  ASSERT_TRUE(opposite.has_value());
  EXPECT_EQ(opposite->blocker, 0u);
  EXPECT_EQ(opposite->zone, 0u);
  ASSERT_TRUE(safety.place(2, line.s.at("a")));  // a follower where AGV 0 came from
  EXPECT_FALSE(safety.check(2, line.s.at("a"), line.arc("a", "b")));
  line.drive(safety, 2, "a", "b");
  EXPECT_EQ(safety.zone_users(0), (std::vector<std::size_t>{0, 2}));
  EXPECT_TRUE(safety.check(1, line.s.at("e"), line.arc("e", "d")).has_value());
}

TEST(TrafficZone, SameDirectionZoneForgetsItsDirectionWhenEmpty) {
  Line line;
  SafetyLayer safety(line.s.layout, {line.zone(ZoneRule::same_direction)});
  ASSERT_TRUE(safety.place(0, line.s.at("a")));
  ASSERT_TRUE(safety.place(1, line.s.at("e")));
  line.drive(safety, 0, "a", "b");
  line.drive(safety, 0, "b", "a");
  EXPECT_FALSE(safety.check(1, line.s.at("e"), line.arc("e", "d")));
}

TEST(TrafficZone, WithoutZonesNothingIsRefusedByOne) {
  Line line;
  SafetyLayer safety(line.s.layout);
  ASSERT_TRUE(safety.place(0, line.s.at("a")));
  ASSERT_TRUE(safety.place(1, line.s.at("e")));
  line.drive(safety, 0, "a", "b");
  EXPECT_FALSE(safety.check(1, line.s.at("e"), line.arc("e", "d")));
  EXPECT_FALSE(safety.has_zones());
}

// Two arms crossing at c: AGV 1 drives west -> east, AGV 2 south -> north,
// each from its park spot and back; the zone is the crossing and the
// four nodes next to it.
struct Crossing {
  Crossing() {
    s.node("c", 0, 0);
    for (const auto& [arm, dx, dy] : {std::tuple{"w", -1, 0}, std::tuple{"e", 1, 0}, std::tuple{"s", 0, -1},
                                      std::tuple{"n", 0, 1}}) {
      const std::string a = arm;
      s.node(a + "1", 2.0 * dx, 2.0 * dy).node(a + "2", 4.0 * dx, 4.0 * dy);
      s.edge("c", a + "1").edge(a + "1", a + "2");
    }
    s.park("P1", -6, 0).park("P2", 0, -6);
    s.edge("P1", "w2").edge("P2", "s2");
    s.task("w2", "e2").task("s2", "n2");
    zone = TrafficZone{"X", ZoneRule::single_vehicle, {s.at("c"), s.at("w1"), s.at("e1"), s.at("s1"), s.at("n1")}, {}};
  }
  testing::RunOutput run(bool with_zone) const {
    SimulationConfig config;
    if (with_zone) config.zones = {zone};
    ShortestPolicy policy(s.layout);
    return testing::run_scenario(s, policy, config);
  }
  ScenarioBuilder s;
  TrafficZone zone;
};

TEST(TrafficZoneEngine, CrossingUnderASingleVehicleZoneHasOneAgvInsideAtATime) {
  const Crossing crossing;
  const auto free = crossing.run(false);
  ASSERT_EQ(free.result.status, RunStatus::completed);
  EXPECT_FALSE(validate(crossing.s.layout, free.trace, {crossing.zone}).empty())
      << "without the zone both AGVs are inside at once";
  const auto zoned = crossing.run(true);
  EXPECT_EQ(zoned.result.status, RunStatus::completed);
  EXPECT_EQ(zoned.result.tasks_completed, 2u);
  const auto violations = validate(crossing.s.layout, zoned.trace, {crossing.zone});
  EXPECT_TRUE(violations.empty()) << violations.front().what;
  EXPECT_GT(zoned.result.wait_s, free.result.wait_s) << "one of them waited for the zone";
}

TEST(TrafficZoneEngine, AZoneRefusalJoinsTheWaitForGraph) {
  // Head-on on a one-lane corridor whose middle is a single-vehicle zone:
  // one waits for the zone (naming the AGV inside), which waits for its
  // node: a wait-for cycle the resolver breaks; the run ends, never stalled.
  ScenarioBuilder s;
  for (int i = 0; i < 5; ++i) s.node("w" + std::to_string(i), 1.5 * i, 0.0);
  s.park("P1", 0.0, -1.5).park("P2", 6.0, -1.5);
  s.edge("P1", "w0").edge("P2", "w4");
  for (int i = 0; i < 4; ++i) s.edge("w" + std::to_string(i), "w" + std::to_string(i + 1));
  s.node("h", 3.0, 1.5, NodeKind::halt).edge("w2", "h");
  s.task("w0", "w4").task("w4", "w0");
  SimulationConfig config;
  const TrafficZone zone{"mid", ZoneRule::single_vehicle, {s.at("w1"), s.at("w2"), s.at("w3")}, {}};
  config.zones = {zone};
  ShortestPolicy policy(s.layout);
  const auto out = testing::run_scenario(s, policy, config);
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 2u);
  EXPECT_TRUE(validate(s.layout, out.trace, {zone}).empty());
  ASSERT_FALSE(out.result.deadlocks.empty()) << "the zone wait closed a cycle";
  EXPECT_EQ(out.result.deadlocks.front().agvs.size(), 2u);
}

TEST(TraceCheckZones, FindsASecondAgvDrivingIntoASingleVehicleZone) {
  Line line;
  const NodeIndex a = line.s.at("a"), b = line.s.at("b"), d = line.s.at("d"), e = line.s.at("e");
  const std::vector<TraceEvent> trace = {
      {0.0, TraceKind::place, 0, a},
      {0.0, TraceKind::place, 1, e},
      {1.0, TraceKind::depart, 0, a, b, line.arc("a", "b").aisle},
      {2.0, TraceKind::arrive, 0, b},
      {3.0, TraceKind::depart, 1, e, d, line.arc("e", "d").aisle},
      {4.0, TraceKind::arrive, 1, d},
  };
  const auto single = validate(line.s.layout, trace, {line.zone(ZoneRule::single_vehicle)});
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].agv_a, 0u);
  EXPECT_EQ(single[0].agv_b, 1u);
  EXPECT_NE(single[0].what.find("zone 'Z'"), std::string::npos) << single[0].what;
  EXPECT_EQ(validate(line.s.layout, trace, {line.zone(ZoneRule::same_direction)}).size(), 1u)
      << "entered from the other end: another way";
  EXPECT_TRUE(validate(line.s.layout, trace).empty()) << "no zone, no breach";
}

}  // namespace
}  // namespace agvsim
