// Private to core: route distances to a node from everywhere, computed once
// per target (one reverse Dijkstra) and kept, so dispatch rounds and the
// choice of a park spot or charger never search again for a known target.
#pragma once

#include "agvsim/graph/shortest_path.hpp"

#include <unordered_map>
#include <vector>

namespace agvsim {

class DistanceCache {
 public:
  explicit DistanceCache(const Layout& layout) : planner_(layout) {}
  // Route length from `from` to `to`; kUnreachable when there is none.
  double distance_m(NodeIndex from, NodeIndex to) {
    auto it = tables_.find(to);
    if (it == tables_.end()) it = tables_.emplace(to, planner_.distances_to(to)).first;
    return it->second[from];
  }

 private:
  RoutePlanner planner_;
  std::unordered_map<NodeIndex, std::vector<double>> tables_;
};

}  // namespace agvsim
