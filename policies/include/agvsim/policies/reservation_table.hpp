// Space-time reservation table for prioritised planning: each AGV, in turn,
// reserves the nodes and narrow aisles its timed route uses, and later AGVs
// plan around what is reserved.
//
// D. Silver, "Cooperative Pathfinding", AIIDE 2005 (the reservation table);
// M. Phillips, M. Likhachev, "SIPP: Safe Interval Path Planning for Dynamic
// Environments", ICRA 2011 (continuous time: the free gaps between
// reservations of a node are its safe intervals).
//
// Time intervals are half-open, [begin_s, end_s), so a reservation ending at t
// and one beginning at t do not overlap.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace agvsim {

inline constexpr double kForever_s = std::numeric_limits<double>::infinity();

struct TimeInterval {
  double begin_s = 0.0;
  double end_s = kForever_s;
  bool empty() const { return !(begin_s < end_s); }
  bool contains(double t_s) const { return begin_s <= t_s && t_s < end_s; }
  bool overlaps(const TimeInterval& other) const {
    return begin_s < other.end_s && other.begin_s < end_s;
  }
  friend bool operator==(const TimeInterval&, const TimeInterval&) = default;
};

struct Reservation {
  TimeInterval during;
  std::size_t agv = 0;
};

class ReservationTable {
 public:
  // Keeps a reference: the layout must outlive the table and stay unchanged.
  explicit ReservationTable(const Layout& layout);

  // Reserves the node for agv. Refused (false, nothing changes) when another
  // AGV holds an overlapping reservation; the AGV's own may overlap. An empty
  // interval reserves nothing and succeeds.
  bool reserve_node(std::size_t agv, NodeIndex node, TimeInterval during);
  // Reserves driving a one-lane aisle away from `from`. Refused when another
  // AGV drives it the opposite way during an overlapping time; AGVs driving the
  // same way may share it (following is the node reservations' business). A
  // wider aisle carries both directions and needs no reservation: succeeds.
  bool reserve_aisle(std::size_t agv, AisleIndex aisle, NodeIndex from, TimeInterval during);
  // Reserves the node an AGV stands on even over other AGVs' reservations: no
  // other AGV can be there while it is, whatever their (broken) plans say.
  void reserve_standing(std::size_t agv, NodeIndex node, TimeInterval during);

  // The earliest-beginning reservation of another AGV that overlaps `during`.
  std::optional<Reservation> node_conflict(std::size_t agv, NodeIndex node,
                                           TimeInterval during) const;
  // The earliest-beginning opposite passage by another AGV that overlaps `during`.
  std::optional<Reservation> aisle_conflict(std::size_t agv, AisleIndex aisle, NodeIndex from,
                                            TimeInterval during) const;

  // The gaps between other AGVs' reservations of the node from from_s on, in
  // time order; the last one ends at kForever_s unless a reservation does.
  std::vector<TimeInterval> safe_intervals(NodeIndex node, double from_s,
                                           std::size_t agv) const;
  // The same gaps written into `out` (cleared first), so that a planner asking
  // for thousands of nodes per search reuses one buffer's memory.
  void safe_intervals(NodeIndex node, double from_s, std::size_t agv,
                      std::vector<TimeInterval>& out) const;
  // For an AGV standing on the node at t_s: from t_s until another AGV's
  // reservation begins, ignoring those already begun (see reserve_standing).
  TimeInterval standing_interval(NodeIndex node, double t_s, std::size_t agv) const;

  // Drops every reservation of the AGV.
  void release(std::size_t agv);
  // Keeps only what the AGV reserved before from_s (cut short at from_s).
  void release_from(std::size_t agv, double from_s);
  // Drops every reservation that ended by t_s: the past cannot conflict.
  void forget_before(double t_s);

  // All reservations of a node, sorted by begin time.
  std::span<const Reservation> node_reservations(NodeIndex node) const;
  // Passages of a one-lane aisle driven away from `from`, sorted by begin
  // time; empty for a wider aisle.
  std::span<const Reservation> aisle_passages(AisleIndex aisle, NodeIndex from) const;
  bool is_one_lane(AisleIndex aisle) const;
  std::size_t reservation_count() const;

 private:
  // Way 0 drives an aisle from its `from` node to its `to` node.
  std::size_t way(AisleIndex aisle, NodeIndex from) const;
  std::vector<Reservation>& passages(AisleIndex aisle, std::size_t way_index);
  void note_owner(std::size_t agv, NodeIndex node, AisleIndex aisle);

  const Layout* layout_;  // not owned
  std::vector<std::vector<Reservation>> nodes_;
  // Two lists per aisle (one per way), only filled for one-lane aisles.
  std::vector<std::vector<Reservation>> aisle_ways_;
  // Per AGV: the nodes and aisles it has reserved, so releasing does not scan
  // the whole table on a large map.
  std::vector<std::vector<NodeIndex>> owned_nodes_;
  std::vector<std::vector<AisleIndex>> owned_aisles_;
};

}  // namespace agvsim
