#include "agvsim/core/deadlock.hpp"

#include <algorithm>
#include <deque>
#include <fmt/format.h>

namespace agvsim {
namespace {

bool is_refuge(NodeKind kind) { return kind == NodeKind::halt || kind == NodeKind::park; }

// Breadth-first over free nodes from the AGV's node; the first refuge found.
std::vector<NodeIndex> path_to_refuge(const WorldView& world, std::size_t agv, NodeIndex wanted,
                                      std::size_t max_hops) {
  const Layout& layout = world.layout();
  const NodeIndex start = world.agv(agv).node;
  std::vector<NodeIndex> parent(layout.node_count(), kNoNode);
  std::vector<std::size_t> hops(layout.node_count(), 0);
  std::deque<NodeIndex> open{start};
  parent[start] = start;
  while (!open.empty()) {
    const NodeIndex n = open.front();
    open.pop_front();
    if (n != start && is_refuge(layout.node(n).kind)) {
      std::vector<NodeIndex> path;
      for (NodeIndex x = n; x != start; x = parent[x]) path.push_back(x);
      std::reverse(path.begin(), path.end());
      return path;
    }
    if (hops[n] == max_hops) continue;
    for (const Arc& arc : layout.arcs_from(n)) {
      const NodeIndex m = arc.to;
      if (parent[m] != kNoNode || m == wanted || world.node_holder(m)) continue;
      if (n == start && !world.can_move(agv, m)) continue;
      parent[m] = n;
      hops[m] = hops[n] + 1;
      open.push_back(m);
    }
  }
  return {};
}

}  // namespace

std::optional<BackOff> BackOffResolver::resolve(const std::vector<std::size_t>& cycle,
                                                const WorldView& world) {
  const Layout& layout = world.layout();
  std::vector<std::size_t> order = cycle;
  std::sort(order.begin(), order.end(), std::greater<>());  // lowest priority first
  for (std::size_t agv : order) {
    const auto pos = std::find(cycle.begin(), cycle.end(), agv);
    const std::size_t waits_for = pos + 1 == cycle.end() ? cycle.front() : *(pos + 1);
    const NodeIndex wanted = world.agv(waits_for).node;
    auto path = path_to_refuge(world, agv, wanted, config_.max_refuge_hops);
    if (!path.empty()) {
      const Node& refuge = layout.node(path.back());
      return BackOff{agv, std::move(path),
                     fmt::format("AGV {} backs off to {} {}", agv + 1, to_string(refuge.kind),
                                 refuge.id)};
    }
    // No refuge in reach: one step, away from the rest of the cycle.
    std::optional<NodeIndex> best;
    double best_spread_m = 0.0;
    for (const Arc& arc : layout.arcs_from(world.agv(agv).node)) {
      if (arc.to == wanted || !world.can_move(agv, arc.to)) continue;
      double spread_m = 0.0;
      for (std::size_t other : cycle) {
        if (other != agv) {
          spread_m += distance_m(layout.node(arc.to).position,
                                 layout.node(world.agv(other).node).position);
        }
      }
      if (!best || spread_m > best_spread_m) {
        best = arc.to;
        best_spread_m = spread_m;
      }
    }
    if (best) {
      return BackOff{agv, {*best},
                     fmt::format("AGV {} backs off to {} {}", agv + 1,
                                 to_string(layout.node(*best).kind), layout.node(*best).id)};
    }
  }
  return std::nullopt;
}

std::unique_ptr<DeadlockResolver> make_default_resolver() {
  return std::make_unique<BackOffResolver>();
}

}  // namespace agvsim
