// `shortest`'s own route search must find TurnAwarePlanner's routes node for
// node (it is the same search with the turn penalties tabulated), and the
// policy's route cache must not change a run.
#include "agvsim/policies/shortest_route_search.hpp"

#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/geometry.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/graph/heading_search.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

// Headings an AGV stands at `node` with: every arrival heading, the
// reverse of each departure, and one off every aisle's direction.
std::vector<double> headings_at(const Layout& layout, NodeIndex node) {
  std::vector<double> headings{0.3};
  for (const Arc& arc : layout.arcs_into(node)) headings.push_back(arc.heading_rad);  // arc.to: the tail
  for (const Arc& arc : layout.arcs_from(node)) {
    headings.push_back(heading_rad(layout.node(arc.to).position, layout.node(node).position));
  }
  return headings;
}

void expect_same_routes(const Layout& layout, const TurnPenalty& penalty, std::size_t from_step,
                        std::size_t to_step, std::span<const NodeIndex> blocked) {
  TurnAwarePlanner planner(layout);
  ShortestRouteSearch search(layout, penalty);
  RouteBlocks blocks;
  blocks.nodes = blocked;
  std::size_t compared = 0;
  std::size_t found = 0;
  for (NodeIndex from = 0; from < layout.node_count(); from += static_cast<NodeIndex>(from_step)) {
    for (const double heading : headings_at(layout, from)) {
      for (NodeIndex to = 1; to < layout.node_count(); to += static_cast<NodeIndex>(to_step)) {
        const Route expected = planner.shortest_route_with_turns(from, heading, to, penalty, blocks);
        ASSERT_EQ(search.route(from, heading, to, blocked), expected.nodes)
            << layout.node(from).id << " -> " << layout.node(to).id << " heading " << heading;
        ++compared;
        found += expected.found() ? 1 : 0;
      }
    }
  }
  EXPECT_GT(compared, 1000U);
  EXPECT_GT(found, compared / 2);  // mostly real routes, not only "none"
}

TEST(ShortestRouteSearch, FindsTurnAwarePlannersRoutesOnThePaperWarehouse) {
  const Layout layout = load_layout(kPaper);
  TurnPenalty per_rad;
  per_rad.per_rad = 1.0;  // shortest's default
  expect_same_routes(layout, per_rad, 7, 3, {});
  TurnPenalty per_turn;
  per_turn.per_turn = 2.5;
  per_turn.per_rad = 0.4;
  expect_same_routes(layout, per_turn, 11, 5, {});
}

TEST(ShortestRouteSearch, FindsTurnAwarePlannersRoutesAroundBlockedNodes) {
  const Layout layout = load_layout(kPaper);
  TurnPenalty penalty;
  penalty.per_rad = 1.0;
  const std::vector<NodeIndex> blocked{40, 41, 120, 300, 301, 302};
  expect_same_routes(layout, penalty, 13, 4, blocked);
}

TEST(ShortestRouteSearch, FindsTurnAwarePlannersRoutesOnAGeneratedWarehouse) {
  const Layout layout = make_grid_warehouse(grid_warehouse_for_fleet(30));
  TurnPenalty penalty;
  penalty.per_rad = 1.0;
  expect_same_routes(layout, penalty, 23, 17, {});
}

TEST(ShortestRouteSearch, FromTheGoalItselfTheRouteIsThatNode) {
  const Layout layout = load_layout(kPaper);
  ShortestRouteSearch search(layout, TurnPenalty{});
  EXPECT_EQ(search.route(5, 0.0, 5), std::vector<NodeIndex>{5});
}

// A second run of the same policy takes every unblocked route from the
// cache the first run filled: it must be the first run again, bit for bit.
TEST(ShortestPolicyRouteCache, ARunFromCachedRoutesIsTheSameRun) {
  const Layout layout = load_layout(kPaper);
  std::vector<Task> orders = load_tasks(kPaper + "/orders.csv", layout);
  orders.resize(200);
  SimulationConfig config;
  config.agv_count = 30;
  config.shift_s = 2 * 3600.0;
  config.seed = 1;
  config.tight_lower_bound = false;
  ShortestPolicy policy(layout);
  const auto run = [&] {
    Simulation sim(layout, orders, config, policy, nullptr, make_dispatcher("fifo-nearest"));
    return sim.run();
  };
  const RunResult first = run();
  const RunResult second = run();
  ASSERT_GT(first.tasks_completed, 100U);
  EXPECT_EQ(second.tasks_completed, first.tasks_completed);
  EXPECT_EQ(second.events, first.events);
  EXPECT_EQ(second.total_energy_j, first.total_energy_j);
  EXPECT_EQ(second.makespan_s, first.makespan_s);
  EXPECT_EQ(second.conflicts.size(), first.conflicts.size());
  ASSERT_EQ(second.agvs.size(), first.agvs.size());
  for (std::size_t i = 0; i < first.agvs.size(); ++i) {
    EXPECT_EQ(second.agvs[i].distance_m, first.agvs[i].distance_m) << "AGV " << i;
    EXPECT_EQ(second.agvs[i].decisions, first.agvs[i].decisions) << "AGV " << i;
  }
}

}  // namespace
}  // namespace agvsim
