// Specification of SafeIntervalPlanner: earliest arrival around other AGVs'
// reservations, timed exactly as the engine drives.
#include "agvsim/policies/safe_interval_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>

namespace agvsim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEast = 0.0;
constexpr double kNorth = kPi / 2;

NodeIndex add(Layout& layout, const std::string& id, double x_m, double y_m,
              NodeKind kind = NodeKind::waypoint) {
  return layout.add_node(Node{id, kind, Point{x_m, y_m}, {}});
}

AisleIndex join(Layout& layout, NodeIndex a, NodeIndex b, int lanes = 2) {
  Aisle aisle;
  aisle.from = a;
  aisle.to = b;
  aisle.length_m = distance_m(layout.node(a).position, layout.node(b).position);
  aisle.lanes = lanes;
  return layout.add_aisle(aisle);
}

bool visits(const TimedPlan& plan, NodeIndex n) {
  return std::any_of(plan.steps.begin(), plan.steps.end(),
                     [n](const PlanStep& s) { return s.node == n; });
}

// The plan fits the table: reserving it (margins included) meets no refusal.
bool fits(const ReservationTable& table, const Layout& layout, const TimedPlan& plan,
          std::size_t agv, double margin_s) {
  ReservationTable copy = table;
  return reserve_plan(copy, layout, plan, agv, margin_s);
}

// Plans for agv and reserves the plan, as the reserve policy does.
TimedPlan plan_and_reserve(SafeIntervalPlanner& planner, ReservationTable& table,
                           const Layout& layout, const PlanRequest& request) {
  const auto plan = planner.plan(request, table);
  EXPECT_TRUE(plan.has_value());
  if (!plan) return {};
  EXPECT_TRUE(reserve_plan(table, layout, *plan, request.agv, planner.config().safety_margin_s));
  return *plan;
}

TEST(SafeIntervalPlanner, PlanDurationsAreTheEnginesTurnAndDriveDurations) {
  Layout layout;
  const NodeIndex w = add(layout, "w", 0, 0);
  const NodeIndex j = add(layout, "j", 4, 0);
  const NodeIndex n = add(layout, "n", 4, 3);
  join(layout, w, j);
  join(layout, j, n);
  MotionConfig motion;
  motion.max_reverse_speed_mps = 0.5;
  motion.acceleration_mps2 = 0.5;
  motion.max_turn_rate_radps = 2.0;
  motion.following_gap_m = 1.5;
  SafeIntervalPlanner planner(layout, motion);
  ReservationTable table(layout);

  // Facing west at w: the way to j is driven in reverse, without turning;
  // at j the AGV still faces west and turns right by pi/2 to head north.
  const auto plan = planner.plan({0, w, kPi, 5.0, n}, table);
  ASSERT_TRUE(plan.has_value());
  ASSERT_EQ(plan->steps.size(), 3u);
  const auto& s = plan->steps;
  EXPECT_EQ(s[0].node, w);
  EXPECT_EQ(s[1].node, j);
  EXPECT_EQ(s[2].node, n);
  EXPECT_DOUBLE_EQ(s[0].arrive_s, 5.0);
  EXPECT_DOUBLE_EQ(s[0].depart_s, 5.0);  // nothing to wait for
  EXPECT_DOUBLE_EQ(s[1].arrive_s, 5.0 + drive_duration_s(motion, 4.0, 0.5));
  EXPECT_DOUBLE_EQ(s[0].cleared_s, 5.0 + drive_duration_s(motion, 1.5, 0.5));
  EXPECT_DOUBLE_EQ(s[1].depart_s, s[1].arrive_s);
  const double turn_s = turn_duration_s(motion, kPi / 2);
  EXPECT_DOUBLE_EQ(s[2].arrive_s, s[1].depart_s + turn_s + drive_duration_s(motion, 3.0, 1.0));
  EXPECT_DOUBLE_EQ(s[1].cleared_s, s[1].depart_s + turn_s + drive_duration_s(motion, 1.5, 1.0));
  EXPECT_EQ(s[2].depart_s, kForever_s);
  EXPECT_EQ(s[2].cleared_s, kForever_s);
  EXPECT_DOUBLE_EQ(plan->arrival_s(), s[2].arrive_s);
}

