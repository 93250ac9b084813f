// Turn-aware shortest route: A* (Hart, Nilsson & Raphael 1968) on the line graph
// of the layout, where a state is the arc just driven (so it carries the AGV's
// arrival heading) and continuing from arc e1 into arc e2 costs
// cost(e2) + TurnPenalty(|turn_angle_rad(heading(e1), heading(e2))|).
// AGVs slow down or stop to rotate; the penalty makes routes with fewer and
// gentler turns win among routes of similar length.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace agvsim {

// Cost of one change of heading, in the units of the arc costs.
struct TurnPenalty {
  double per_turn = 0.0;  // fixed cost of any turn (stop, rotate, restart)
  double per_rad = 0.0;   // cost per radian rotated
  // Heading changes up to this angle count as driving straight on: node
  // coordinates from a layout file are rounded, so a straight aisle chain can
  // wobble by a fraction of a degree. Default 1 degree.
  double straight_tolerance_rad = 0.017453292519943295;

  double operator()(double abs_turn_rad) const {
    if (abs_turn_rad <= straight_tolerance_rad) return 0.0;
    return per_turn + per_rad * abs_turn_rad;
  }
};

class TurnAwarePlanner {
 public:
  // The planner keeps a reference: the layout must outlive it and stay unchanged.
  explicit TurnAwarePlanner(const Layout& layout);

  // start_heading_rad: the AGV's heading at `from`; nullopt = any (the first arc
  // is free of turn cost). Route::cost includes the turn penalties.
  Route shortest_route_with_turns(NodeIndex from, std::optional<double> start_heading_rad,
                                  NodeIndex to, const TurnPenalty& penalty,
                                  const RouteBlocks& blocks = {});
  Route shortest_route_with_turns(NodeIndex from, std::optional<double> start_heading_rad,
                                  NodeIndex to, const TurnPenalty& penalty,
                                  const ArcCosts& costs, const RouteBlocks& blocks = {});

  std::size_t last_expansions() const { return expansions_; }

 private:
  struct ArcInfo {
    NodeIndex tail = kNoNode;
    NodeIndex head = kNoNode;
    double heading_rad = 0.0;
  };
  struct QueueEntry {
    double estimate;  // f = g + h
    double cost;      // g when pushed
    ArcSlot slot;
    friend bool operator>(const QueueEntry& a, const QueueEntry& b) {
      return a.estimate > b.estimate;
    }
  };
  void begin_query(const RouteBlocks& blocks);
  bool usable(ArcSlot slot, const ArcCosts& costs) const;
  double cost_so_far(ArcSlot slot) const {
    return slot_stamp_[slot] == stamp_ ? cost_[slot] : kUnreachable;
  }
  void push(ArcSlot slot, double cost, ArcSlot pred, double heuristic);
  Route trace_back(ArcSlot last) const;

  const Layout* layout_;  // not owned
  ArcCosts distance_costs_;
  std::vector<ArcInfo> arcs_;          // by slot; tail == kNoNode for a missing reverse slot
  std::vector<std::size_t> out_begin_; // CSR: out_slots_[out_begin_[n] .. out_begin_[n+1])
  std::vector<ArcSlot> out_slots_;
  // Per-slot search state, valid only where slot_stamp_ == stamp_.
  std::vector<double> cost_;
  std::vector<ArcSlot> pred_;
  std::vector<std::uint32_t> slot_stamp_;
  std::vector<std::uint32_t> node_block_stamp_;
  std::vector<std::uint32_t> aisle_block_stamp_;
  std::vector<QueueEntry> queue_;  // binary min-heap, capacity reused between queries
  std::uint32_t stamp_ = 0;
  std::size_t expansions_ = 0;
};

}  // namespace agvsim
