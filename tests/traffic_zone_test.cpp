// Traffic zones (openTCS blocks) in the safety layer and the engine: who a
// single_vehicle or same_direction zone admits, who waits and when they are
// woken, AGVs placed inside at the start, and that runs keep the rules (the
// trace checker proves it, and finds the breach in the same run without the
// zone): a rotation a zone refuses resolved by a back-off, a same_direction
// corridor taking followers and holding the oncoming AGV.
#include "support/scenario_builder.hpp"

#include "agvsim/core/safety_layer.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <tuple>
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

// The line with a spur x off c, outside the zone: a way out of its middle.
struct Spur : Line {
  Spur() { s.node("x", 4.0, 2.0).edge("c", "x"); }
};

TEST(TrafficZone, AgvsPlacedInsideKeepTheZoneUntilTheyAllLeft) {
  // Several may start in a single_vehicle zone: nobody else enters until
  // the last of them has left.
  Spur line;
  SafetyLayer safety(line.s.layout, {line.zone(ZoneRule::single_vehicle)});
  ASSERT_TRUE(safety.place(0, line.s.at("b")));
  ASSERT_TRUE(safety.place(1, line.s.at("d")));
  ASSERT_TRUE(safety.place(2, line.s.at("e")));
  EXPECT_EQ(safety.zone_users(0), (std::vector<std::size_t>{0, 1}));
  EXPECT_FALSE(safety.check(0, line.s.at("b"), line.arc("b", "c"))) << "inside, it moves within the zone";
  line.drive(safety, 1, "d", "c");
  line.drive(safety, 1, "c", "x");
  const auto refusal = safety.check(2, line.s.at("e"), line.arc("e", "d"));
  ASSERT_TRUE(refusal.has_value()) << "one of them is still inside";
  EXPECT_EQ(refusal->zone, 0u);
  EXPECT_EQ(refusal->blocker, 0u);
  line.drive(safety, 0, "b", "a");
  EXPECT_TRUE(safety.zone_users(0).empty());
  EXPECT_FALSE(safety.check(2, line.s.at("e"), line.arc("e", "d")));
}

TEST(TrafficZone, SameDirectionZoneWithAnAgvPlacedInsideAdmitsNobodyUntilItLeft) {
  // Placed, it entered by no way: whichever way it leaves by, an AGV let in
  // from either end might meet it.
  Spur line;
  SafetyLayer safety(line.s.layout, {line.zone(ZoneRule::same_direction)});
  ASSERT_TRUE(safety.place(0, line.s.at("c")));
  ASSERT_TRUE(safety.place(1, line.s.at("a")));
  ASSERT_TRUE(safety.place(2, line.s.at("e")));
  for (const auto& [agv, from, to] : {std::tuple{1u, "a", "b"}, std::tuple{2u, "e", "d"}}) {
    const auto refused = safety.check(agv, line.s.at(from), line.arc(from, to));
    ASSERT_TRUE(refused.has_value()) << from;
    EXPECT_EQ(refused->zone, 0u);
    EXPECT_EQ(refused->blocker, 0u);
  }
  line.drive(safety, 0, "c", "x");
  EXPECT_FALSE(safety.check(1, line.s.at("a"), line.arc("a", "b"))) << "empty, the zone admits either way again";
  EXPECT_FALSE(safety.check(2, line.s.at("e"), line.arc("e", "d")));
}

