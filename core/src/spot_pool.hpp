// Private to core: a kind of spot the engine hands out to one AGV at a time
// (park spots, chargers, repair bays).
//
// The pool knows only its spots, which AGV holds each and, for the kinds
// where AGVs queue for a spot (chargers, repair bays), the FIFO of AGVs
// waiting for one. What "holding" means is the engine's rule for each kind
// (an AGV heading to a park spot holds it; a charger is held from the claim
// until the charge ends), so the pool never decides on its own that a spot
// came free, and the queue keeps whoever was put in it until taken out.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <deque>
#include <limits>
#include <optional>
#include <vector>

namespace agvsim {

class SpotPool {
 public:
  SpotPool() = default;
  // `spots` in the order the nearest-spot search prefers among equally near ones.
  explicit SpotPool(std::vector<NodeIndex> spots);

  const std::vector<NodeIndex>& spots() const { return spots_; }
  std::size_t size() const { return spots_.size(); }
  bool empty() const { return spots_.empty(); }
  bool contains(NodeIndex node) const;
  // Position of `node` among the spots; it must be one.
  std::size_t index_of(NodeIndex node) const;

  // The AGV holding the spot at `node`; none for a free spot or a node that is no spot.
  std::optional<std::size_t> holder(NodeIndex node) const;
  std::optional<std::size_t> holder_at(std::size_t k) const { return holders_[k]; }
  // Nobody else holds spot k: it is free or `agv` holds it already.
  bool free_for(std::size_t k, std::size_t agv) const { return !holders_[k] || *holders_[k] == agv; }
  // Gives the spot at `node` to `agv`, whoever held it (the engine checks first).
  void claim(NodeIndex node, std::size_t agv);
  void release(NodeIndex node);
  std::size_t held_count() const;

  // The spot with the smallest distance_to(node) among those accept(k) lets
  // through; the first in spot order on a tie, kNoNode when every accepted
  // spot is unreachable (an infinite distance, as the route tables give).
  template <class Distance, class Accept>
  NodeIndex nearest(Distance distance_to, Accept accept) const;

  // The FIFO of AGVs waiting for a spot of this kind.
  void enqueue(std::size_t agv) { queue_.push_back(agv); }
  std::optional<std::size_t> dequeue();
  std::size_t queue_length() const { return queue_.size(); }

 private:
  std::vector<NodeIndex> spots_;
  std::vector<std::optional<std::size_t>> holders_;  // per spot index
  std::deque<std::size_t> queue_;
};

template <class Distance, class Accept>
NodeIndex SpotPool::nearest(Distance distance_to, Accept accept) const {
  NodeIndex best = kNoNode;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < spots_.size(); ++k) {
    if (!accept(k)) continue;
    const double d = distance_to(spots_[k]);
    if (d < best_d) {  // strict: the earlier spot wins a tie, an unreachable one never wins
      best = spots_[k];
      best_d = d;
    }
  }
  return best;
}

}  // namespace agvsim
