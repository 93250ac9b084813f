// `shortest`'s route search; see shortest_route_search.hpp for why it is
// TurnAwarePlanner's search step for step, with its turn penalties tabulated.
#include "agvsim/policies/shortest_route_search.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <limits>

namespace agvsim {
namespace {
constexpr ArcSlot kNoSlot = std::numeric_limits<ArcSlot>::max();
}

ShortestRouteSearch::ShortestRouteSearch(const Layout& layout, const TurnPenalty& penalty)
    : penalty_(penalty),
      costs_(ArcCosts::distance(layout)),
      arcs_(2 * layout.aisle_count()),
      finite_cost_(2 * layout.aisle_count(), 0),
      out_begin_(layout.node_count() + 1, 0),
      cost_(2 * layout.aisle_count(), kUnreachable),
      pred_(2 * layout.aisle_count(), kNoSlot),
      slot_stamp_(2 * layout.aisle_count(), 0),
      node_block_stamp_(layout.node_count(), 0) {
  positions_.reserve(layout.node_count());
  for (const Node& node : layout.nodes()) positions_.push_back(node.position);
  // Slots, headings and the out-arc order exactly as TurnAwarePlanner builds them.
  const auto add = [&](ArcSlot slot, NodeIndex tail, NodeIndex head) {
    arcs_[slot] = {tail, head, heading_rad(layout.node(tail).position, layout.node(head).position)};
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
    finite_cost_[slot] = std::isfinite(costs_[slot]) ? 1 : 0;
    if (arcs_[slot].tail != kNoNode) out_slots_[fill[arcs_[slot].tail]++] = slot;
  }
  // The same expression the search would evaluate per relaxation, once per pair.
  turn_begin_.assign(arcs_.size() + 1, 0);
  for (ArcSlot slot = 0; slot < arcs_.size(); ++slot) {
    const NodeIndex head = arcs_[slot].head;
    turn_begin_[slot + 1] = turn_begin_[slot];
    if (arcs_[slot].tail == kNoNode) continue;
    for (std::size_t i = out_begin_[head]; i < out_begin_[head + 1]; ++i) {
      turn_after_.push_back(
          penalty_(std::abs(turn_angle_rad(arcs_[slot].heading_rad, arcs_[out_slots_[i]].heading_rad))));
      ++turn_begin_[slot + 1];
    }
  }
}

void ShortestRouteSearch::push(ArcSlot slot, double cost, ArcSlot pred, double heuristic) {
  if (cost >= cost_so_far(slot)) return;
  cost_[slot] = cost;
  pred_[slot] = pred;
  slot_stamp_[slot] = stamp_;
  queue_.push_back({cost + heuristic, cost, slot});
  std::ranges::push_heap(queue_, std::greater<>());
}

std::vector<NodeIndex> ShortestRouteSearch::route(NodeIndex from, double start_heading_rad, NodeIndex to,
                                                  std::span<const NodeIndex> blocked_nodes) {
  assert(from < positions_.size() && to < positions_.size());
  if (++stamp_ == 0) {  // wrapped: old marks would read as current
    std::ranges::fill(slot_stamp_, 0U);
    std::ranges::fill(node_block_stamp_, 0U);
    stamp_ = 1;
  }
  for (const NodeIndex n : blocked_nodes) node_block_stamp_.at(n) = stamp_;
  queue_.clear();
  if (from == to) return {from};

  const Point goal = positions_[to];
  const double scale = costs_.heuristic_scale();
  const auto heuristic = [&](NodeIndex n) { return scale * straight_line_m(positions_[n], goal); };
  for (std::size_t i = out_begin_[from]; i < out_begin_[from + 1]; ++i) {
    const ArcSlot first = out_slots_[i];
    if (!usable(first)) continue;
    const double turn = penalty_(std::abs(turn_angle_rad(start_heading_rad, arcs_[first].heading_rad)));
    push(first, costs_[first] + turn, kNoSlot, heuristic(arcs_[first].head));
  }
  while (!queue_.empty()) {
    std::ranges::pop_heap(queue_, std::greater<>());
    const QueueEntry top = queue_.back();
    queue_.pop_back();
    const ArcInfo& arc = arcs_[top.slot];
    const double g = cost_[top.slot];
    // Lazy deletion: a cheaper entry for this arc was pushed after this one.
    if (top.cost > g) continue;
    if (arc.head == to) return trace_back(top.slot);
    const double* turn = turn_after_.data() + turn_begin_[top.slot];
    for (std::size_t i = out_begin_[arc.head]; i < out_begin_[arc.head + 1]; ++i, ++turn) {
      const ArcSlot next = out_slots_[i];
      if (!usable(next)) continue;
      push(next, g + costs_[next] + *turn, top.slot, heuristic(arcs_[next].head));
    }
  }
  return {};
}

std::vector<NodeIndex> ShortestRouteSearch::trace_back(ArcSlot last) const {
  std::vector<NodeIndex> nodes;
  ArcSlot first = last;
  for (ArcSlot s = last; s != kNoSlot; s = pred_[s]) {
    nodes.push_back(arcs_[s].head);
    first = s;
  }
  nodes.push_back(arcs_[first].tail);
  std::ranges::reverse(nodes);
  return nodes;
}

}  // namespace agvsim