TEST(SafeIntervalPlanner, WaitsInACorridorUntilTheReservedNodeIsFree) {
  Layout layout;
  const NodeIndex a = add(layout, "a", 0, 0);
  const NodeIndex b = add(layout, "b", 4, 0);
  const NodeIndex c = add(layout, "c", 8, 0);
  join(layout, a, b);
  join(layout, b, c);
  SafeIntervalPlanner planner(layout, MotionConfig{});
  const double margin = planner.config().safety_margin_s;
  ReservationTable table(layout);
  ASSERT_TRUE(table.reserve_node(1, b, {0.0, 10.0}));

  const auto plan = planner.plan({0, a, kEast, 0.0, c}, table);
  ASSERT_TRUE(plan.has_value());
  ASSERT_EQ(plan->steps.size(), 3u);
  // b is held from the decision to go there, padded by the margin.
  EXPECT_DOUBLE_EQ(plan->steps[0].depart_s, 10.0 + margin);
  EXPECT_DOUBLE_EQ(plan->arrival_s(), 10.0 + margin + 8.0);
  EXPECT_TRUE(fits(table, layout, *plan, 0, margin));
}

TEST(SafeIntervalPlanner, WaitsAtAJunctionForACrossingAgvToPass) {
  //        n
  //        |
  //  w --- j --- e
  //        |
  //        s
  Layout layout;
  const NodeIndex w = add(layout, "w", 0, 0);
  const NodeIndex j = add(layout, "j", 4, 0);
  const NodeIndex e = add(layout, "e", 8, 0);
  const NodeIndex n = add(layout, "n", 4, 4);
  const NodeIndex s = add(layout, "s", 4, -4);
  join(layout, w, j);
  join(layout, j, e);
  join(layout, s, j);
  join(layout, j, n);
  SafeIntervalPlanner planner(layout, MotionConfig{});
  const double margin = planner.config().safety_margin_s;
  ReservationTable table(layout);

  // AGV 1 crosses s -> j -> n first: it holds j from t = 0 (minus the margin)
  // until it is a following gap (1 m) past j, at 5 s.
  const TimedPlan crossing = plan_and_reserve(planner, table, layout, {1, s, kNorth, 0.0, n});
  ASSERT_EQ(crossing.steps.size(), 3u);
  EXPECT_DOUBLE_EQ(crossing.steps[1].cleared_s, 5.0);

  // Unhindered, AGV 0 would be at j at 4 s; it waits at w instead.
  const auto plan = planner.plan({0, w, kEast, 0.0, e}, table);
  ASSERT_TRUE(plan.has_value());
  ASSERT_EQ(plan->steps.size(), 3u);
  EXPECT_EQ(plan->steps[1].node, j);
  EXPECT_DOUBLE_EQ(plan->steps[0].depart_s, 5.0 + 2 * margin);
  EXPECT_DOUBLE_EQ(plan->arrival_s(), 5.0 + 2 * margin + 8.0);
  EXPECT_TRUE(fits(table, layout, *plan, 0, margin));
}

// w -- x -- y -- z, every aisle one lane; a halt bay p beside x, an exit q
// below x.
struct NarrowCorridor {
  Layout layout;
  NodeIndex w, x, y, z, p, q;
  AisleIndex xy;
};

NarrowCorridor narrow_corridor() {
  NarrowCorridor k;
  k.w = add(k.layout, "w", 0, 0);
  k.x = add(k.layout, "x", 4, 0);
  k.y = add(k.layout, "y", 8, 0);
  k.z = add(k.layout, "z", 12, 0);
  k.p = add(k.layout, "p", 4, 3, NodeKind::halt);
  k.q = add(k.layout, "q", 4, -3);
  join(k.layout, k.w, k.x, 1);
  k.xy = join(k.layout, k.x, k.y, 1);
  join(k.layout, k.y, k.z, 1);
  join(k.layout, k.x, k.p, 1);
  join(k.layout, k.x, k.q, 1);
  return k;
}

TEST(SafeIntervalPlanner, WaitsForANarrowAisleToClearInsteadOfMeetingHeadOn) {
  NarrowCorridor k = narrow_corridor();
  SafeIntervalPlanner planner(k.layout, MotionConfig{});
  const double margin = planner.config().safety_margin_s;
  ReservationTable table(k.layout);
  // AGV 1 comes down the corridor from z and leaves it at x for q.
  const TimedPlan oncoming =
      plan_and_reserve(planner, table, k.layout, {1, k.z, kPi, 0.0, k.q});
  ASSERT_EQ(oncoming.steps.size(), 4u);
  const double oncoming_on_xy_until_s = oncoming.steps[2].arrive_s;  // reaches x

  const auto plan = planner.plan({0, k.w, kEast, 0.0, k.z}, table);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->goal(), k.z);
  ASSERT_GE(plan->steps.size(), 3u);
  ASSERT_EQ(plan->steps[1].node, k.x);
  ASSERT_EQ(plan->steps[2].node, k.y);
  EXPECT_TRUE(fits(table, k.layout, *plan, 0, margin));
  // It may only start up x -> y once the oncoming AGV is off that aisle.
  for (std::size_t i = 0; i + 1 < plan->steps.size(); ++i) {
    if (plan->steps[i].node == k.x && plan->steps[i + 1].node == k.y) {
      EXPECT_GE(plan->steps[i].depart_s, oncoming_on_xy_until_s + 2 * margin);
    }
  }
  EXPECT_GT(plan->steps[0].depart_s, 0.0);  // it waited at w
  EXPECT_FALSE(table.aisle_conflict(0, k.xy, k.x, {plan->steps[1].depart_s - margin,
                                                    plan->steps[2].arrive_s + margin}));
}

