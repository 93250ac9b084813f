// TurnAwareCostToGo: one reverse Dijkstra per goal on the line graph gives,
// for any node and heading, the same cost as a TurnAwarePlanner query, so the
// route-level actions rank their first arcs by the planner's own measure.
#include "agvsim/graph/geometry.hpp"
#include "agvsim/graph/heading_search.hpp"
#include "agvsim/graph/turn_aware_cost_to_go.hpp"

#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

constexpr double kPi = std::numbers::pi;
const std::vector<double> kHeadings = {0.0, kPi / 2, kPi, -kPi / 2, 0.7, -2.5};

std::vector<TurnPenalty> penalties() {
  TurnPenalty none;
  TurnPenalty per_rad;
  per_rad.per_rad = 1.0;
  TurnPenalty mixed;
  mixed.per_turn = 2.0;
  mixed.per_rad = 0.5;
  return {none, per_rad, mixed};
}

// g<x><y> at (2x, 3y) m, 3 x 3, 4-connected, with a diagonal short cut
// g00-g11, a one-way aisle g20 -> g21 (so g21 -> g20 must go round), a trap T
// entered by a one-way aisle from g22 (nothing leaves it) and a source S
// whose only aisle leaves it one way into g02 (nothing reaches it).
ScenarioBuilder grid_with_turns() {
  ScenarioBuilder s;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) s.node("g" + std::to_string(x) + std::to_string(y), 2.0 * x, 3.0 * y);
  }
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      const std::string here = "g" + std::to_string(x) + std::to_string(y);
      if (x < 2) s.edge(here, "g" + std::to_string(x + 1) + std::to_string(y));
      if (y < 2 && !(x == 2 && y == 0)) s.edge(here, "g" + std::to_string(x) + std::to_string(y + 1));
    }
  }
  s.edge("g20", "g21", 1, AisleDirection::forward);
  s.edge("g00", "g11");
  s.node("T", 6.0, 6.0).edge("g22", "T", 1, AisleDirection::forward);
  s.node("S", -2.0, 6.0).edge("S", "g02", 1, AisleDirection::forward);
  return s;
}

TEST(TurnAwareCostToGo, CostFromEveryNodeAndHeadingEqualsThePlannersRouteCost) {
  const ScenarioBuilder s = grid_with_turns();
  TurnAwarePlanner planner(s.layout);
  std::size_t reachable = 0, unreachable = 0;
  for (const TurnPenalty& penalty : penalties()) {
    TurnAwareCostToGo to_go(s.layout, penalty);
    for (NodeIndex goal = 0; goal < s.layout.node_count(); ++goal) {
      for (NodeIndex from = 0; from < s.layout.node_count(); ++from) {
        for (const double heading : kHeadings) {
          const Route route = planner.shortest_route_with_turns(from, heading, goal, penalty);
          const double cost = to_go.cost_from(from, heading, goal);
          const std::string where = s.layout.node(from).id + " -> " + s.layout.node(goal).id +
                                    " heading " + std::to_string(heading) + " per_turn " +
                                    std::to_string(penalty.per_turn) + " per_rad " +
                                    std::to_string(penalty.per_rad);
          if (route.found()) {
            ++reachable;
            EXPECT_NEAR(cost, route.cost, 1e-9) << where;
          } else {
            ++unreachable;
            EXPECT_EQ(cost, kUnreachable) << where;
          }
        }
      }
    }
  }
  // The layout exercises both cases.
  EXPECT_GT(reachable, 100U);
  EXPECT_GT(unreachable, 10U);
}

TEST(TurnAwareCostToGo, CostViaAnArcIsItsTurnItsLengthAndThePlannersCostFromItsHead) {
  const ScenarioBuilder s = grid_with_turns();
  TurnAwarePlanner planner(s.layout);
  TurnPenalty penalty;
  penalty.per_turn = 0.25;
  penalty.per_rad = 1.0;
  TurnAwareCostToGo to_go(s.layout, penalty);
  const NodeIndex goal = s.at("g22");
  for (NodeIndex at = 0; at < s.layout.node_count(); ++at) {
    if (at == goal) continue;
    for (const double heading : kHeadings) {
      for (const Arc& arc : s.layout.arcs_from(at)) {
        const double arc_heading = heading_rad(s.layout.node(at).position, s.layout.node(arc.to).position);
        const Route rest = planner.shortest_route_with_turns(arc.to, arc_heading, goal, penalty);
        const double expected = rest.found() ? penalty(std::abs(turn_angle_rad(heading, arc_heading))) +
                                                   arc.length_m + rest.cost
                                             : kUnreachable;
        const double got = to_go.cost_via(at, heading, arc, goal);
        if (std::isfinite(expected)) {
          EXPECT_NEAR(got, expected, 1e-9) << s.layout.node(at).id << " via " << s.layout.node(arc.to).id;
        } else {
          EXPECT_EQ(got, kUnreachable) << s.layout.node(at).id << " via " << s.layout.node(arc.to).id;
        }
      }
    }
  }
}

