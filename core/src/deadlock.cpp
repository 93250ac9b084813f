#include "agvsim/core/deadlock.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace agvsim {

std::optional<BackOff> BackOffResolver::resolve(const std::vector<std::size_t>& cycle,
                                                const WorldView& world) {
  const Layout& layout = world.layout();
  std::vector<std::size_t> order = cycle;
  std::sort(order.begin(), order.end(), std::greater<>());  // lowest priority first
  for (std::size_t agv : order) {
    const AgvSnapshot me = world.agv(agv);
    const auto pos = std::find(cycle.begin(), cycle.end(), agv);
    const std::size_t waits_for = pos + 1 == cycle.end() ? cycle.front() : *(pos + 1);
    const NodeIndex wanted = world.agv(waits_for).node;
    std::optional<NodeIndex> best;
    double best_score = 0.0;
    for (const Arc& arc : layout.arcs_from(me.node)) {
      if (arc.to == wanted || !world.can_move(agv, arc.to)) continue;
      // Score: halt bays first, then the farthest from the other AGVs of the cycle.
      double spread_m = 0.0;
      for (std::size_t other : cycle) {
        if (other == agv) continue;
        spread_m += distance_m(layout.node(arc.to).position,
                               layout.node(world.agv(other).node).position);
      }
      const bool halt = layout.node(arc.to).kind == NodeKind::halt;
      const double score = (config_.prefer_halt_bays && halt ? 1e9 : 0.0) + spread_m;
      if (!best || score > best_score) {
        best = arc.to;
        best_score = score;
      }
    }
    if (best) {
      return BackOff{agv, *best,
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
