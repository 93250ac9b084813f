// Specification of ReservationTable: who may hold a node or drive a narrow
// aisle when, and what is left free.
#include "agvsim/policies/reservation_table.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

// a --(one lane)-- b ==(two lanes)== c
struct Corridor {
  Layout layout;
  NodeIndex a, b, c;
  AisleIndex narrow, wide;
};

Corridor corridor() {
  Corridor k;
  k.a = k.layout.add_node(Node{"a", NodeKind::waypoint, {0, 0}, {}});
  k.b = k.layout.add_node(Node{"b", NodeKind::waypoint, {4, 0}, {}});
  k.c = k.layout.add_node(Node{"c", NodeKind::waypoint, {8, 0}, {}});
  Aisle narrow{k.a, k.b, 4.0, AisleDirection::both, kNoSpeedLimit, 1};
  Aisle wide{k.b, k.c, 4.0, AisleDirection::both, kNoSpeedLimit, 2};
  k.narrow = k.layout.add_aisle(narrow);
  k.wide = k.layout.add_aisle(wide);
  return k;
}

TEST(ReservationTable, RefusesHeadOnEntry) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_aisle(0, k.narrow, k.a, {0.0, 4.0}));
  EXPECT_FALSE(table.reserve_aisle(1, k.narrow, k.b, {3.0, 7.0}));
  const auto conflict = table.aisle_conflict(1, k.narrow, k.b, {3.0, 7.0});
  ASSERT_TRUE(conflict.has_value());
  EXPECT_EQ(conflict->agv, 0u);
  // Once the first AGV is through, the other way is free.
  EXPECT_TRUE(table.reserve_aisle(1, k.narrow, k.b, {4.0, 8.0}));
}

TEST(ReservationTable, LetsAgvsFollowOnANarrowAisle) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_aisle(0, k.narrow, k.a, {0.0, 4.0}));
  EXPECT_TRUE(table.reserve_aisle(1, k.narrow, k.a, {2.0, 6.0}));
  EXPECT_EQ(table.aisle_passages(k.narrow, k.a).size(), 2u);
}

TEST(ReservationTable, WideAisleCarriesBothWays) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  EXPECT_FALSE(table.is_one_lane(k.wide));
  EXPECT_TRUE(table.reserve_aisle(0, k.wide, k.b, {0.0, 4.0}));
  EXPECT_TRUE(table.reserve_aisle(1, k.wide, k.c, {0.0, 4.0}));
  EXPECT_FALSE(table.aisle_conflict(1, k.wide, k.c, {0.0, 4.0}).has_value());
}

TEST(ReservationTable, RefusesOverlappingNodeReservations) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(0, k.b, {2.0, 5.0}));
  EXPECT_FALSE(table.reserve_node(1, k.b, {4.0, 6.0}));
  EXPECT_FALSE(table.reserve_node(1, k.b, {1.0, 2.5}));
  EXPECT_FALSE(table.reserve_node(1, k.b, {3.0, 4.0}));  // inside
  EXPECT_FALSE(table.reserve_node(1, k.b, {0.0, 9.0}));  // around
  EXPECT_EQ(table.node_reservations(k.b).size(), 1u);
  // Half-open intervals: touching is not overlapping.
  EXPECT_TRUE(table.reserve_node(1, k.b, {5.0, 6.0}));
  EXPECT_TRUE(table.reserve_node(1, k.b, {0.0, 2.0}));
  // An AGV's own reservations do not conflict with each other, others' do.
  EXPECT_TRUE(table.reserve_node(0, k.b, {2.5, 5.0}));
  EXPECT_FALSE(table.reserve_node(0, k.b, {4.5, 5.5}));  // 1 holds [5, 6)
}

TEST(ReservationTable, KeepsNodeReservationsSortedByBegin) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(0, k.a, {10.0, 12.0}));
  ASSERT_TRUE(table.reserve_node(1, k.a, {0.0, 1.0}));
  ASSERT_TRUE(table.reserve_node(2, k.a, {5.0, 6.0}));
  const auto list = table.node_reservations(k.a);
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].agv, 1u);
  EXPECT_EQ(list[1].agv, 2u);
  EXPECT_EQ(list[2].agv, 0u);
}

TEST(ReservationTable, SafeIntervalsAreTheGapsBetweenOtherAgvs) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(1, k.b, {2.0, 4.0}));
  ASSERT_TRUE(table.reserve_node(2, k.b, {4.0, 5.0}));  // back to back: one blocked span
  ASSERT_TRUE(table.reserve_node(1, k.b, {8.0, 9.0}));
  ASSERT_TRUE(table.reserve_node(0, k.b, {5.5, 6.5}));  // the asking AGV's own: ignored

  const std::vector<TimeInterval> expected = {{0.0, 2.0}, {5.0, 8.0}, {9.0, kForever_s}};
  EXPECT_EQ(table.safe_intervals(k.b, 0.0, 0), expected);
  // From inside a reservation: the first gap opens when it ends.
  const std::vector<TimeInterval> later = {{5.0, 8.0}, {9.0, kForever_s}};
  EXPECT_EQ(table.safe_intervals(k.b, 3.0, 0), later);
  // The owner of [8, 9) sees it as free.
  const std::vector<TimeInterval> for_one = {{0.0, 4.0}, {5.0, 5.5}, {6.5, kForever_s}};
  EXPECT_EQ(table.safe_intervals(k.b, 0.0, 1), for_one);
}

