// Steps the reservation planners (`reserve`, `eco`) take alike around their
// plans: the way out of a narrow aisle after a service, how long a service
// holds its node, whose plans a stand-over cuts through, and the move made
// when no plan exists. One copy, so the two planners differ only where their
// objectives do.
#pragma once

#include "agvsim/core/motion.hpp"
#include "agvsim/core/policy.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/policies/reservation_table.hpp"

#include <cstddef>
#include <vector>

namespace agvsim {

// The nearest node reached over a wide aisle from `from`: out of the narrow
// aisle a service node lies in (Dijkstra over (node, on a wide aisle yet);
// the first node settled after driving a wide aisle). `from` itself when no
// wide aisle is in reach.
NodeIndex wide_aisle_exit(const Layout& layout, const ReservationTable& table, NodeIndex from);

// How long a leg's goal is held for its service: loading, unloading, or
// forever at home (it parks there).
double service_hold_s(const MotionConfig& motion, TaskPhase phase);

// The AGVs other than `agv` whose node reservations of `node` overlap
// `during` padded by margin_s: their plans are broken when `agv` stands over them.
std::vector<std::size_t> agvs_reserved_during(const ReservationTable& table, std::size_t agv, NodeIndex node,
                                              TimeInterval during, double margin_s);

// At every decision, before planning: drops reservations that have ended
// (every forget_every_s, tracked in last_forget_s) and, when a move was
// refused by a flat or broken AGV, reserves its node for good, so plans go
// around it.
void update_table_for_decision(ReservationTable& table, const DecisionContext& ctx, double now_s,
                               double& last_forget_s, double forget_every_s);

// The first hop of the shortest route to the goal (a leg abandoned past its
// patience is driven so); halt when the goal is unreachable.
Decision shortest_route_hop(RoutePlanner& routes, const DecisionContext& ctx);

// Without a plan: keep later plans off the node the AGV stands on; halt up
// to halts_before_fallback times in a row (the blocker usually leaves after
// its service), then take the shortest route's next hop, reserved when free
// now, and leave safety to the safety layer.
struct UnplannedStep {
  Decision decision;
  bool halted = false;      // counted against halts_before_fallback
  bool fell_back = false;   // drove (or tried to) on the shortest route
};
UnplannedStep unplanned_step(ReservationTable& table, RoutePlanner& routes, const DecisionContext& ctx,
                             double now_s, std::size_t& unplanned_halts, std::size_t halts_before_fallback);

}  // namespace agvsim
