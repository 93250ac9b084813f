#include "reservation_steps.hpp"

#include <functional>
#include <queue>
#include <utility>

namespace agvsim {

NodeIndex wide_aisle_exit(const Layout& layout, const ReservationTable& table, NodeIndex from) {
  const std::size_t n_nodes = layout.node_count();
  std::vector<double> dist(2 * n_nodes, kUnreachable);
  using Entry = std::pair<double, std::size_t>;  // state = node + n_nodes * on_wide
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[from] = 0.0;
  open.push({0.0, from});
  while (!open.empty()) {
    const auto [d, state] = open.top();
    open.pop();
    if (d > dist[state]) continue;
    if (state >= n_nodes) return static_cast<NodeIndex>(state - n_nodes);
    for (const Arc& arc : layout.arcs_from(static_cast<NodeIndex>(state))) {
      const std::size_t next = arc.to + (table.is_one_lane(arc.aisle) ? 0 : n_nodes);
      if (d + arc.length_m < dist[next]) {
        dist[next] = d + arc.length_m;
        open.push({dist[next], next});
      }
    }
  }
  return from;
}

double service_hold_s(const MotionConfig& motion, TaskPhase phase) {
  switch (phase) {
    case TaskPhase::to_load: return motion.load_duration_s;
    case TaskPhase::loaded: return motion.unload_duration_s;
    case TaskPhase::returning:
    case TaskPhase::idle: break;
  }
  return kForever_s;
}

std::vector<std::size_t> agvs_reserved_during(const ReservationTable& table, std::size_t agv, NodeIndex node,
                                              TimeInterval during, double margin_s) {
  const TimeInterval padded{during.begin_s - margin_s, during.end_s + margin_s};
  std::vector<std::size_t> agvs;
  for (const Reservation& r : table.node_reservations(node)) {
    if (r.agv != agv && r.during.overlaps(padded)) agvs.push_back(r.agv);
  }
  return agvs;
}

void update_table_for_decision(ReservationTable& table, const DecisionContext& ctx, double now_s,
                               double& last_forget_s, double forget_every_s) {
  if (now_s - last_forget_s >= forget_every_s) {
    table.forget_before(now_s);
    last_forget_s = now_s;
  }
  if (ctx.refused_to == kNoNode) return;
  if (const auto holder = immobile_holder(*ctx.world, ctx.refused_to)) {
    table.reserve_standing(*holder, ctx.refused_to, {now_s, kForever_s});
  }
}

Decision shortest_route_hop(RoutePlanner& routes, const DecisionContext& ctx) {
  const Route route = routes.shortest_route(ctx.node, ctx.goal);
  if (route.nodes.size() < 2) return Decision::act(Action::halt);
  return Decision::go_to(route.nodes[1]);
}

UnplannedStep unplanned_step(ReservationTable& table, RoutePlanner& routes, const DecisionContext& ctx,
                             double now_s, std::size_t& unplanned_halts, std::size_t halts_before_fallback) {
  const TimeInterval here = table.standing_interval(ctx.node, now_s, ctx.agv);
  table.reserve_standing(ctx.agv, ctx.node, here);
  if (here.end_s == kForever_s && ctx.refused_to == kNoNode && unplanned_halts < halts_before_fallback) {
    ++unplanned_halts;
    return {Decision::act(Action::halt), true, false};
  }
  const Route route = routes.shortest_route(ctx.node, ctx.goal);
  if (route.nodes.size() < 2) return {Decision::act(Action::halt), false, true};  // unreachable goal
  const NodeIndex next = route.nodes[1];
  const auto gaps = table.safe_intervals(next, now_s, ctx.agv);
  if (!gaps.empty() && gaps.front().contains(now_s)) table.reserve_node(ctx.agv, next, gaps.front());
  return {Decision::go_to(next), false, true};
}

}  // namespace agvsim
