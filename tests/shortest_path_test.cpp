// Specification of RoutePlanner (A*, reverse Dijkstra) and TurnAwarePlanner.
#include "agvsim/graph/heading_search.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace agvsim {
namespace {

NodeIndex add(Layout& layout, const std::string& id, double x_m, double y_m,
              NodeKind kind = NodeKind::waypoint, std::vector<std::string> aliases = {}) {
  return layout.add_node(Node{id, kind, Point{x_m, y_m}, std::move(aliases)});
}

AisleIndex join(Layout& layout, NodeIndex a, NodeIndex b,
                AisleDirection direction = AisleDirection::both) {
  Aisle aisle;
  aisle.from = a;
  aisle.to = b;
  aisle.length_m = distance_m(layout.node(a).position, layout.node(b).position);
  aisle.direction = direction;
  return layout.add_aisle(aisle);
}

// Nodes 0..count-1 on the x axis, 1 m apart, joined by two-way aisles.
Layout line_layout(int count) {
  Layout layout;
  for (int i = 0; i < count; ++i) add(layout, "n" + std::to_string(i), i, 0.0);
  for (int i = 0; i + 1 < count; ++i) {
    join(layout, static_cast<NodeIndex>(i), static_cast<NodeIndex>(i + 1));
  }
  return layout;
}

// width x height grid, 1 m spacing, node (x, y) has index y * width + x.
Layout grid_layout(int width, int height) {
  Layout layout;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      add(layout, "g" + std::to_string(x) + "_" + std::to_string(y), x, y);
    }
  }
  const auto at = [&](int x, int y) { return static_cast<NodeIndex>(y * width + x); };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (x + 1 < width) join(layout, at(x, y), at(x + 1, y));
      if (y + 1 < height) join(layout, at(x, y), at(x, y + 1));
    }
  }
  return layout;
}

TEST(RoutePlanner, FollowsALineEndToEnd) {
  const Layout layout = line_layout(5);
  RoutePlanner planner(layout);
  const Route route = planner.shortest_route(0, 4);
  ASSERT_TRUE(route.found());
  EXPECT_EQ(route.nodes, (std::vector<NodeIndex>{0, 1, 2, 3, 4}));
  EXPECT_EQ(route.aisles, (std::vector<AisleIndex>{0, 1, 2, 3}));
  EXPECT_DOUBLE_EQ(route.length_m, 4.0);
  EXPECT_DOUBLE_EQ(route.cost, 4.0);
}

TEST(RoutePlanner, RouteToItselfIsOneNodeOfLengthZero) {
  const Layout layout = line_layout(3);
  RoutePlanner planner(layout);
  const Route route = planner.shortest_route(1, 1);
  EXPECT_EQ(route.nodes, (std::vector<NodeIndex>{1}));
  EXPECT_DOUBLE_EQ(route.length_m, 0.0);
}

TEST(RoutePlanner, DetoursAroundAOneWayAisleDrivenAgainstItsDirection) {
  // Square a(0,0) b(1,0) c(1,1) d(0,1); a-b is one-way b -> a, so a -> b must
  // go round a-d-c-b.
  Layout layout;
  const auto a = add(layout, "a", 0, 0), b = add(layout, "b", 1, 0);
  const auto c = add(layout, "c", 1, 1), d = add(layout, "d", 0, 1);
  join(layout, b, a, AisleDirection::forward);
  join(layout, a, d);
  join(layout, d, c);
  join(layout, c, b);
  RoutePlanner planner(layout);
  const Route there = planner.shortest_route(a, b);
  EXPECT_EQ(there.nodes, (std::vector<NodeIndex>{a, d, c, b}));
  EXPECT_DOUBLE_EQ(there.length_m, 3.0);
  const Route back = planner.shortest_route(b, a);
  EXPECT_EQ(back.nodes, (std::vector<NodeIndex>{b, a}));
  EXPECT_DOUBLE_EQ(back.length_m, 1.0);
}

