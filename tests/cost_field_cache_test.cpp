// The shared reverse cost fields: the same distances as a fresh Dijkstra,
// bit for bit (whole, multi-source, or cut short), a least-recently-used
// eviction that never holds more than its cap, and the nearest-AGV search
// fifo-nearest uses picking the AGV of the old full-table rule, ties included.
#include "../core/src/distance_cache.hpp"
#include "agvsim/core/cost_field_cache.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "support/random_layout.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <cstddef>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using testing::random_layout;

// Arc costs that are not lengths: joules at a speed that depends on the arc.
ArcCosts random_costs(const Layout& layout, std::mt19937& rng) {
  std::vector<double> per_aisle(layout.aisle_count());
  std::uniform_real_distribution<double> factor(0.3, 3.0);
  for (double& f : per_aisle) f = factor(rng);
  return ArcCosts::from_function(layout,
                                 [&](NodeIndex, const Arc& arc) { return 100.0 * arc.length_m * per_aisle[arc.aisle]; });
}

std::vector<double> elementwise_min(const std::vector<std::vector<double>>& fields) {
  std::vector<double> least = fields.front();
  for (const auto& f : fields) {
    for (std::size_t i = 0; i < f.size(); ++i) least[i] = std::min(least[i], f[i]);
  }
  return least;
}

TEST(CostFieldCache, FieldsEqualAFreshDijkstraBitForBitOnRandomLayouts) {
  std::mt19937 rng(19);
  for (int trial = 0; trial < 20; ++trial) {
    const Layout layout = random_layout(rng, 4 + trial % 5, 3 + trial % 4);
    RoutePlanner planner(layout);
    CostFieldCache metres(layout, ArcCosts::distance(layout));
    CostFieldCache energy(layout, random_costs(layout, rng));
    const ArcCosts& energy_costs = energy.costs();
    for (NodeIndex t = 0; t < layout.node_count(); ++t) {
      const NodeIndex one[] = {t};
      EXPECT_EQ(metres.field(one), planner.distances_to(t)) << "trial " << trial << " target " << t;
      EXPECT_EQ(energy.field(one), planner.costs_to(t, energy_costs)) << "trial " << trial << " target " << t;
    }
    // A target set (an alias such as "Door") is the minimum of its targets' fields.
    std::uniform_int_distribution<NodeIndex> any(0, static_cast<NodeIndex>(layout.node_count() - 1));
    for (int k = 0; k < 10; ++k) {
      const std::vector<NodeIndex> set = {any(rng), any(rng), any(rng)};
      std::vector<std::vector<double>> each;
      for (const NodeIndex t : set) each.push_back(planner.costs_to(t, energy_costs));
      EXPECT_EQ(energy.field(set), elementwise_min(each)) << "trial " << trial;
      const std::vector<NodeIndex> reordered = {set[2], set[0], set[1], set[0]};
      EXPECT_EQ(energy.field(reordered), elementwise_min(each)) << "trial " << trial;
    }
  }
}

TEST(CostFieldCache, ASearchCutShortHasSettledItsNodesAtTheirFinalCostInOrder) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Layout layout = random_layout(rng, 6, 5);
    RoutePlanner planner(layout);
    const ArcCosts costs = random_costs(layout, rng);
    ReverseCostSearch search(layout);
    const NodeIndex target = static_cast<NodeIndex>(trial % layout.node_count());
    const std::vector<double> full = planner.costs_to(target, costs);
    const NodeIndex targets[] = {target};
    search.start(targets, costs);
    double last = 0.0;
    for (std::size_t k = 0; k < layout.node_count() / 3; ++k) {
      const std::optional<SettledNode> s = search.next();
      if (!s) break;
      EXPECT_EQ(s->cost, full[s->node]);
      EXPECT_EQ(search.settled_cost(s->node), full[s->node]);
      EXPECT_GE(s->cost, last);
      last = s->cost;
    }
  }
}