TEST(SafeIntervalPlanner, DodgesIntoAHaltBayToLetAnOncomingAgvPass) {
  NarrowCorridor k = narrow_corridor();
  SafeIntervalPlanner planner(k.layout, MotionConfig{});
  const double margin = planner.config().safety_margin_s;
  ReservationTable table(k.layout);
  // AGV 1 drives the whole corridor z -> w; AGV 0 stands at x wanting z, so
  // straight ahead it would meet AGV 1 head-on, and w is AGV 1's for good.
  const TimedPlan oncoming =
      plan_and_reserve(planner, table, k.layout, {1, k.z, kPi, 0.0, k.w});
  ASSERT_EQ(oncoming.steps.size(), 4u);

  const auto plan = planner.plan({0, k.x, kEast, 0.0, k.z}, table);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->goal(), k.z);
  EXPECT_TRUE(visits(*plan, k.p) || visits(*plan, k.q));
  EXPECT_TRUE(fits(table, k.layout, *plan, 0, margin));
  // Out of x before AGV 1 heads for it, back only after it cleared x.
  EXPECT_LE(plan->steps[0].cleared_s + margin, oncoming.steps[1].depart_s - margin);
  const auto back_at_x = std::find_if(plan->steps.begin() + 1, plan->steps.end(),
                                      [&](const PlanStep& s) { return s.node == k.x; });
  ASSERT_NE(back_at_x, plan->steps.end());
  EXPECT_GE(back_at_x->arrive_s, oncoming.steps[2].cleared_s);
}

TEST(SafeIntervalPlanner, FindsNoPlanToAGoalHeldForever) {
  NarrowCorridor k = narrow_corridor();
  SafeIntervalPlanner planner(k.layout, MotionConfig{});
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(1, k.z, {30.0, kForever_s}));
  EXPECT_FALSE(planner.plan({0, k.w, kEast, 0.0, k.z}, table).has_value());
  EXPECT_GT(planner.last_expansions(), 0u);
}

TEST(SafeIntervalPlanner, IgnoresBrokenReservationsOfTheNodeItStandsOn) {
  NarrowCorridor k = narrow_corridor();
  SafeIntervalPlanner planner(k.layout, MotionConfig{});
  const double margin = planner.config().safety_margin_s;
  ReservationTable table(k.layout);
  // AGV 1 meant to be at w now and again from 6 s; AGV 0 is there instead.
  ASSERT_TRUE(table.reserve_node(1, k.w, {0.0, 5.0}));
  ASSERT_TRUE(table.reserve_node(1, k.w, {6.0, 30.0}));
  const auto plan = planner.plan({0, k.w, kEast, 2.0, k.z}, table);
  ASSERT_TRUE(plan.has_value());
  // The reservation still to come is respected: out of w before 6 s.
  EXPECT_LE(plan->steps[0].cleared_s + margin, 6.0 - margin);
  ReservationTable reserved = table;
  EXPECT_TRUE(reserve_plan(reserved, k.layout, *plan, 0, margin));
  // Later planners see w as AGV 0's while it stands there.
  const auto at_w = reserved.node_reservations(k.w);
  const auto mine = std::find_if(at_w.begin(), at_w.end(),
                                 [](const Reservation& r) { return r.agv == 0; });
  ASSERT_NE(mine, at_w.end());
  EXPECT_EQ(mine->during, (TimeInterval{2.0, plan->steps[0].cleared_s + margin}));
}