TEST(RoutePlanner, ReportsAnUnreachableTargetAsNotFound) {
  Layout layout = line_layout(3);
  const auto island = add(layout, "island", 10, 10);
  RoutePlanner planner(layout);
  const Route route = planner.shortest_route(0, island);
  EXPECT_FALSE(route.found());
  EXPECT_TRUE(route.nodes.empty());
  EXPECT_EQ(route.length_m, kUnreachable);
  // The planner is still usable after a failed query.
  EXPECT_DOUBLE_EQ(planner.shortest_route(0, 2).length_m, 2.0);
}

TEST(RoutePlanner, ToAnyPicksTheNearestTarget) {
  Layout layout = line_layout(7);  // doors at both ends
  RoutePlanner planner(layout);
  const std::vector<NodeIndex> doors = {0, 6};
  EXPECT_EQ(planner.shortest_route_to_any(2, doors).nodes.back(), 0U);
  EXPECT_EQ(planner.shortest_route_to_any(5, doors).nodes.back(), 6U);
  EXPECT_DOUBLE_EQ(planner.shortest_route_to_any(5, doors).length_m, 1.0);
  EXPECT_FALSE(planner.shortest_route_to_any(5, std::vector<NodeIndex>{}).found());
}

TEST(RoutePlanner, ToAnyResolvesAnAliasNamingSeveralNodes) {
  Layout layout;
  const auto w = add(layout, "w", 0, 0);
  const auto d1 = add(layout, "D1", -3, 0, NodeKind::door, {"Door"});
  const auto d2 = add(layout, "D2", 2, 0, NodeKind::door, {"Door"});
  join(layout, w, d1);
  join(layout, w, d2);
  RoutePlanner planner(layout);
  const Route route = planner.shortest_route_to_any(w, layout.resolve("Door"));
  EXPECT_EQ(route.nodes, (std::vector<NodeIndex>{w, d2}));
}

TEST(RoutePlanner, AvoidsBlockedNodesAndAisles) {
  const Layout layout = grid_layout(3, 3);  // 0 1 2 / 3 4 5 / 6 7 8 bottom-up
  RoutePlanner planner(layout);
  EXPECT_DOUBLE_EQ(planner.shortest_route(3, 5).length_m, 2.0);  // through 4
  const std::vector<NodeIndex> centre = {4};
  const Route around = planner.shortest_route(3, 5, RouteBlocks{centre, {}});
  ASSERT_TRUE(around.found());
  EXPECT_DOUBLE_EQ(around.length_m, 4.0);
  for (const NodeIndex n : around.nodes) EXPECT_NE(n, 4U);
  // Blocking only lasts for its query.
  EXPECT_DOUBLE_EQ(planner.shortest_route(3, 5).length_m, 2.0);

  const Layout row = line_layout(3);
  RoutePlanner row_planner(row);
  const std::vector<AisleIndex> first_aisle = {0};
  EXPECT_FALSE(row_planner.shortest_route(0, 2, RouteBlocks{{}, first_aisle}).found());
  EXPECT_FALSE(row_planner.shortest_route(2, 0, RouteBlocks{{}, first_aisle}).found());
}

TEST(RoutePlanner, ABlockedStartMayStillBeLeftButABlockedTargetNotEntered) {
  const Layout layout = line_layout(3);
  RoutePlanner planner(layout);
  const std::vector<NodeIndex> start = {0};
  EXPECT_TRUE(planner.shortest_route(0, 2, RouteBlocks{start, {}}).found());
  const std::vector<NodeIndex> target = {2};
  EXPECT_FALSE(planner.shortest_route(0, 2, RouteBlocks{target, {}}).found());
}