// The settling order of a heap of (cost, node) pairs with lazy deletion, the
// open list ReverseCostSearch had before its indexed heap: the indexed heap
// must settle the same nodes in the same order, ties included.
std::vector<SettledNode> lazy_heap_order(const Layout& layout, std::span<const NodeIndex> targets,
                                         const ArcCosts& costs) {
  std::vector<double> cost(layout.node_count(), kUnreachable);
  std::vector<bool> settled(layout.node_count(), false);
  std::vector<std::pair<double, NodeIndex>> heap;
  const auto relax = [&](NodeIndex n, double c) {
    if (!(c < cost[n])) return;
    cost[n] = c;
    heap.emplace_back(c, n);
    std::ranges::push_heap(heap, std::greater<>());
  };
  for (const NodeIndex t : targets) relax(t, 0.0);
  std::vector<SettledNode> order;
  while (!heap.empty()) {
    std::ranges::pop_heap(heap, std::greater<>());
    const auto [c, n] = heap.back();
    heap.pop_back();
    if (settled[n] || c > cost[n]) continue;
    settled[n] = true;
    order.push_back({n, c});
    for (NodeIndex tail = 0; tail < layout.node_count(); ++tail) {
      for (const Arc& arc : layout.arcs_from(tail)) {
        if (arc.to != n || settled[tail]) continue;
        const ArcSlot slot = arc_slot(layout, tail, arc.aisle);
        if (c + costs[slot] < kUnreachable) relax(tail, c + costs[slot]);
      }
    }
  }
  return order;
}

TEST(CostFieldCache, SettlesInTheOrderOfAHeapOfCostNodePairs) {
  std::mt19937 rng(11);
  std::size_t ties = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Layout layout = random_layout(rng, 7, 6);
    // Lengths give many equal costs (ties by node), the random costs few.
    const ArcCosts costs = trial % 2 == 0 ? ArcCosts::distance(layout) : random_costs(layout, rng);
    const std::vector<NodeIndex> targets = {static_cast<NodeIndex>(trial % layout.node_count()),
                                            static_cast<NodeIndex>((3 * trial + 5) % layout.node_count())};
    const std::vector<SettledNode> expected = lazy_heap_order(layout, targets, costs);
    ReverseCostSearch search(layout);
    search.start(targets, costs);
    std::vector<SettledNode> got;
    while (const std::optional<SettledNode> s = search.next()) got.push_back(*s);
    ASSERT_EQ(got.size(), expected.size()) << "trial " << trial;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].node, expected[i].node) << "trial " << trial << ", settled #" << i;
      EXPECT_EQ(got[i].cost, expected[i].cost) << "trial " << trial << ", settled #" << i;
      ties += i > 0 && got[i].cost == got[i - 1].cost;
    }
  }
  EXPECT_GT(ties, 0U) << "no equal costs: the order among ties went untested";
}

TEST(CostFieldCache, EvictsTheLeastRecentlyUsedFieldAndNeverHoldsMoreThanItsCap) {
  std::mt19937 rng(3);
  const Layout layout = random_layout(rng, 5, 4);
  const std::size_t field_bytes = layout.node_count() * sizeof(double);
  CostFieldCache cache(layout, ArcCosts::distance(layout), CostFieldCacheConfig{3 * field_bytes});
  ASSERT_EQ(cache.max_fields(), 3U);
  const NodeIndex a[] = {0}, b[] = {1}, c[] = {2}, d[] = {3};
  cache.field(a);
  cache.field(b);
  cache.field(c);
  cache.field(a);  // b is now the least recently used
  cache.field(d);
  EXPECT_EQ(cache.find(b), nullptr);
  EXPECT_NE(cache.find(a), nullptr);
  EXPECT_NE(cache.find(c), nullptr);
  EXPECT_NE(cache.find(d), nullptr);
  EXPECT_EQ(cache.fields_computed(), 4U);
  // A field evicted and asked for again is computed again, the same.
  RoutePlanner planner(layout);
  EXPECT_EQ(cache.field(b), planner.distances_to(1));
  EXPECT_EQ(cache.fields_computed(), 5U);
  std::uniform_int_distribution<NodeIndex> any(0, static_cast<NodeIndex>(layout.node_count() - 1));
  for (int k = 0; k < 200; ++k) {
    const NodeIndex t[] = {any(rng)};
    cache.field(t);
    EXPECT_LE(cache.field_count(), cache.max_fields());
    EXPECT_LE(cache.bytes(), 3 * field_bytes);
  }
  // A cap below one field still keeps the one in use.
  CostFieldCache tiny(layout, ArcCosts::distance(layout), CostFieldCacheConfig{1});
  EXPECT_EQ(tiny.max_fields(), 1U);
  EXPECT_EQ(tiny.field(a), planner.distances_to(0));
  EXPECT_EQ(tiny.field(b), planner.distances_to(1));
  EXPECT_EQ(tiny.field_count(), 1U);
}

