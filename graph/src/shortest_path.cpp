// A* and reverse Dijkstra on Boost.Graph, run on the layout's arc table
// (boost_layout_view.hpp); see shortest_path.hpp for the references.
#include "agvsim/graph/shortest_path.hpp"

#include "agvsim/graph/geometry.hpp"
#include "boost_layout_view.hpp"

#include <boost/graph/astar_search.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/graph/filtered_graph.hpp>
#include <boost/graph/reverse_graph.hpp>
#include <boost/property_map/function_property_map.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace agvsim {
namespace {

using Edge = LayoutArcRef;

ArcSlot slot_of(const Layout& layout, const Edge& e) { return arc_slot(layout, e.tail, e.aisle); }

// Arcs a query may use: finite cost, aisle not blocked, head node not blocked.
// Filtering (rather than an infinite weight) keeps Boost's A* from queueing
// unreachable vertices at infinite cost and sweeping them after the real front.
struct ArcAllowed {
  const Layout* layout = nullptr;
  const ArcCosts* costs = nullptr;
  const std::uint32_t* node_stamp = nullptr;
  const std::uint32_t* aisle_stamp = nullptr;
  std::uint32_t stamp = 0;

  bool operator()(const Edge& e) const {
    return node_stamp[e.head] != stamp && aisle_stamp[e.aisle] != stamp &&
           std::isfinite((*costs)[slot_of(*layout, e)]);
  }
};

struct EuclideanToNearestTarget {
  const Layout* layout = nullptr;
  const std::vector<Point>* targets = nullptr;
  double scale = 0.0;

  double operator()(std::size_t v) const {
    if (scale == 0.0) return 0.0;
    const Point p = layout->node(static_cast<NodeIndex>(v)).position;
    double nearest_m = kUnreachable;
    for (const Point t : *targets) nearest_m = std::min(nearest_m, straight_line_m(p, t));
    return scale * nearest_m;
  }
};

// Boost's A* has no stopping condition: the documented way to end the search
// at the goal is to throw from the visitor.
struct TargetReached {
  NodeIndex node;
};

struct SearchRecorder : boost::default_astar_visitor {
  const Layout* layout = nullptr;
  const std::uint32_t* target_stamp = nullptr;
  std::uint32_t stamp = 0;
  std::vector<NodeIndex>* touched = nullptr;
  std::vector<NodeIndex>* pred_node = nullptr;
  std::vector<ArcSlot>* pred_slot = nullptr;
  std::size_t* expansions = nullptr;

  template <class Graph>
  void discover_vertex(std::size_t v, const Graph&) const {
    touched->push_back(static_cast<NodeIndex>(v));
  }
  template <class Graph>
  void examine_vertex(std::size_t v, const Graph&) const {
    ++*expansions;
    if (target_stamp[v] == stamp) throw TargetReached{static_cast<NodeIndex>(v)};
  }
  template <class Graph>
  void edge_relaxed(const Edge& e, const Graph& g) const {
    const auto head = target(e, g);
    (*pred_node)[head] = static_cast<NodeIndex>(source(e, g));
    (*pred_slot)[head] = slot_of(*layout, e);
  }
};

}  // namespace

ArcSlot arc_slot(const Layout& layout, NodeIndex from, AisleIndex aisle) {
  return 2 * aisle + (layout.aisle(aisle).from == from ? 0U : 1U);
}

ArcCosts::ArcCosts(const Layout& layout, const ArcCostFn& cost)
    : cost_(2 * layout.aisle_count(), kUnreachable) {
  double scale = kUnreachable;
  const auto account = [&](ArcSlot slot, NodeIndex from, const Arc& arc) {
    const double c = cost(from, arc);
    if (!(c >= 0.0)) throw std::invalid_argument("arc cost must be >= 0 (infinity forbids)");
    cost_[slot] = c;
    const double straight_m = distance_m(layout.node(from).position, layout.node(arc.to).position);
    if (straight_m > 0.0 && std::isfinite(c)) scale = std::min(scale, c / straight_m);
  };
  for (AisleIndex a = 0; a < layout.aisle_count(); ++a) {
    const Aisle& aisle = layout.aisle(a);
    const double heading = heading_rad(layout.node(aisle.from).position, layout.node(aisle.to).position);
    account(2 * a, aisle.from, Arc{aisle.to, a, aisle.length_m, aisle.max_speed_mps, heading});
    if (aisle.direction == AisleDirection::both) {
      const double back = heading_rad(layout.node(aisle.to).position, layout.node(aisle.from).position);
      account(2 * a + 1, aisle.to, Arc{aisle.from, a, aisle.length_m, aisle.max_speed_mps, back});
    }
  }
  heuristic_scale_ = std::isfinite(scale) ? scale : 0.0;
}

