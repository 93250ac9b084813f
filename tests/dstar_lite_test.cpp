// Specification of DStarLite: it must always agree with planning from scratch.
#include "agvsim/graph/dstar_lite.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <ostream>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using ArcKey = std::pair<NodeIndex, NodeIndex>;
using CostTable = std::map<ArcKey, double>;  // directed arc -> current cost

NodeIndex add(Layout& layout, const std::string& id, double x_m, double y_m) {
  return layout.add_node(Node{id, NodeKind::waypoint, Point{x_m, y_m}, {}});
}

void join(Layout& layout, NodeIndex a, NodeIndex b, AisleDirection direction) {
  Aisle aisle;
  aisle.from = a;
  aisle.to = b;
  aisle.length_m = distance_m(layout.node(a).position, layout.node(b).position);
  aisle.direction = direction;
  layout.add_aisle(aisle);
}

Layout line_layout(int count) {
  Layout layout;
  for (int i = 0; i < count; ++i) add(layout, "n" + std::to_string(i), i, 0.0);
  for (int i = 0; i + 1 < count; ++i) {
    join(layout, static_cast<NodeIndex>(i), static_cast<NodeIndex>(i + 1), AisleDirection::both);
  }
  return layout;
}

// A width x height grid with 1 m spacing: most straight links, some diagonals,
// some of them one-way.
Layout random_grid(int width, int height, std::mt19937_64& rng) {
  Layout layout;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) add(layout, std::to_string(x) + "_" + std::to_string(y), x, y);
  }
  std::bernoulli_distribution straight(0.85), diagonal(0.2), one_way(0.2), flip(0.5);
  const auto at = [&](int x, int y) { return static_cast<NodeIndex>(y * width + x); };
  const auto link = [&](NodeIndex a, NodeIndex b) {
    if (flip(rng)) std::swap(a, b);
    join(layout, a, b, one_way(rng) ? AisleDirection::forward : AisleDirection::both);
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (x + 1 < width && straight(rng)) link(at(x, y), at(x + 1, y));
      if (y + 1 < height && straight(rng)) link(at(x, y), at(x, y + 1));
      if (x + 1 < width && y + 1 < height && diagonal(rng)) link(at(x, y), at(x + 1, y + 1));
    }
  }
  return layout;
}

CostTable distance_table(const Layout& layout) {
  CostTable table;
  for (const Aisle& aisle : layout.aisles()) {
    table[{aisle.from, aisle.to}] = aisle.length_m;
    if (aisle.direction == AisleDirection::both) table[{aisle.to, aisle.from}] = aisle.length_m;
  }
  return table;
}

// Reference: textbook Dijkstra from `from`, on the test's own cost table.
double reference_cost(std::size_t node_count, const CostTable& table, NodeIndex from,
                      NodeIndex to) {
  std::vector<std::vector<std::pair<NodeIndex, double>>> out(node_count);
  for (const auto& [arc, cost] : table) out[arc.first].emplace_back(arc.second, cost);
  std::vector<double> dist(node_count, INFINITY);
  using Item = std::pair<double, NodeIndex>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[from] = 0.0;
  queue.emplace(0.0, from);
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    for (const auto& [v, c] : out[u]) {
      if (d + c < dist[v]) {
        dist[v] = d + c;
        queue.emplace(dist[v], v);
      }
    }
  }
  return dist[to];
}

// The path must be drivable under the table's costs, end at the goal and cost
// what cost_to_goal() says.
void expect_consistent_path(DStarLite& planner, const CostTable& table, double expected) {
  const std::vector<NodeIndex> path = planner.path();
  if (!std::isfinite(expected)) {
    EXPECT_TRUE(path.empty());
    EXPECT_EQ(planner.next_hop(), kNoNode);
    EXPECT_EQ(planner.cost_to_goal(), kUnreachable);
    return;
  }
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), planner.start());
  EXPECT_EQ(path.back(), planner.goal());
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) total += table.at({path[i], path[i + 1]});
  EXPECT_NEAR(total, expected, 1e-9 * (1.0 + expected));
  EXPECT_NEAR(planner.cost_to_goal(), expected, 1e-9 * (1.0 + expected));
  if (path.size() > 1) {
    EXPECT_EQ(planner.next_hop(), path[1]);
  }
}

