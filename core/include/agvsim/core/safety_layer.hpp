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
// - A traffic zone (traffic_zone.hpp, openTCS's blocks) admits AGVs by its
//   rule: an AGV is inside from the grant of a move onto one of its nodes or
//   aisles until it holds none of them any more; a single_vehicle zone admits
//   one AGV, a same_direction zone more only when they enter the way the
//   first one did. An AGV inside is never refused by its own zone.
// Waiting AGVs register on the resource that refused them and are woken when
// it is released (a zone: when an AGV leaves it): nothing polls.
#pragma once

#include "agvsim/core/traffic_zone.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace agvsim {

inline constexpr std::size_t kNoZone = static_cast<std::size_t>(-1);

struct Refusal {
  std::size_t blocker = 0;
  NodeIndex node = kNoNode;     // set when the target node is held
  AisleIndex aisle = kNoAisle;  // set when the aisle carries opposite traffic
  std::size_t zone = kNoZone;   // set when a traffic zone refuses entry (index into the zones)
};

class SafetyLayer {
 public:
  explicit SafetyLayer(const Layout& layout, const std::vector<TrafficZone>& zones = {});

  // Puts an AGV on a node at the start; false when the node is taken.
  bool place(std::size_t agv, NodeIndex node);
  // Why agv may not drive from -> arc.to now; nullopt when it may. Held
  // nodes, claims and opposite traffic are named before a zone's refusal.
  std::optional<Refusal> check(std::size_t agv, NodeIndex from, const Arc& arc) const;
  // The traffic zones' part of check alone: whether a zone would refuse
  // the move even with its target node free.
  std::optional<Refusal> zone_refusal(std::size_t agv, NodeIndex from, const Arc& arc) const;
  bool has_zones() const { return !zones_.empty(); }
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
  // The AGVs inside a zone, the first to have entered first.
  std::vector<std::size_t> zone_users(std::size_t zone) const;

  // Waiters: the AGVs woken when a resource is released.
  void wait_for_node(std::size_t agv, NodeIndex node);
  void wait_for_aisle(std::size_t agv, AisleIndex aisle);
  void wait_for_zone(std::size_t agv, std::size_t zone);
  // The node, aisle or zone that refused it.
  void wait_for(std::size_t agv, const Refusal& refusal);
  // Removes and returns the AGVs waiting for what was released.
  std::vector<std::size_t> take_node_waiters(NodeIndex node);
  std::vector<std::size_t> take_aisle_waiters(AisleIndex aisle);
  // The waiters of every zone an AGV has left since the last call.
  std::vector<std::size_t> take_zone_waiters();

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

  // Traffic zones. Without any, the vectors by node and aisle stay empty.
  struct ZoneState {
    ZoneRule rule = ZoneRule::single_vehicle;
    // Who is inside, in the order they entered, and how many of the zone's
    // nodes and aisles each holds (it leaves when that falls to 0).
    std::vector<std::pair<std::size_t, int>> inside;
    // same_direction: the way the AGVs inside entered by; kNoAisle while
    // nobody inside entered by a move (an AGV placed there at the start).
    AisleIndex entry_aisle = kNoAisle;
    int entry_direction = 0;
    std::vector<std::size_t> waiters;
  };
  const std::vector<std::size_t>& zones_of_node(NodeIndex node) const;
  const std::vector<std::size_t>& zones_of_aisle(AisleIndex aisle) const;
  std::optional<Refusal> zone_refuses(std::size_t zone, std::size_t agv, NodeIndex from, const Arc& arc) const;
  // One more (or one fewer) of the zone's nodes and aisles held by agv.
  void enter_zone(std::size_t zone, std::size_t agv, AisleIndex by_aisle, int direction);
  void leave_zone(std::size_t zone, std::size_t agv);

  std::vector<ZoneState> zones_;
  std::vector<std::vector<std::size_t>> node_zones_, aisle_zones_;
  std::vector<std::size_t> zone_woken_;
};

}  // namespace agvsim