TEST(RoutePlanner, ArcCostsChangeTheChoiceButLengthStaysInMetres) {
  // Two routes a -> b: direct (10 m, slow 0.5 m/s aisle) or via c (2 x 6 m at 2 m/s).
  Layout layout;
  const auto a = add(layout, "a", 0, 0), b = add(layout, "b", 10, 0), c = add(layout, "c", 5, 3);
  Aisle direct{a, b, 10.0, AisleDirection::both, 0.5, 1};
  layout.add_aisle(direct);
  layout.add_aisle(Aisle{a, c, 6.0, AisleDirection::both, 2.0, 1});
  layout.add_aisle(Aisle{c, b, 6.0, AisleDirection::both, 2.0, 1});
  RoutePlanner planner(layout);
  EXPECT_EQ(planner.shortest_route(a, b).nodes, (std::vector<NodeIndex>{a, b}));
  const ArcCosts energy = travel_energy_costs(layout, 100.0, 2.0);  // 100 W
  const Route cheap = planner.shortest_route(a, b, energy);
  EXPECT_EQ(cheap.nodes, (std::vector<NodeIndex>{a, c, b}));
  EXPECT_DOUBLE_EQ(cheap.length_m, 12.0);
  EXPECT_DOUBLE_EQ(cheap.cost, 600.0);  // 100 W * 12 m / 2 m/s
}

TEST(RoutePlanner, DistancesToFollowArcDirections) {
  // 0 -> 1 one-way, 1 - 2 two-way; node 3 isolated.
  Layout layout;
  const auto n0 = add(layout, "0", 0, 0), n1 = add(layout, "1", 1, 0);
  const auto n2 = add(layout, "2", 2, 0), n3 = add(layout, "3", 5, 5);
  join(layout, n0, n1, AisleDirection::forward);
  join(layout, n1, n2);
  RoutePlanner planner(layout);
  const std::vector<double> to_two = planner.distances_to(n2);
  EXPECT_DOUBLE_EQ(to_two[n0], 2.0);
  EXPECT_DOUBLE_EQ(to_two[n1], 1.0);
  EXPECT_DOUBLE_EQ(to_two[n2], 0.0);
  EXPECT_EQ(to_two[n3], kUnreachable);
  const std::vector<double> to_zero = planner.distances_to(n0);
  EXPECT_EQ(to_zero[n1], kUnreachable);  // the one-way aisle cannot be driven back
  EXPECT_EQ(to_zero[n2], kUnreachable);
}

TEST(RoutePlanner, DistancesToMatchSingleQueriesOnAGrid) {
  const Layout layout = grid_layout(6, 4);
  RoutePlanner planner(layout);
  const std::vector<NodeIndex> blocked = {8, 9, 14};
  const RouteBlocks blocks{blocked, {}};
  const std::vector<double> field = planner.distances_to(23, blocks);
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const Route route = planner.shortest_route(n, 23, blocks);
    EXPECT_DOUBLE_EQ(field[n], route.length_m) << "from node " << n;
  }
}

TEST(ArcCosts, HeuristicScaleNeverOverestimates) {
  Layout layout;
  const auto a = add(layout, "a", 0, 0), b = add(layout, "b", 4, 0);
  layout.add_aisle(Aisle{a, b, 5.0, AisleDirection::forward, 1.0, 1});
  EXPECT_DOUBLE_EQ(ArcCosts::distance(layout).heuristic_scale(), 5.0 / 4.0);
  EXPECT_DOUBLE_EQ(travel_energy_costs(layout, 10.0, 2.0).heuristic_scale(), 10.0 * 5.0 / 4.0);
  EXPECT_THROW(ArcCosts::from_function(layout, [](NodeIndex, const Arc&) { return -1.0; }),
               std::invalid_argument);
}

// Two equal-length ways from the bottom-left to the top-right corner of a 3x3
// grid: the staircase and the L have the same 4 m, the L turns once.
TEST(TurnAwarePlanner, PrefersFewerTurnsWhenThePenaltyIsLarge) {
  const Layout layout = grid_layout(3, 3);
  TurnAwarePlanner planner(layout);
  TurnPenalty penalty;
  penalty.per_turn = 10.0;
  const Route route = planner.shortest_route_with_turns(0, 0.0, 8, penalty);
  ASSERT_TRUE(route.found());
  EXPECT_EQ(route.nodes, (std::vector<NodeIndex>{0, 1, 2, 5, 8}));  // east, then north
  EXPECT_DOUBLE_EQ(route.length_m, 4.0);
  EXPECT_DOUBLE_EQ(route.cost, 14.0);
  // Starting north-bound, the other L is the one with a single turn.
  const Route north = planner.shortest_route_with_turns(0, std::numbers::pi / 2, 8, penalty);
  EXPECT_EQ(north.nodes, (std::vector<NodeIndex>{0, 3, 6, 7, 8}));
}

