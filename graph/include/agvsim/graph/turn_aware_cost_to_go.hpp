// Turn-aware cost to go: for every directed arc e, the cost of the cheapest
// way to a goal for an AGV that has just driven e (so it stands at e's head
// with e's heading), under the same model as TurnAwarePlanner
// (heading_search.hpp): length plus a TurnPenalty per change of heading.
//
// One reverse Dijkstra (Dijkstra 1959, Boost's multi-source
// dijkstra_shortest_paths) per goal on the reversed line graph of the layout,
// built once: a vertex per arc slot, an edge f -> e whenever e ends where f
// starts, weighted length(f) + penalty(turn from e into f). The goal's
// in-arcs are the sources. From a node with any heading, the first arc's cost
// is then one lookup: penalty(turn into f) + length(f) + cost_to_go(f), which
// is what the learners' route-level actions rank (route_options.hpp) and
// equals TurnAwarePlanner's route cost.
#pragma once

#include "agvsim/graph/heading_search.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <boost/graph/adjacency_list.hpp>

#include <unordered_map>
#include <vector>

namespace agvsim {

class TurnAwareCostToGo {
 public:
  // Keeps a reference: the layout must outlive this and stay unchanged.
  TurnAwareCostToGo(const Layout& layout, TurnPenalty penalty);

  // Cost to go from the head of every arc slot (kUnreachable where the goal
  // cannot be reached or the slot is not an arc); computed once per goal.
  const std::vector<double>& arc_costs_to(NodeIndex goal);
  // Cost of reaching `goal` from `at`, facing heading_rad, by first driving
  // `first` (an arc out of `at`). kUnreachable when the goal is not reachable that way.
  double cost_via(NodeIndex at, double heading_rad, const Arc& first, NodeIndex goal);
  // The cheapest such cost over the arcs out of `at` (0 at the goal itself).
  double cost_from(NodeIndex at, double heading_rad, NodeIndex goal);

  const TurnPenalty& penalty() const { return penalty_; }
  std::size_t cached_goals() const { return to_goal_.size(); }

 private:
  using LineGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS,
                                          boost::no_property,
                                          boost::property<boost::edge_weight_t, double>>;
  const Layout* layout_;  // not owned
  TurnPenalty penalty_;
  std::vector<double> arc_heading_rad_;  // by slot
  std::vector<NodeIndex> arc_head_;      // by slot, kNoNode for a missing reverse slot
  LineGraph reversed_;
  std::unordered_map<NodeIndex, std::vector<double>> to_goal_;
};

}  // namespace agvsim
