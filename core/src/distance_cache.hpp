// Private to core: route distances to a node from everywhere, one reverse
// field per target kept in a bounded cache (cost_field_cache.hpp: evicted by
// least recent use, at most CostFieldCacheConfig::max_bytes), so dispatch
// rounds and the choice of a park spot or charger rarely search again for a
// known target while the memory stays capped however many pickups a shift
// has; and the nearest of some candidates to a target set by a reverse
// search that stops at the first of them.
#pragma once

#include "agvsim/core/cost_field_cache.hpp"

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace agvsim {

// A node something stands on (an AGV), and its rank among equally near ones.
struct RankedNode {
  NodeIndex node = kNoNode;
  std::size_t rank = 0;  // the lower wins a tie
};

class DistanceCache {
 public:
  explicit DistanceCache(const Layout& layout, CostFieldCacheConfig config = {})
      : fields_(layout, ArcCosts::distance(layout), config),
        first_at_(layout.node_count(), kNone) {}
  // Route length from `from` to `to`; kUnreachable when there is none.
  double distance_m(NodeIndex from, NodeIndex to) { return fields_.cost(from, to); }

  // Index into `candidates` of the one with the shortest route to the
  // nearest of `targets`, the lowest rank among equally near ones; nullopt
  // when none reaches a target. From the kept field of `targets` when there
  // is one; else a reverse search that settles nodes by distance until the
  // first candidate's, then the rest at exactly that distance (for the
  // tie), and keeps nothing: work in proportion to how near the nearest is.
  std::optional<std::size_t> nearest(std::span<const NodeIndex> targets, std::span<const RankedNode> candidates) {
    std::optional<std::size_t> best;
    double best_m = kUnreachable;
    const auto consider = [&](std::size_t i, double d_m) {
      if (!(d_m < kUnreachable)) return;
      if (!best || d_m < best_m || (d_m == best_m && candidates[i].rank < candidates[*best].rank)) {
        best = i;
        best_m = d_m;
      }
    };
    if (const std::vector<double>* field = fields_.find(targets)) {
      for (std::size_t i = 0; i < candidates.size(); ++i) consider(i, (*field)[candidates[i].node]);
      return best;
    }
    next_at_.assign(candidates.size(), kNone);
    for (std::size_t i = candidates.size(); i-- > 0;) {
      next_at_[i] = first_at_[candidates[i].node];
      first_at_[candidates[i].node] = i;
    }
    ReverseCostSearch& search = fields_.search();
    search.start(targets, fields_.costs());
    while (const std::optional<SettledNode> settled = search.next()) {
      if (best && settled->cost > best_m) break;
      for (std::size_t i = first_at_[settled->node]; i != kNone; i = next_at_[i]) consider(i, settled->cost);
    }
    for (const RankedNode& c : candidates) first_at_[c.node] = kNone;
    return best;
  }

 private:
  static constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  CostFieldCache fields_;
  // Scratch of nearest(): the candidates standing on each node, as a list
  // through next_at_; kNone everywhere between calls.
  std::vector<std::size_t> first_at_;
  std::vector<std::size_t> next_at_;
};

}  // namespace agvsim