ArcCosts ArcCosts::distance(const Layout& layout) {
  return ArcCosts(layout, [](NodeIndex, const Arc& arc) { return arc.length_m; });
}

ArcCosts ArcCosts::from_function(const Layout& layout, const ArcCostFn& cost) {
  return ArcCosts(layout, cost);
}

ArcCosts travel_energy_costs(const Layout& layout, double power_w, double cruise_speed_mps) {
  if (!(cruise_speed_mps > 0.0)) throw std::invalid_argument("cruise speed must be > 0");
  return ArcCosts::from_function(layout, [=](NodeIndex, const Arc& arc) {
    const double speed_mps = std::min(cruise_speed_mps, arc.max_speed_mps);
    return power_w * arc.length_m / speed_mps;
  });
}

RoutePlanner::RoutePlanner(const Layout& layout)
    : layout_(&layout),
      distance_costs_(ArcCosts::distance(layout)),
      distance_(layout.node_count(), kUnreachable),
      estimate_(layout.node_count(), kUnreachable),
      color_(layout.node_count(), boost::white_color),
      pred_node_(layout.node_count(), kNoNode),
      pred_slot_(layout.node_count(), 0),
      node_block_stamp_(layout.node_count(), 0),
      aisle_block_stamp_(layout.aisle_count(), 0),
      target_stamp_(layout.node_count(), 0) {}

void RoutePlanner::begin_query(std::span<const NodeIndex> targets, const RouteBlocks& blocks) {
  if (++stamp_ == 0) {  // wrapped: old marks would read as current
    std::ranges::fill(node_block_stamp_, 0U);
    std::ranges::fill(aisle_block_stamp_, 0U);
    std::ranges::fill(target_stamp_, 0U);
    stamp_ = 1;
  }
  for (const NodeIndex n : blocks.nodes) node_block_stamp_.at(n) = stamp_;
  for (const AisleIndex a : blocks.aisles) aisle_block_stamp_.at(a) = stamp_;
  target_points_.clear();
  for (const NodeIndex t : targets) {
    target_stamp_.at(t) = stamp_;
    target_points_.push_back(layout_->node(t).position);
  }
  expansions_ = 0;
}

void RoutePlanner::reset_touched() {
  for (const NodeIndex v : touched_) {
    distance_[v] = kUnreachable;
    estimate_[v] = kUnreachable;
    color_[v] = boost::white_color;
  }
  touched_.clear();
}

Route RoutePlanner::search(NodeIndex from, std::span<const NodeIndex> targets,
                           const ArcCosts& costs, const RouteBlocks& blocks) {
  assert(costs.slot_count() == 2 * layout_->aisle_count());
  begin_query(targets, blocks);
  if (target_stamp_.at(from) == stamp_) return Route{{from}, {}, 0.0, 0.0};
  if (targets.empty()) return {};

  const BoostLayoutView g{layout_};
  const ArcAllowed allowed{layout_, &costs, node_block_stamp_.data(), aisle_block_stamp_.data(),
                           stamp_};
  const boost::filtered_graph<BoostLayoutView, ArcAllowed> usable(g, allowed);
  const EuclideanToNearestTarget heuristic{layout_, &target_points_, costs.heuristic_scale()};
  SearchRecorder recorder;
  recorder.layout = layout_;
  recorder.target_stamp = target_stamp_.data();
  recorder.stamp = stamp_;
  recorder.touched = &touched_;
  recorder.pred_node = &pred_node_;
  recorder.pred_slot = &pred_slot_;
  recorder.expansions = &expansions_;
  const auto index = get(boost::vertex_index, g);
  const auto weight = boost::make_function_property_map<Edge, double>(
      [&](const Edge& e) { return costs[slot_of(*layout_, e)]; });

  // astar_search_no_init leaves the start's maps to the caller.
  distance_[from] = 0.0;
  estimate_[from] = heuristic(from);
  NodeIndex reached = kNoNode;
  try {
    boost::astar_search_no_init(
        usable, from, heuristic, recorder, boost::dummy_property_map(),
        boost::make_iterator_property_map(estimate_.begin(), index),
        boost::make_iterator_property_map(distance_.begin(), index), weight,
        boost::make_iterator_property_map(color_.begin(), index), index, std::less<double>(),
        boost::closed_plus<double>(kUnreachable), kUnreachable, 0.0);
  } catch (const TargetReached& hit) {
    reached = hit.node;
  }
  Route route = reached == kNoNode ? Route{} : trace_back(from, reached, costs);
  reset_touched();
  return route;
}