TEST(DStarLite, PlansAlongALine) {
  const Layout layout = line_layout(5);
  DStarLite planner(layout, 0, 4);
  EXPECT_EQ(planner.path(), (std::vector<NodeIndex>{0, 1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(planner.cost_to_goal(), 4.0);
  EXPECT_EQ(planner.next_hop(), 1U);
  planner.move_start(1);
  EXPECT_EQ(planner.next_hop(), 2U);
  EXPECT_DOUBLE_EQ(planner.cost_to_goal(), 3.0);
}

TEST(DStarLite, AtTheGoalThereIsNoNextHop) {
  const Layout layout = line_layout(3);
  DStarLite planner(layout, 2, 2);
  EXPECT_EQ(planner.next_hop(), kNoNode);
  EXPECT_EQ(planner.path(), (std::vector<NodeIndex>{2}));
  EXPECT_DOUBLE_EQ(planner.cost_to_goal(), 0.0);
}

TEST(DStarLite, ReportsAnUnreachableGoal) {
  Layout layout = line_layout(3);
  const NodeIndex island = add(layout, "island", 9, 9);
  DStarLite planner(layout, 0, island);
  EXPECT_EQ(planner.next_hop(), kNoNode);
  EXPECT_TRUE(planner.path().empty());
  EXPECT_EQ(planner.cost_to_goal(), kUnreachable);
}

TEST(DStarLite, BlockingTheOnlyAisleCutsTheGoalOffAndUnblockingRestoresIt) {
  const Layout layout = line_layout(4);
  DStarLite planner(layout, 0, 3);
  ASSERT_DOUBLE_EQ(planner.cost_to_goal(), 3.0);
  planner.set_arc_cost(1, 2, kUnreachable);
  EXPECT_EQ(planner.cost_to_goal(), kUnreachable);
  EXPECT_EQ(planner.next_hop(), kNoNode);
  // The reverse arc of the two-way aisle is a separate arc.
  EXPECT_DOUBLE_EQ(planner.arc_cost(2, 1), 1.0);
  planner.set_arc_cost(1, 2, 1.0);
  EXPECT_DOUBLE_EQ(planner.cost_to_goal(), 3.0);
  EXPECT_EQ(planner.path(), (std::vector<NodeIndex>{0, 1, 2, 3}));
}

TEST(DStarLite, DetoursAroundABlockedArc) {
  // Square a b c d: a -> b direct (1 m) or a-d-c-b (3 m).
  Layout layout;
  const auto a = add(layout, "a", 0, 0), b = add(layout, "b", 1, 0);
  const auto c = add(layout, "c", 1, 1), d = add(layout, "d", 0, 1);
  join(layout, a, b, AisleDirection::both);
  join(layout, a, d, AisleDirection::both);
  join(layout, d, c, AisleDirection::both);
  join(layout, c, b, AisleDirection::both);
  DStarLite planner(layout, a, b);
  EXPECT_EQ(planner.path(), (std::vector<NodeIndex>{a, b}));
  planner.set_arc_cost(a, b, kUnreachable);
  EXPECT_EQ(planner.path(), (std::vector<NodeIndex>{a, d, c, b}));
  EXPECT_DOUBLE_EQ(planner.cost_to_goal(), 3.0);
}

TEST(DStarLite, RejectsAChangeToAnArcThatDoesNotExist) {
  const Layout layout = line_layout(3);
  DStarLite planner(layout, 0, 2);
  EXPECT_THROW(planner.set_arc_cost(0, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(planner.set_arc_cost(0, 1, -1.0), std::invalid_argument);
  EXPECT_THROW(DStarLite(layout, 0, 7), std::invalid_argument);
}

TEST(DStarLite, RepairsLocallyWhenAFarAwayArcChanges) {
  std::mt19937_64 rng(7);
  Layout layout;
  const int side = 30;
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) add(layout, std::to_string(x) + "_" + std::to_string(y), x, y);
  }
  const auto at = [&](int x, int y) { return static_cast<NodeIndex>(y * side + x); };
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      if (x + 1 < side) join(layout, at(x, y), at(x + 1, y), AisleDirection::both);
      if (y + 1 < side) join(layout, at(x, y), at(x, y + 1), AisleDirection::both);
    }
  }
  DStarLite planner(layout, at(0, 0), at(side - 1, 0));
  const std::vector<NodeIndex> before = planner.path();
  const std::size_t initial = planner.expansions();
  planner.set_arc_cost(at(5, side - 1), at(6, side - 1), kUnreachable);
  EXPECT_EQ(planner.path(), before);
  EXPECT_LT(planner.expansions() - initial, initial / 10);
}

struct RandomScenario {
  std::uint64_t seed;
  double heuristic_scale;
  friend void PrintTo(const RandomScenario& s, std::ostream* out) {
    *out << "seed " << s.seed << ", heuristic scale " << s.heuristic_scale;
  }
};

class DStarLiteAgreesWithDijkstra : public ::testing::TestWithParam<RandomScenario> {};

TEST_P(DStarLiteAgreesWithDijkstra, AfterRandomCostChangesBlocksAndMoves) {
  const RandomScenario scenario = GetParam();
  std::mt19937_64 rng(scenario.seed);
  const Layout layout = random_grid(12, 10, rng);
  CostTable table = distance_table(layout);
  const CostTable lengths = table;
  std::vector<ArcKey> arcs;
  for (const auto& entry : table) arcs.push_back(entry.first);

  const auto last_node = static_cast<NodeIndex>(layout.node_count() - 1);
  std::uniform_int_distribution<NodeIndex> any_node(0, last_node);
  std::uniform_int_distribution<std::size_t> any_arc(0, arcs.size() - 1);
  std::uniform_int_distribution<int> changes_per_round(1, 6);
  std::uniform_real_distribution<double> factor(1.0, 5.0);  // keeps Euclid admissible
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  const NodeIndex goal = any_node(rng);
  DStarLite planner(layout, any_node(rng), goal, ArcCosts::distance(layout),
                    scenario.heuristic_scale);
  expect_consistent_path(planner, table,
                         reference_cost(layout.node_count(), table, planner.start(), goal));

  int unreachable_rounds = 0;
  for (int round = 0; round < 300; ++round) {
    const int changes = changes_per_round(rng);
    for (int i = 0; i < changes; ++i) {
      const ArcKey arc = arcs[any_arc(rng)];
      const double draw = unit(rng);
      const double cost = draw < 0.3   ? kUnreachable                   // block
                          : draw < 0.6 ? lengths.at(arc)                 // unblock
                                       : lengths.at(arc) * factor(rng);  // congestion
      table[arc] = cost;
      planner.set_arc_cost(arc.first, arc.second, cost);
    }
    // Advance a few steps along the current plan, or jump (a new task).
    const double move = unit(rng);
    if (move < 0.1 || planner.start() == goal) {
      planner.move_start(any_node(rng));
    } else if (move < 0.7) {
      for (int step = 0; step < 3; ++step) {
        const NodeIndex hop = planner.next_hop();
        if (hop == kNoNode) break;
        planner.move_start(hop);
      }
    }
    const double expected =
        reference_cost(layout.node_count(), table, planner.start(), goal);
    if (!std::isfinite(expected)) ++unreachable_rounds;
    SCOPED_TRACE("round " + std::to_string(round));
    expect_consistent_path(planner, table, expected);
    if (::testing::Test::HasFailure()) break;
  }
  // The scenario must really exercise both outcomes.
  EXPECT_GT(unreachable_rounds, 0);
  EXPECT_LT(unreachable_rounds, 300);
}

INSTANTIATE_TEST_SUITE_P(Seeds, DStarLiteAgreesWithDijkstra,
                         ::testing::Values(RandomScenario{1, 1.0}, RandomScenario{2, 1.0},
                                           RandomScenario{3, 1.0}, RandomScenario{4, 0.0},
                                           RandomScenario{5, 0.0}, RandomScenario{6, 0.5}));

// --- reset(): a reused search must be indistinguishable from a fresh one ---

// Same route, cost, next hop and work as DStarLite(graph, start, goal).
void expect_same_as_fresh(DStarLite& reused, const DStarLiteGraph& graph) {
  DStarLite fresh(graph, reused.start(), reused.goal());
  EXPECT_EQ(reused.path(), fresh.path());
  EXPECT_EQ(reused.cost_to_goal(), fresh.cost_to_goal());  // bit-identical
  EXPECT_EQ(reused.next_hop(), fresh.next_hop());
  EXPECT_EQ(reused.expansions(), fresh.expansions());
}

TEST(DStarLiteReset, ToANewGoalGivesTheFreshSearchsPathAndCost) {
  std::mt19937_64 rng(11);
  const Layout layout = random_grid(12, 10, rng);
  const DStarLiteGraph graph = make_dstar_lite_graph(layout);
  DStarLite planner(graph, 0, 119);
  ASSERT_TRUE(std::isfinite(planner.cost_to_goal()));
  planner.reset(5, 60);
  EXPECT_EQ(planner.start(), 5U);
  EXPECT_EQ(planner.goal(), 60U);
  expect_same_as_fresh(planner, graph);
  const double expected = reference_cost(layout.node_count(), distance_table(layout), 5, 60);
  EXPECT_NEAR(planner.cost_to_goal(), expected, 1e-9 * (1.0 + expected));
}

// Decided semantics: set_arc_cost lasts until reset(); the new leg starts from
// the graph's base costs, exactly like a new search.
TEST(DStarLiteReset, RestoresTheBaseCostsThatSetArcCostChanged) {
  const Layout layout = line_layout(4);
  const DStarLiteGraph graph = make_dstar_lite_graph(layout);
  DStarLite planner(graph, 0, 3);
  planner.set_arc_cost(1, 2, kUnreachable);
  planner.set_arc_cost(2, 3, 7.0);
  ASSERT_EQ(planner.cost_to_goal(), kUnreachable);
  planner.reset(0, 3);
  EXPECT_DOUBLE_EQ(planner.arc_cost(1, 2), 1.0);
  EXPECT_DOUBLE_EQ(planner.arc_cost(2, 3), 1.0);
  EXPECT_DOUBLE_EQ(planner.cost_to_goal(), 3.0);
  EXPECT_EQ(planner.path(), (std::vector<NodeIndex>{0, 1, 2, 3}));
  EXPECT_THROW(planner.reset(0, 9), std::invalid_argument);
}

TEST(DStarLiteReset, SearchesSharingAGraphDoNotSeeEachOthersCosts) {
  const Layout layout = line_layout(4);
  const DStarLiteGraph graph = make_dstar_lite_graph(layout);
  DStarLite blocked(graph, 0, 3), other(graph, 0, 3);
  blocked.set_arc_cost(1, 2, kUnreachable);
  EXPECT_EQ(blocked.cost_to_goal(), kUnreachable);
  EXPECT_DOUBLE_EQ(other.cost_to_goal(), 3.0);
  EXPECT_DOUBLE_EQ(other.arc_cost(1, 2), 1.0);
}

class DStarLiteResetAgreesWithFresh : public ::testing::TestWithParam<RandomScenario> {};

// Legs of random length with cost changes and moves in between, as an AGV's
// search lives through a shift; after every reset and every step the reused
// search must match a fresh one on the same graph (and Dijkstra on the costs).
TEST_P(DStarLiteResetAgreesWithFresh, OverManyRandomLegs) {
  const RandomScenario scenario = GetParam();
  std::mt19937_64 rng(scenario.seed);
  const Layout layout = random_grid(16, 12, rng);
  const DStarLiteGraph graph =
      make_dstar_lite_graph(layout, ArcCosts::distance(layout), scenario.heuristic_scale);
  const CostTable lengths = distance_table(layout);
  std::vector<ArcKey> arcs;
  for (const auto& entry : lengths) arcs.push_back(entry.first);
  const auto last_node = static_cast<NodeIndex>(layout.node_count() - 1);
  std::uniform_int_distribution<NodeIndex> any_node(0, last_node);
  std::uniform_int_distribution<std::size_t> any_arc(0, arcs.size() - 1);
  std::uniform_int_distribution<int> changes_per_leg(0, 4), steps_per_leg(0, 8);
  std::uniform_real_distribution<double> factor(1.0, 5.0);

  DStarLite planner(graph, any_node(rng), any_node(rng));
  int reachable_legs = 0;
  for (int leg = 0; leg < 200; ++leg) {
    SCOPED_TRACE("leg " + std::to_string(leg));
    planner.reset(any_node(rng), any_node(rng));
    expect_same_as_fresh(planner, graph);
    const double expected =
        reference_cost(layout.node_count(), lengths, planner.start(), planner.goal());
    if (std::isfinite(expected)) ++reachable_legs;
    expect_consistent_path(planner, lengths, expected);
    // Dirty the search before the next reset: raised and blocked arcs, steps.
    CostTable table = lengths;
    for (int i = changes_per_leg(rng); i > 0; --i) {
      const ArcKey arc = arcs[any_arc(rng)];
      table[arc] = std::bernoulli_distribution(0.5)(rng) ? kUnreachable
                                                         : lengths.at(arc) * factor(rng);
      planner.set_arc_cost(arc.first, arc.second, table[arc]);
    }
    for (int step = steps_per_leg(rng); step > 0; --step) {
      const NodeIndex hop = planner.next_hop();
      if (hop == kNoNode) break;
      planner.move_start(hop);
    }
    expect_consistent_path(
        planner, table,
        reference_cost(layout.node_count(), table, planner.start(), planner.goal()));
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(reachable_legs, 100);  // the comparison must mostly be about real routes
}

INSTANTIATE_TEST_SUITE_P(Seeds, DStarLiteResetAgreesWithFresh,
                         ::testing::Values(RandomScenario{21, 1.0}, RandomScenario{22, 0.0},
                                           RandomScenario{23, 0.5}));

}  // namespace
}  // namespace agvsim