TEST(SafeIntervalPlanner, GivesUpAfterMaxExpansions) {
  NarrowCorridor k = narrow_corridor();
  SafeIntervalConfig config;
  config.max_expansions = 2;
  SafeIntervalPlanner planner(k.layout, MotionConfig{}, config);
  ReservationTable table(k.layout);
  EXPECT_FALSE(planner.plan({0, k.w, kEast, 0.0, k.z}, table).has_value());
  EXPECT_EQ(planner.last_expansions(), 2u);
  config.max_expansions = 100;
  SafeIntervalPlanner roomier(k.layout, MotionConfig{}, config);
  EXPECT_TRUE(roomier.plan({0, k.w, kEast, 0.0, k.z}, table).has_value());
}

TEST(SafeIntervalPlanner, EntersANodeFreedAtAnyTimeJustAfterTheMargin) {
  // 15.99 + 0.05 - 0.05 rounds below 15.99: the departure must still be
  // found, and its reservation must not overlap the one ending at 15.99.
  Layout layout;
  const NodeIndex a = add(layout, "a", 0, 0);
  const NodeIndex b = add(layout, "b", 4, 0);
  const NodeIndex c = add(layout, "c", 8, 0);
  join(layout, a, b);
  join(layout, b, c);
  SafeIntervalPlanner planner(layout, MotionConfig{});
  const double margin = planner.config().safety_margin_s;
  ReservationTable table(layout);
  const double freed_s = 15.99;
  ASSERT_LT((freed_s + margin) - margin, freed_s) << "the value must be one that rounds down";
  ASSERT_TRUE(table.reserve_node(1, b, {0.0, freed_s}));
  const auto plan = planner.plan({0, a, kEast, 0.0, c}, table);
  ASSERT_TRUE(plan.has_value());
  EXPECT_GE(plan->steps[0].depart_s - margin, freed_s);
  EXPECT_NEAR(plan->steps[0].depart_s, freed_s + margin, 1e-9);
  EXPECT_TRUE(fits(table, layout, *plan, 0, margin));
}

TEST(SafeIntervalPlanner, WeightOnMotionMakesItWaitRatherThanDetour) {
  //  d ------- e
  //  |         |
  //  a -- b -- c     b is AGV 1's for 15 s.
  Layout layout;
  const NodeIndex a = add(layout, "a", 0, 0);
  const NodeIndex b = add(layout, "b", 4, 0);
  const NodeIndex c = add(layout, "c", 8, 0);
  const NodeIndex d = add(layout, "d", 0, 3);
  const NodeIndex e = add(layout, "e", 8, 3);
  join(layout, a, b);
  join(layout, b, c);
  join(layout, a, d);
  join(layout, d, e);
  join(layout, e, c);
  ReservationTable table(layout);
  ASSERT_TRUE(table.reserve_node(1, b, {0.0, 15.0}));
  const PlanRequest request{0, a, kEast, 0.0, c};

  // Earliest arrival: round the block (14 m and three quarter turns, ~18.7 s)
  // beats waiting for b (15 s, then 8 m).
  SafeIntervalPlanner fastest(layout, MotionConfig{});
  const auto detour = fastest.plan(request, table);
  ASSERT_TRUE(detour.has_value());
  EXPECT_TRUE(visits(*detour, d));
  EXPECT_LT(detour->arrival_s(), 15.0 + 8.0);

  // The paper's energy (motion costs 7/3 more than standing): wait, drive straight.
  SafeIntervalConfig config;
  config.moving_weight = 7.0 / 3.0;
  SafeIntervalPlanner frugal(layout, MotionConfig{}, config);
  const auto straight = frugal.plan(request, table);
  ASSERT_TRUE(straight.has_value());
  ASSERT_EQ(straight->steps.size(), 3u);
  EXPECT_EQ(straight->steps[1].node, b);
  EXPECT_GE(straight->steps[0].depart_s, 15.0);
  EXPECT_TRUE(fits(table, layout, *straight, 0, frugal.config().safety_margin_s));
}

TEST(SafeIntervalPlanner, FollowsOneWayAisles) {
  Layout layout;
  const NodeIndex a = add(layout, "a", 0, 0);
  const NodeIndex b = add(layout, "b", 4, 0);
  const NodeIndex c = add(layout, "c", 4, 4);
  Aisle one_way{b, a, 4.0, AisleDirection::forward, kNoSpeedLimit, 1};
  layout.add_aisle(one_way);
  join(layout, a, c);
  join(layout, c, b);
  SafeIntervalPlanner planner(layout, MotionConfig{});
  ReservationTable table(layout);
  const auto plan = planner.plan({0, a, kEast, 0.0, b}, table);
  ASSERT_TRUE(plan.has_value());
  ASSERT_EQ(plan->steps.size(), 3u);
  EXPECT_EQ(plan->steps[1].node, c);
}

}  // namespace
}  // namespace agvsim