TEST(ReservationTable, ReservationForeverLeavesNoLastGap) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(1, k.c, {3.0, kForever_s}));
  const std::vector<TimeInterval> expected = {{0.0, 3.0}};
  EXPECT_EQ(table.safe_intervals(k.c, 0.0, 0), expected);
  EXPECT_TRUE(table.safe_intervals(k.c, 3.0, 0).empty());
}

TEST(ReservationTable, ReleaseFreesEverythingOfTheAgv) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(0, k.a, {0.0, 3.0}));
  ASSERT_TRUE(table.reserve_node(0, k.b, {1.0, kForever_s}));
  ASSERT_TRUE(table.reserve_aisle(0, k.narrow, k.a, {1.0, 5.0}));
  ASSERT_TRUE(table.reserve_node(1, k.c, {0.0, 2.0}));
  ASSERT_FALSE(table.reserve_node(2, k.b, {4.0, 6.0}));

  table.release(0);
  EXPECT_TRUE(table.node_reservations(k.a).empty());
  EXPECT_TRUE(table.node_reservations(k.b).empty());
  EXPECT_TRUE(table.aisle_passages(k.narrow, k.a).empty());
  EXPECT_EQ(table.node_reservations(k.c).size(), 1u);  // other AGVs keep theirs
  EXPECT_TRUE(table.reserve_node(2, k.b, {4.0, 6.0}));
  EXPECT_TRUE(table.reserve_aisle(2, k.narrow, k.b, {1.0, 5.0}));
}

TEST(ReservationTable, ReleaseFromATimeKeepsThePast) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(0, k.a, {0.0, 10.0}));
  ASSERT_TRUE(table.reserve_node(0, k.b, {6.0, 12.0}));
  ASSERT_TRUE(table.reserve_aisle(0, k.narrow, k.a, {2.0, 8.0}));

  table.release_from(0, 5.0);
  ASSERT_EQ(table.node_reservations(k.a).size(), 1u);
  EXPECT_EQ(table.node_reservations(k.a)[0].during, (TimeInterval{0.0, 5.0}));
  EXPECT_TRUE(table.node_reservations(k.b).empty());
  ASSERT_EQ(table.aisle_passages(k.narrow, k.a).size(), 1u);
  EXPECT_EQ(table.aisle_passages(k.narrow, k.a)[0].during, (TimeInterval{2.0, 5.0}));
  EXPECT_FALSE(table.reserve_node(1, k.a, {4.0, 6.0}));
  EXPECT_TRUE(table.reserve_node(1, k.a, {5.0, 6.0}));
}

TEST(ReservationTable, ForgetsWhatHasEnded) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(0, k.a, {0.0, 3.0}));
  ASSERT_TRUE(table.reserve_node(1, k.a, {3.0, 8.0}));
  ASSERT_TRUE(table.reserve_aisle(0, k.narrow, k.a, {0.0, 3.0}));
  table.forget_before(4.0);
  ASSERT_EQ(table.node_reservations(k.a).size(), 1u);
  EXPECT_EQ(table.node_reservations(k.a)[0].agv, 1u);
  EXPECT_EQ(table.reservation_count(), 1u);
}

TEST(ReservationTable, EmptyIntervalReservesNothing) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  EXPECT_TRUE(table.reserve_node(0, k.a, {2.0, 2.0}));
  EXPECT_EQ(table.reservation_count(), 0u);
}

TEST(ReservationTable, StandingAgvOverridesBrokenReservations) {
  const Corridor k = corridor();
  ReservationTable table(k.layout);
  ASSERT_TRUE(table.reserve_node(1, k.b, {0.0, kForever_s}));  // a plan that cannot come true
  ASSERT_TRUE(table.reserve_node(2, k.a, {2.0, 4.0}));
  ASSERT_TRUE(table.reserve_node(2, k.a, {6.0, 7.0}));
  // Standing at a from 3 s: the reservation already begun does not count,
  // the next one does.
  EXPECT_EQ(table.standing_interval(k.a, 3.0, 0), (TimeInterval{3.0, 6.0}));
  EXPECT_EQ(table.standing_interval(k.b, 3.0, 0), (TimeInterval{3.0, kForever_s}));
  table.reserve_standing(0, k.b, {3.0, 5.0});
  EXPECT_EQ(table.node_reservations(k.b).size(), 2u);
  EXPECT_TRUE(table.node_conflict(2, k.b, {4.0, 4.5}).has_value());
}

}  // namespace
}  // namespace agvsim