// A one-way ring o -> z1 -> z2 -> o, an AGV on each node, each with a task
// further on: a wait-for cycle whose rotation would put all three on the
// ring's aisles, a single_vehicle zone (its nodes are not members: standing
// there, an AGV is outside). A bay h off o is the refuge; done, they go to
// the park spots off the ring.
struct Ring {
  Ring() {
    s.node("o", 0, 0).node("z1", 3, 0).node("z2", 1.5, 2.6);
    s.edge("o", "z1", 1, AisleDirection::forward).edge("z1", "z2", 1, AisleDirection::forward);
    s.edge("z2", "o", 1, AisleDirection::forward);
    s.node("h", -3, 0, NodeKind::halt).edge("o", "h");
    // Park spots off the ring, where they go when done (not onto the ring).
    s.park("q1", 5, -1.5).park("q2", 1.5, 5.6).park("q3", 0, -3);
    s.edge("z1", "q1").edge("z2", "q2").edge("o", "q3");
    s.task("z2", "z1").task("o", "z2").task("z1", "o");
    zone = TrafficZone{"ring", ZoneRule::single_vehicle, {}, {aisle("o", "z1"), aisle("z1", "z2"), aisle("z2", "o")}};
  }
  AisleIndex aisle(const std::string& from, const std::string& to) const {
    return s.layout.arc_between(s.at(from), s.at(to))->aisle;
  }
  testing::RunOutput run(bool with_zone) const {
    SimulationConfig config;
    config.start_nodes = {s.at("o"), s.at("z1"), s.at("z2")};
    config.idle = IdleRule::nearest_park;
    if (with_zone) config.zones = {zone};
    ShortestPolicy policy(s.layout);
    return testing::run_scenario(s, policy, config);
  }
  ScenarioBuilder s;
  TrafficZone zone;
};

bool resolved_by(const RunResult& result, const std::string& phrase) {
  return std::any_of(result.deadlocks.begin(), result.deadlocks.end(), [&](const DeadlockRecord& deadlock) {
    return deadlock.resolution.find(phrase) != std::string::npos;
  });
}

TEST(TrafficZoneEngine, ACycleWhoseRotationAZoneRefusesIsResolvedByABackOff) {
  const Ring ring;
  const auto free = ring.run(false);
  ASSERT_EQ(free.result.status, RunStatus::completed);
  EXPECT_TRUE(resolved_by(free.result, "rotation of AGVs")) << "without the zone the cycle rotates";
  const auto zoned = ring.run(true);
  EXPECT_EQ(zoned.result.status, RunStatus::completed) << "no gridlock: no waiting for the watchdog";
  EXPECT_EQ(zoned.result.tasks_completed, 3u);
  EXPECT_TRUE(resolved_by(zoned.result, "the rotation would break a traffic zone's rule: AGV"));
  EXPECT_FALSE(resolved_by(zoned.result, "rotation of AGVs"));
  const auto violations = validate(ring.s.layout, zoned.trace, {ring.zone});
  EXPECT_TRUE(violations.empty()) << violations.front().what;
}

// Who is inside a zone when, from a trace, by the trace checker's rule: from
// the departure onto one of its nodes or aisles until standing on none.
struct Stay {
  std::size_t agv = 0;
  double begin_s = 0.0, end_s = 0.0;
  NodeIndex entered_from = kNoNode;
};

std::vector<Stay> stays_in(const TrafficZone& zone, const std::vector<TraceEvent>& trace) {
  const auto member = [&](NodeIndex n) {
    return std::find(zone.nodes.begin(), zone.nodes.end(), n) != zone.nodes.end();
  };
  std::vector<Stay> stays;
  std::map<std::size_t, std::size_t> open;
  for (const TraceEvent& e : trace) {
    bool inside = false;
    if (e.kind == TraceKind::depart) inside = member(e.to_node);
    else if (e.kind == TraceKind::arrive || e.kind == TraceKind::place) inside = member(e.node);
    else continue;
    if (inside && !open.contains(e.agv)) {
      open[e.agv] = stays.size();
      stays.push_back({e.agv, e.time_s, 1e300, e.node});
    } else if (!inside && open.contains(e.agv)) {
      stays[open[e.agv]].end_s = e.time_s;
      open.erase(e.agv);
    }
  }
  return stays;
}

// An AGV's first stay entered from `from` (the first eastbound trip of AGVs
// 1 and 2, AGV 3's first westbound one).
Stay first(const std::vector<Stay>& stays, std::size_t agv, NodeIndex from) {
  const auto it = std::find_if(stays.begin(), stays.end(),
                               [&](const Stay& st) { return st.agv == agv && st.entered_from == from; });
  EXPECT_NE(it, stays.end()) << "AGV " << agv + 1;
  return it == stays.end() ? Stay{} : *it;
}

