// Which nodes an AGV can reach: reachability along arc directions, and the
// number of strongly / weakly connected components for layout summaries.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <span>
#include <unordered_map>
#include <vector>

namespace agvsim {

// reachable[n] is true when n can be reached from any source by driving arcs
// in their direction; sources count as reached.
std::vector<bool> reachable_from(const Layout& layout, std::span<const NodeIndex> sources);
// The reverse: reaching[n] is true when some target can be reached from n
// (breadth-first search against the arcs); targets count as reaching.
std::vector<bool> reaching(const Layout& layout, std::span<const NodeIndex> targets);

// Component number of each node; two nodes share one exactly when each can
// reach the other.
std::vector<std::size_t> strong_component_of(const Layout& layout);
std::size_t strong_component_count(const Layout& layout);
// Components when directions are ignored (isolated nodes count as one each).
std::size_t weak_component_count(const Layout& layout);

// Answers "can `to` be reached from `from`" for many pairs. Nodes of one strong
// component reach the same nodes, so one search per source component serves
// every source in it. Holds a reference: the layout must outlive it.
class ReachabilityCache {
 public:
  explicit ReachabilityCache(const Layout& layout);
  bool reaches(NodeIndex from, NodeIndex to);

 private:
  const Layout& layout_;
  std::vector<std::size_t> component_;
  std::unordered_map<std::size_t, std::vector<bool>> reached_by_component_;
};

}  // namespace agvsim
