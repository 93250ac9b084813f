// `shortest`'s route search: TurnAwarePlanner's search
// (graph/heading_search.cpp: A* on the line graph, distance costs, the
// Euclidean heuristic, the same binary heap fed in the same order, so every
// tie breaks the same way and the routes are node for node the same) with
// one thing done once instead of per relaxation: the turn penalty of every
// pair of consecutive arcs, which `shortest` asks with one fixed
// TurnPenalty, is tabulated when the policy is built. Worked out per
// relaxation, std::remainder in turn_angle_rad alone took 17 % of a paper
// shift's CPU time under `shortest` (perf). shortest_route_search_test pins
// the routes against TurnAwarePlanner's.
#pragma once

#include "agvsim/graph/heading_search.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace agvsim {

class ShortestRouteSearch {
 public:
  // Keeps a reference: the layout must outlive this and stay unchanged.
  ShortestRouteSearch(const Layout& layout, const TurnPenalty& penalty);

  // The nodes of TurnAwarePlanner::shortest_route_with_turns(from,
  // start_heading_rad, to, penalty, RouteBlocks{blocked_nodes}) on distance
  // costs: from ... to, {from} when from == to, empty when there is no route.
  std::vector<NodeIndex> route(NodeIndex from, double start_heading_rad, NodeIndex to,
                               std::span<const NodeIndex> blocked_nodes = {});

 private:
  struct ArcInfo {
    NodeIndex tail = kNoNode;
    NodeIndex head = kNoNode;
    double heading_rad = 0.0;
  };
  // As TurnAwarePlanner's: compared on the estimate alone, so equal
  // estimates leave the order to the heap's own moves.
  struct QueueEntry {
    double estimate;  // f = g + h
    double cost;      // g when pushed
    ArcSlot slot;
    friend bool operator>(const QueueEntry& a, const QueueEntry& b) { return a.estimate > b.estimate; }
  };
  bool usable(ArcSlot slot) const {
    return node_block_stamp_[arcs_[slot].head] != stamp_ && finite_cost_[slot];
  }
  double cost_so_far(ArcSlot slot) const {
    return slot_stamp_[slot] == stamp_ ? cost_[slot] : kUnreachable;
  }
  void push(ArcSlot slot, double cost, ArcSlot pred, double heuristic);
  std::vector<NodeIndex> trace_back(ArcSlot last) const;

  TurnPenalty penalty_;
  ArcCosts costs_;                     // distance
  std::vector<Point> positions_;       // by node, for the heuristic
  std::vector<ArcInfo> arcs_;          // by slot; tail == kNoNode for a missing reverse slot
  std::vector<std::uint8_t> finite_cost_;  // by slot: std::isfinite(costs_[slot])
  std::vector<std::size_t> out_begin_;     // CSR: out_slots_[out_begin_[n] .. out_begin_[n + 1])
  std::vector<ArcSlot> out_slots_;
  // The penalty of driving on from slot s into out_slots_[out_begin_[head] + i]
  // is turn_after_[turn_begin_[s] + i].
  std::vector<std::size_t> turn_begin_;
  std::vector<double> turn_after_;
  // Per-slot search state, valid only where slot_stamp_ == stamp_.
  std::vector<double> cost_;
  std::vector<ArcSlot> pred_;
  std::vector<std::uint32_t> slot_stamp_;
  std::vector<std::uint32_t> node_block_stamp_;
  std::vector<QueueEntry> queue_;  // binary min-heap, capacity reused between searches
  std::uint32_t stamp_ = 0;
};

}  // namespace agvsim