TEST(TurnAwareCostToGo, TurnsMakeTheCostDependOnTheHeading) {
  // A straight run east from g00 to g20 costs its 4 m when already facing
  // east, and a half turn more when facing west.
  const ScenarioBuilder s = grid_with_turns();
  TurnPenalty penalty;
  penalty.per_rad = 1.0;
  TurnAwareCostToGo to_go(s.layout, penalty);
  EXPECT_NEAR(to_go.cost_from(s.at("g00"), 0.0, s.at("g20")), 4.0, 1e-9);
  EXPECT_NEAR(to_go.cost_from(s.at("g00"), kPi, s.at("g20")), 4.0 + kPi, 1e-9);
  EXPECT_EQ(to_go.penalty().per_rad, 1.0);
}

TEST(TurnAwareCostToGo, GoalBehindAOneWayAisleIsUnreachable) {
  const ScenarioBuilder s = grid_with_turns();
  TurnAwareCostToGo to_go(s.layout, TurnPenalty{0.0, 1.0});
  // Nothing leaves the trap, nothing enters the source.
  for (const double heading : kHeadings) {
    EXPECT_EQ(to_go.cost_from(s.at("T"), heading, s.at("g00")), kUnreachable);
    EXPECT_EQ(to_go.cost_from(s.at("g11"), heading, s.at("S")), kUnreachable);
    EXPECT_TRUE(std::isinf(to_go.cost_from(s.at("g22"), heading, s.at("S"))));
  }
  // The one-way aisle is driven its way only: g21 -> g20 goes round by g11, g10.
  EXPECT_NEAR(to_go.cost_from(s.at("g20"), kPi / 2, s.at("g21")), 3.0, 1e-9);
  EXPECT_GT(to_go.cost_from(s.at("g21"), -kPi / 2, s.at("g20")), 3.0 + 4.0);
  // The way into the trap and out of the source exist.
  EXPECT_TRUE(std::isfinite(to_go.cost_from(s.at("g00"), 0.0, s.at("T"))));
  EXPECT_TRUE(std::isfinite(to_go.cost_from(s.at("S"), 0.0, s.at("g00"))));
}

TEST(TurnAwareCostToGo, IsZeroAtTheGoalWhateverTheHeading) {
  const ScenarioBuilder s = grid_with_turns();
  TurnAwareCostToGo to_go(s.layout, TurnPenalty{1.0, 1.0});
  for (const double heading : kHeadings) EXPECT_EQ(to_go.cost_from(s.at("g11"), heading, s.at("g11")), 0.0);
}

TEST(TurnAwareCostToGo, SearchesOncePerGoalAndAnswersLaterQueriesFromTheCache) {
  const ScenarioBuilder s = grid_with_turns();
  TurnAwareCostToGo to_go(s.layout, TurnPenalty{0.0, 1.0});
  EXPECT_EQ(to_go.cached_goals(), 0U);
  const std::vector<double>& first = to_go.arc_costs_to(s.at("g22"));
  EXPECT_EQ(first.size(), 2 * s.layout.aisle_count());
  for (NodeIndex n = 0; n < s.layout.node_count(); ++n) to_go.cost_from(n, 0.0, s.at("g22"));
  EXPECT_EQ(to_go.cached_goals(), 1U);
  EXPECT_EQ(&to_go.arc_costs_to(s.at("g22")), &first);
  to_go.cost_from(s.at("g00"), 0.0, s.at("g20"));
  EXPECT_EQ(to_go.cached_goals(), 2U);
  // A missing reverse slot (the one-way aisles) is no arc: unreachable.
  const AisleIndex one_way = s.layout.arc_between(s.at("g20"), s.at("g21"))->aisle;
  EXPECT_EQ(first[2 * one_way + 1], kUnreachable);
}

}  // namespace
}  // namespace agvsim