Route RoutePlanner::trace_back(NodeIndex from, NodeIndex to, const ArcCosts& costs) const {
  Route route;
  std::vector<ArcSlot> slots;
  for (NodeIndex v = to; v != from; v = pred_node_[v]) {
    route.nodes.push_back(v);
    slots.push_back(pred_slot_[v]);
  }
  route.nodes.push_back(from);
  std::ranges::reverse(route.nodes);
  std::ranges::reverse(slots);
  route.length_m = 0.0;
  route.cost = 0.0;
  for (const ArcSlot slot : slots) {
    const AisleIndex aisle = slot / 2;
    route.aisles.push_back(aisle);
    route.length_m += layout_->aisle(aisle).length_m;
    route.cost += costs[slot];
  }
  return route;
}

Route RoutePlanner::shortest_route(NodeIndex from, NodeIndex to, const RouteBlocks& blocks) {
  return search(from, std::span<const NodeIndex>(&to, 1), distance_costs_, blocks);
}

Route RoutePlanner::shortest_route(NodeIndex from, NodeIndex to, const ArcCosts& costs,
                                   const RouteBlocks& blocks) {
  return search(from, std::span<const NodeIndex>(&to, 1), costs, blocks);
}

Route RoutePlanner::shortest_route_to_any(NodeIndex from, std::span<const NodeIndex> targets,
                                          const RouteBlocks& blocks) {
  return search(from, targets, distance_costs_, blocks);
}

Route RoutePlanner::shortest_route_to_any(NodeIndex from, std::span<const NodeIndex> targets,
                                          const ArcCosts& costs, const RouteBlocks& blocks) {
  return search(from, targets, costs, blocks);
}

std::vector<double> RoutePlanner::distances_to(NodeIndex target, const RouteBlocks& blocks) {
  return costs_to(target, distance_costs_, blocks);
}

std::vector<double> RoutePlanner::costs_to(NodeIndex target, const ArcCosts& costs,
                                           const RouteBlocks& blocks) {
  begin_query({}, blocks);
  std::vector<double> result(layout_->node_count(), kUnreachable);
  const BoostLayoutView g{layout_};
  const ArcAllowed allowed{layout_, &costs, node_block_stamp_.data(), aisle_block_stamp_.data(),
                           stamp_};
  const boost::filtered_graph<BoostLayoutView, ArcAllowed> usable(g, allowed);
  const auto reversed = boost::make_reverse_graph(usable);
  using ReverseEdge = boost::graph_traits<decltype(reversed)>::edge_descriptor;
  // A reversed edge keeps its original descriptor, so the cost is the one of
  // driving the original arc towards the target.
  const auto weight = boost::make_function_property_map<ReverseEdge, double>(
      [&](const ReverseEdge& e) { return costs[slot_of(*layout_, e.underlying_descx)]; });
  boost::dijkstra_shortest_paths(
      reversed, target,
      boost::weight_map(weight)
          .distance_map(
              boost::make_iterator_property_map(result.begin(), get(boost::vertex_index, g)))
          .distance_inf(kUnreachable));
  return result;
}

}  // namespace agvsim