// The rule fifo-nearest used before the search: a full distance table per
// pickup node, the shortest trip over the pickup's nodes, ties to the lower rank.
std::optional<std::size_t> nearest_by_full_tables(RoutePlanner& planner, const std::vector<NodeIndex>& pickups,
                                                  const std::vector<RankedNode>& candidates) {
  std::vector<std::vector<double>> tables;
  for (const NodeIndex p : pickups) tables.push_back(planner.distances_to(p));
  std::optional<std::size_t> nearest;
  double nearest_m = kUnreachable;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    double trip_m = kUnreachable;
    for (const auto& table : tables) trip_m = std::min(trip_m, table[candidates[i].node]);
    if (!(trip_m < kUnreachable)) continue;
    if (!nearest || trip_m < nearest_m || (trip_m == nearest_m && candidates[i].rank < candidates[*nearest].rank)) {
      nearest = i;
      nearest_m = trip_m;
    }
  }
  return nearest;
}

TEST(NearestBySearch, PicksTheAgvOfTheFullTableRuleOnRandomLayoutsWithTies) {
  std::mt19937 rng(42);
  std::size_t ties = 0, searched = 0, from_field = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Layout layout = random_layout(rng, 5 + trial % 4, 4 + trial % 3);
    RoutePlanner planner(layout);
    DistanceCache cache(layout);
    std::vector<NodeIndex> nodes(layout.node_count());
    for (NodeIndex n = 0; n < nodes.size(); ++n) nodes[n] = n;
    for (int round = 0; round < 15; ++round) {
      std::shuffle(nodes.begin(), nodes.end(), rng);
      // AGVs on distinct nodes, ranked in a shuffled order (not by position
      // in the list), and a pickup of one to three nodes.
      const std::size_t fleet = 1 + rng() % std::min<std::size_t>(8, nodes.size() - 3);
      std::vector<std::size_t> ranks(fleet);
      for (std::size_t i = 0; i < fleet; ++i) ranks[i] = i;
      std::shuffle(ranks.begin(), ranks.end(), rng);
      std::vector<RankedNode> agvs;
      for (std::size_t i = 0; i < fleet; ++i) agvs.push_back({nodes[i], ranks[i]});
      std::vector<NodeIndex> pickups(nodes.begin() + static_cast<std::ptrdiff_t>(fleet),
                                     nodes.begin() + static_cast<std::ptrdiff_t>(fleet + 1 + rng() % 3));
      if (round % 4 == 0) pickups.push_back(agvs.back().node);  // an AGV already at the pickup
      if (round % 5 == 1) cache.distance_m(0, pickups.front());  // a field kept: answered from it
      const auto expected = nearest_by_full_tables(planner, pickups, agvs);
      EXPECT_EQ(cache.nearest(pickups, agvs), expected) << "trial " << trial << " round " << round;
      // Count rounds where the nearest distance was shared.
      if (expected) {
        std::size_t at_best = 0;
        std::vector<std::vector<double>> tables;
        for (const NodeIndex p : pickups) tables.push_back(planner.distances_to(p));
        const auto trip = [&](NodeIndex n) {
          double d = kUnreachable;
          for (const auto& t : tables) d = std::min(d, t[n]);
          return d;
        };
        for (const RankedNode& a : agvs) at_best += trip(a.node) == trip(agvs[*expected].node) ? 1 : 0;
        ties += at_best > 1 ? 1 : 0;
      }
      ++searched;
      from_field += round % 5 == 1 && pickups.size() == 1 ? 1 : 0;
    }
  }
  EXPECT_GT(ties, 20U) << "the layouts should produce ties for the rule to break";
  EXPECT_GT(from_field, 0U);
  EXPECT_EQ(searched, 600U);
}

}  // namespace
}  // namespace agvsim
