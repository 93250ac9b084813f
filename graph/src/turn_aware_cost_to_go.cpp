#include "agvsim/graph/turn_aware_cost_to_go.hpp"

#include "agvsim/graph/geometry.hpp"

#include <boost/graph/dijkstra_shortest_paths.hpp>

#include <cmath>

namespace agvsim {

TurnAwareCostToGo::TurnAwareCostToGo(const Layout& layout, TurnPenalty penalty)
    : layout_(&layout),
      penalty_(penalty),
      arc_heading_rad_(2 * layout.aisle_count(), 0.0),
      arc_head_(2 * layout.aisle_count(), kNoNode),
      reversed_(2 * layout.aisle_count()) {
  std::vector<std::vector<ArcSlot>> into(layout.node_count()), out_of(layout.node_count());
  const auto add = [&](ArcSlot slot, NodeIndex tail, NodeIndex head) {
    arc_head_[slot] = head;
    arc_heading_rad_[slot] = heading_rad(layout.node(tail).position, layout.node(head).position);
    into[head].push_back(slot);
    out_of[tail].push_back(slot);
  };
  for (AisleIndex a = 0; a < layout.aisle_count(); ++a) {
    const Aisle& aisle = layout.aisle(a);
    add(2 * a, aisle.from, aisle.to);
    if (aisle.direction == AisleDirection::both) add(2 * a + 1, aisle.to, aisle.from);
  }
  for (NodeIndex v = 0; v < layout.node_count(); ++v) {
    for (const ArcSlot f : out_of[v]) {
      const double length_m = layout.aisle(f / 2).length_m;
      for (const ArcSlot e : into[v]) {
        const double turn = std::abs(turn_angle_rad(arc_heading_rad_[e], arc_heading_rad_[f]));
        boost::add_edge(f, e, length_m + penalty_(turn), reversed_);
      }
    }
  }
}

const std::vector<double>& TurnAwareCostToGo::arc_costs_to(NodeIndex goal) {
  if (const auto it = to_goal_.find(goal); it != to_goal_.end()) return it->second;
  std::vector<std::size_t> sources;
  for (ArcSlot slot = 0; slot < arc_head_.size(); ++slot) {
    if (arc_head_[slot] == goal) sources.push_back(slot);
  }
  std::vector<double> cost(boost::num_vertices(reversed_), kUnreachable);
  if (!sources.empty()) {
    boost::dijkstra_shortest_paths(
        reversed_, sources.begin(), sources.end(), boost::dummy_property_map(),
        boost::make_iterator_property_map(cost.begin(), boost::get(boost::vertex_index, reversed_)),
        boost::get(boost::edge_weight, reversed_), boost::get(boost::vertex_index, reversed_),
        std::less<>(), std::plus<>(), kUnreachable, 0.0, boost::default_dijkstra_visitor());
  }
  return to_goal_.emplace(goal, std::move(cost)).first->second;
}

double TurnAwareCostToGo::cost_via(NodeIndex at, double heading, const Arc& first, NodeIndex goal) {
  const ArcSlot slot = arc_slot(*layout_, at, first.aisle);
  const double rest = arc_costs_to(goal)[slot];
  if (!std::isfinite(rest)) return kUnreachable;
  const double turn = std::abs(turn_angle_rad(heading, arc_heading_rad_[slot]));
  return penalty_(turn) + first.length_m + rest;
}

double TurnAwareCostToGo::cost_from(NodeIndex at, double heading, NodeIndex goal) {
  if (at == goal) return 0.0;
  double best = kUnreachable;
  for (const Arc& arc : layout_->arcs_from(at)) best = std::min(best, cost_via(at, heading, arc, goal));
  return best;
}

}  // namespace agvsim