// A corridor w - b - c - d - e of two-lane aisles (opposite traffic may
// pass) under a same_direction zone b, c, d: AGVs 1 and 2 drive east
// through it one behind the other, AGV 3 west.
struct Corridor {
  Corridor() {
    s.node("w", 0, 0);
    for (int i = 1; i <= 3; ++i) s.node(std::string(1, static_cast<char>('a' + i)), 4.0 * i, 0);
    s.node("e", 16, 0);
    s.edge("w", "b", 2).edge("b", "c", 2).edge("c", "d", 2).edge("d", "e", 2);
    s.node("w1", -3, 2, NodeKind::halt).node("w2", -3, -2, NodeKind::halt).node("w3", -3, 0, NodeKind::halt);
    s.node("e1", 19, 2, NodeKind::halt).node("e2", 19, -2, NodeKind::halt).node("e3", 19, 0, NodeKind::halt);
    for (const char* bay : {"w1", "w2", "w3"}) s.edge(bay, "w");
    for (const char* bay : {"e1", "e2", "e3"}) s.edge(bay, "e");
    s.park("P1", -6, 2).park("P2", -6, -2).park("P3", 22, 0);
    s.edge("P1", "w1").edge("P2", "w2").edge("P3", "e3");
    // AGV 3's order comes later: it reaches the corridor while 1 and 2 are in it.
    s.task("w1", "e1").task("w2", "e2").task("e3", "w3", 12.0);
    zone = TrafficZone{"corridor", ZoneRule::same_direction, {s.at("b"), s.at("c"), s.at("d")}, {}};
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

TEST(TrafficZoneEngine, SameDirectionCorridorTakesFollowersAndHoldsTheOncomingAgvUntilEmpty) {
  const Corridor corridor;
  const auto free = corridor.run(false);
  ASSERT_EQ(free.result.status, RunStatus::completed);
  EXPECT_FALSE(validate(corridor.s.layout, free.trace, {corridor.zone}).empty())
      << "without the zone AGV 3 meets the others inside";
  const auto zoned = corridor.run(true);
  ASSERT_EQ(zoned.result.status, RunStatus::completed);
  EXPECT_EQ(zoned.result.tasks_completed, 3u);
  const auto violations = validate(corridor.s.layout, zoned.trace, {corridor.zone});
  EXPECT_TRUE(violations.empty()) << violations.front().what;
  const auto stays = stays_in(corridor.zone, zoned.trace);
  const Stay one = first(stays, 0, corridor.s.at("w")), two = first(stays, 1, corridor.s.at("w"));
  const Stay three = first(stays, 2, corridor.s.at("e"));
  EXPECT_LT(std::max(one.begin_s, two.begin_s), std::min(one.end_s, two.end_s)) << "both eastbound inside at once";
  EXPECT_GE(three.begin_s, std::max(one.end_s, two.end_s)) << "AGV 3 entered only once the zone was empty";
  const auto waited_at_d = [&](const std::vector<TraceEvent>& trace) {
    return std::any_of(trace.begin(), trace.end(), [&](const TraceEvent& e) {
      return e.kind == TraceKind::wait_begin && e.agv == 2 && e.to_node == corridor.s.at("d") &&
             e.time_s < three.begin_s;
    });
  };
  EXPECT_TRUE(waited_at_d(zoned.trace)) << "AGV 3 waited at the zone's east end";
  // The same run without the zone: AGV 3 comes in while they are inside.
  const auto free_stays = stays_in(corridor.zone, free.trace);
  const Stay free_one = first(free_stays, 0, corridor.s.at("w")), free_two = first(free_stays, 1, corridor.s.at("w"));
  EXPECT_LT(first(free_stays, 2, corridor.s.at("e")).begin_s, std::max(free_one.end_s, free_two.end_s));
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
