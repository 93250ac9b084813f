// Turn-aware A* over arcs; see heading_search.hpp for the model and reference.
//
// Hand-written rather than Boost's astar_search: Boost would need the line graph
// built explicitly (one vertex per arc, one edge per pair of consecutive arcs,
// weights depending on both arcs), which costs more to build per layout and per
// cost function than this search costs to run.
#include "agvsim/graph/heading_search.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>

namespace agvsim {
namespace {
constexpr ArcSlot kNoSlot = std::numeric_limits<ArcSlot>::max();
}

TurnAwarePlanner::TurnAwarePlanner(const Layout& layout)
    : layout_(&layout),
      distance_costs_(ArcCosts::distance(layout)),
      arcs_(2 * layout.aisle_count()),
      out_begin_(layout.node_count() + 1, 0),
      cost_(2 * layout.aisle_count(), kUnreachable),
      pred_(2 * layout.aisle_count(), kNoSlot),
      slot_stamp_(2 * layout.aisle_count(), 0),
      node_block_stamp_(layout.node_count(), 0),
      aisle_block_stamp_(layout.aisle_count(), 0) {
  const auto add = [&](ArcSlot slot, NodeIndex tail, NodeIndex head) {
    arcs_[slot] = {tail, head,
                   heading_rad(layout.node(tail).position, layout.node(head).position)};
    ++out_begin_[tail + 1];
  };
  for (AisleIndex a = 0; a < layout.aisle_count(); ++a) {
    const Aisle& aisle = layout.aisle(a);
    add(2 * a, aisle.from, aisle.to);
    if (aisle.direction == AisleDirection::both) add(2 * a + 1, aisle.to, aisle.from);
  }
  for (std::size_t n = 0; n < layout.node_count(); ++n) out_begin_[n + 1] += out_begin_[n];
  out_slots_.resize(out_begin_.back());
  std::vector<std::size_t> fill = out_begin_;
  for (ArcSlot slot = 0; slot < arcs_.size(); ++slot) {
    if (arcs_[slot].tail != kNoNode) out_slots_[fill[arcs_[slot].tail]++] = slot;
  }
}

void TurnAwarePlanner::begin_query(const RouteBlocks& blocks) {
  if (++stamp_ == 0) {  // wrapped: old marks would read as current
    std::ranges::fill(slot_stamp_, 0U);
    std::ranges::fill(node_block_stamp_, 0U);
    std::ranges::fill(aisle_block_stamp_, 0U);
    stamp_ = 1;
  }
  for (const NodeIndex n : blocks.nodes) node_block_stamp_.at(n) = stamp_;
  for (const AisleIndex a : blocks.aisles) aisle_block_stamp_.at(a) = stamp_;
  queue_.clear();
  expansions_ = 0;
}

bool TurnAwarePlanner::usable(ArcSlot slot, const ArcCosts& costs) const {
  return node_block_stamp_[arcs_[slot].head] != stamp_ &&
         aisle_block_stamp_[slot / 2] != stamp_ && std::isfinite(costs[slot]);
}

void TurnAwarePlanner::push(ArcSlot slot, double cost, ArcSlot pred, double heuristic) {
  if (cost >= cost_so_far(slot)) return;
  cost_[slot] = cost;
  pred_[slot] = pred;
  slot_stamp_[slot] = stamp_;
  queue_.push_back({cost + heuristic, cost, slot});
  std::ranges::push_heap(queue_, std::greater<>());
}

Route TurnAwarePlanner::shortest_route_with_turns(NodeIndex from,
                                                  std::optional<double> start_heading_rad,
                                                  NodeIndex to, const TurnPenalty& penalty,
                                                  const RouteBlocks& blocks) {
  return shortest_route_with_turns(from, start_heading_rad, to, penalty, distance_costs_, blocks);
}

Route TurnAwarePlanner::shortest_route_with_turns(NodeIndex from,
                                                  std::optional<double> start_heading_rad,
                                                  NodeIndex to, const TurnPenalty& penalty,
                                                  const ArcCosts& costs,
                                                  const RouteBlocks& blocks) {
  assert(costs.slot_count() == arcs_.size());
  assert(from < layout_->node_count() && to < layout_->node_count());
  begin_query(blocks);
  if (from == to) return Route{{from}, {}, 0.0, 0.0};

  const Point goal = layout_->node(to).position;
  const double scale = costs.heuristic_scale();
  const auto heuristic = [&](NodeIndex n) {
    return scale * straight_line_m(layout_->node(n).position, goal);
  };
  for (std::size_t i = out_begin_[from]; i < out_begin_[from + 1]; ++i) {
    const ArcSlot first = out_slots_[i];
    if (!usable(first, costs)) continue;
    const double turn =
        start_heading_rad
            ? penalty(std::abs(turn_angle_rad(*start_heading_rad, arcs_[first].heading_rad)))
            : 0.0;
    push(first, costs[first] + turn, kNoSlot, heuristic(arcs_[first].head));
  }
  while (!queue_.empty()) {
    std::ranges::pop_heap(queue_, std::greater<>());
    const QueueEntry top = queue_.back();
    queue_.pop_back();
    const ArcInfo& arc = arcs_[top.slot];
    const double g = cost_[top.slot];
    // Lazy deletion: a cheaper entry for this arc was pushed after this one.
    if (top.cost > g) continue;
    ++expansions_;
    if (arc.head == to) return trace_back(top.slot);
    for (std::size_t i = out_begin_[arc.head]; i < out_begin_[arc.head + 1]; ++i) {
      const ArcSlot next = out_slots_[i];
      if (!usable(next, costs)) continue;
      const double turn =
          penalty(std::abs(turn_angle_rad(arc.heading_rad, arcs_[next].heading_rad)));
      push(next, g + costs[next] + turn, top.slot, heuristic(arcs_[next].head));
    }
  }
  return {};
}

Route TurnAwarePlanner::trace_back(ArcSlot last) const {
  Route route;
  route.cost = cost_[last];
  route.length_m = 0.0;
  ArcSlot first = last;
  for (ArcSlot s = last; s != kNoSlot; s = pred_[s]) {
    route.nodes.push_back(arcs_[s].head);
    route.aisles.push_back(s / 2);
    first = s;
  }
  route.nodes.push_back(arcs_[first].tail);
  std::ranges::reverse(route.nodes);
  std::ranges::reverse(route.aisles);
  for (const AisleIndex a : route.aisles) route.length_m += layout_->aisle(a).length_m;
  return route;
}

}  // namespace agvsim