TEST(TurnAwarePlanner, ChargesTheTurnFromTheStartHeading) {
  const Layout layout = line_layout(3);
  TurnAwarePlanner planner(layout);
  TurnPenalty penalty;
  penalty.per_rad = 1.0;
  // Facing west at node 0 while the route goes east: a half turn first.
  const Route route = planner.shortest_route_with_turns(0, std::numbers::pi, 2, penalty);
  EXPECT_NEAR(route.cost, 2.0 + std::numbers::pi, 1e-12);
  const Route any = planner.shortest_route_with_turns(0, std::nullopt, 2, penalty);
  EXPECT_DOUBLE_EQ(any.cost, 2.0);
}

TEST(TurnAwarePlanner, TakesALongerStraightRouteOverAShortWindingOne) {
  // a -> b straight 5 m, or a zigzag a-p-q-b of 4.2 m with three sharp turns
  // (the straight aisle is drawn curved: its length exceeds the gap).
  Layout layout;
  const auto a = add(layout, "a", 0, 0), b = add(layout, "b", 4, 0);
  const auto p = add(layout, "p", 1, 0.2), q = add(layout, "q", 3, -0.2);
  layout.add_aisle(Aisle{a, b, 5.0, AisleDirection::both, kNoSpeedLimit, 1});
  layout.add_aisle(Aisle{a, p, 1.2, AisleDirection::both, kNoSpeedLimit, 1});
  layout.add_aisle(Aisle{p, q, 1.8, AisleDirection::both, kNoSpeedLimit, 1});
  layout.add_aisle(Aisle{q, b, 1.2, AisleDirection::both, kNoSpeedLimit, 1});
  TurnAwarePlanner planner(layout);
  TurnPenalty none;
  EXPECT_EQ(planner.shortest_route_with_turns(a, 0.0, b, none).nodes,
            (std::vector<NodeIndex>{a, p, q, b}));
  TurnPenalty stiff;
  stiff.per_turn = 1.0;
  EXPECT_EQ(planner.shortest_route_with_turns(a, 0.0, b, stiff).nodes,
            (std::vector<NodeIndex>{a, b}));
}

TEST(TurnAwarePlanner, MatchesPlainDistanceWhenThePenaltyIsZero) {
  const Layout layout = grid_layout(7, 5);
  RoutePlanner plain(layout);
  TurnAwarePlanner turning(layout);
  const std::vector<NodeIndex> blocked = {9, 10, 17, 24};
  const RouteBlocks blocks{blocked, {}};
  for (NodeIndex from = 0; from < layout.node_count(); from += 3) {
    for (NodeIndex to = 0; to < layout.node_count(); to += 2) {
      const Route a = plain.shortest_route(from, to, blocks);
      const Route b = turning.shortest_route_with_turns(from, 1.0, to, TurnPenalty{}, blocks);
      EXPECT_EQ(a.found(), b.found()) << from << " -> " << to;
      if (a.found()) {
        EXPECT_DOUBLE_EQ(a.length_m, b.length_m) << from << " -> " << to;
        EXPECT_DOUBLE_EQ(b.cost, b.length_m);
      }
    }
  }
}

TEST(TurnAwarePlanner, ReportsUnreachableAndRespectsBlocks) {
  const Layout layout = line_layout(4);
  TurnAwarePlanner planner(layout);
  const std::vector<NodeIndex> blocked = {2};
  EXPECT_FALSE(
      planner.shortest_route_with_turns(0, std::nullopt, 3, TurnPenalty{}, {blocked, {}}).found());
  EXPECT_TRUE(planner.shortest_route_with_turns(0, std::nullopt, 3, TurnPenalty{}).found());
}

}  // namespace
}  // namespace agvsim
