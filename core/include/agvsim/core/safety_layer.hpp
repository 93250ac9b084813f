// The safety layer: every node and aisle is a resource, and a move is granted
// only when its resources are.
//
// - A node holds one AGV: the one standing there, the one driving to it (it is
//   reserved at departure) and, until it has cleared the following gap, the one
//   that just left it.
// - A one-lane aisle carries traffic in one direction at a time (no head-on
//   passing); a wider aisle carries both directions.
// - A node may be claimed by an AGV clearing a deadlock: the way to its refuge
//   and the refuge itself are kept for it, so nobody else drives into them
//   while it gets there (the claimer itself and the node's holder are not held up).
// Waiting AGVs register on the resource that refused them and are woken when
// it is released: nothing polls.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace agvsim {

struct Refusal {
  std::size_t blocker = 0;
  NodeIndex node = kNoNode;     // set when the target node is held
  AisleIndex aisle = kNoAisle;  // set when the aisle carries opposite traffic
};

class SafetyLayer {
 public:
  explicit SafetyLayer(const Layout& layout);

  // Puts an AGV on a node at the start; false when the node is taken.
  bool place(std::size_t agv, NodeIndex node);
  // Why agv may not drive from -> arc.to now; nullopt when it may.
  std::optional<Refusal> check(std::size_t agv, NodeIndex from, const Arc& arc) const;
  // Takes the target node and a place on the aisle for a granted move.
  void begin_move(std::size_t agv, NodeIndex from, const Arc& arc);
  // The AGV has left the aisle (it stands at arc.to).
  void end_move(std::size_t agv, NodeIndex from, const Arc& arc);
  // The AGV no longer holds the node (it has cleared it after leaving).
  void release_node(std::size_t agv, NodeIndex node);

  // Keeps a node for agv (a deadlock's way out); false when another AGV has it claimed.
  bool claim(std::size_t agv, NodeIndex node);
  // Gives the claim up (no effect when agv does not hold it); true when it did.
  bool release_claim(std::size_t agv, NodeIndex node);
  std::optional<std::size_t> claimer(NodeIndex node) const;

  std::optional<std::size_t> holder(NodeIndex node) const;
  std::size_t aisle_users(AisleIndex aisle) const;

  // Waiters: the AGVs woken when a resource is released.
  void wait_for_node(std::size_t agv, NodeIndex node);
  void wait_for_aisle(std::size_t agv, AisleIndex aisle);
  // Removes and returns the AGVs waiting for what was released.
  std::vector<std::size_t> take_node_waiters(NodeIndex node);
  std::vector<std::size_t> take_aisle_waiters(AisleIndex aisle);

 private:
  static constexpr std::size_t kFree = static_cast<std::size_t>(-1);
  // Direction 0 drives an aisle from its `from` to its `to` node.
  int direction(NodeIndex from, AisleIndex aisle) const;

  const Layout* layout_;
  std::vector<std::size_t> node_holder_;
  std::vector<std::size_t> node_claimer_;
  struct AisleTraffic {
    int count[2] = {0, 0};
    std::size_t last_agv[2] = {kFree, kFree};
  };
  std::vector<AisleTraffic> aisle_traffic_;
  std::vector<std::vector<std::size_t>> node_waiters_;
  std::vector<std::vector<std::size_t>> aisle_waiters_;
};

}  // namespace agvsim
