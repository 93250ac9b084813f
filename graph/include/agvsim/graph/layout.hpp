// The warehouse as a graph: nodes (racks, halts, parks, doors, ...) joined by
// aisles. The directed arcs are kept in compressed sparse row form (one array
// of arcs, sorted by node, plus where each node's arcs begin), so the engine's
// hot path reads a node's arcs as a span without allocating. Boost.Graph runs
// the searches on that table through an adapter private to graph/'s sources,
// so this header, which nearly every file includes, stays free of it.
//
// An aisle is one physical edge. A two-way aisle becomes two directed arcs that
// share the aisle's index, so the safety layer can lock the aisle as a whole
// (no head-on passing on a one-lane aisle) while routing follows arcs.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace agvsim {

enum class NodeKind : std::uint8_t { waypoint, rack, halt, park, door, charger, repair };
inline constexpr int kNodeKindCount = 7;

std::string_view to_string(NodeKind kind);
std::optional<NodeKind> parse_node_kind(std::string_view text);

enum class AisleDirection : std::uint8_t { both, forward };
std::string_view to_string(AisleDirection direction);
std::optional<AisleDirection> parse_aisle_direction(std::string_view text);

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
  friend bool operator==(const Point&, const Point&) = default;
};

double distance_m(Point a, Point b);

using NodeIndex = std::uint32_t;
using AisleIndex = std::uint32_t;
inline constexpr NodeIndex kNoNode = std::numeric_limits<NodeIndex>::max();
inline constexpr AisleIndex kNoAisle = std::numeric_limits<AisleIndex>::max();
inline constexpr double kNoSpeedLimit = std::numeric_limits<double>::infinity();

struct Node {
  std::string id;
  NodeKind kind = NodeKind::waypoint;
  Point position;
  std::vector<std::string> aliases;
};

struct Aisle {
  NodeIndex from = kNoNode;
  NodeIndex to = kNoNode;
  double length_m = 0.0;
  AisleDirection direction = AisleDirection::both;
  double max_speed_mps = kNoSpeedLimit;
  int lanes = 1;  // 1 = narrow: AGVs may not pass each other on it
};

// A rectangle AGVs may not enter (rack, office, wall), lower-left corner + size.
struct Obstacle {
  std::string id;
  std::string kind;
  double x_m = 0.0;
  double y_m = 0.0;
  double width_m = 0.0;
  double height_m = 0.0;
};

// Plant coordinates can be anywhere (openTCS's demo plant runs from -24 m to
// 31 m), but not absurdly far: the readers refuse a coordinate or size beyond
// this many metres, so that sums of them stay exact to well under a millimetre
// and a map's pixel arithmetic stays finite. 1000 km is far more than any floor.
inline constexpr double kMaxCoordinate_m = 1e6;
// Room around the nodes and obstacles when a layout gives no outline, so that
// nodes on the bounding box's border are not drawn on the outline's edge.
inline constexpr double kOutlineMargin_m = 1.0;

// The floor: the rectangle from (min_x_m, min_y_m) to (min_x_m + width_m,
// min_y_m + height_m). Files written before outlines had an origin mean (0, 0).
struct Outline {
  double width_m = 0.0;
  double height_m = 0.0;
  double min_x_m = 0.0;
  double min_y_m = 0.0;
  double max_x_m() const { return min_x_m + width_m; }
  double max_y_m() const { return min_y_m + height_m; }
  friend bool operator==(const Outline&, const Outline&) = default;
};

// One directed way out of a node (from arcs_from; arcs_into names the node
// the arc comes from in `to`).
struct Arc {
  NodeIndex to = kNoNode;
  AisleIndex aisle = kNoAisle;
  double length_m = 0.0;
  double max_speed_mps = kNoSpeedLimit;
  // Direction the arc is driven in, heading_rad(tail position, head position)
  // (geometry.hpp), tabulated because the engine asks for it at every step.
  double heading_rad = 0.0;
};

// The arcs in compressed sparse row form: node n's out-arcs are
// out_arcs[out_begin[n] .. out_begin[n + 1]), likewise in-arcs. Each node's
// arcs are in the order their aisles were added (an aisle's forward arc
// before its reverse one), the order Boost's adjacency_list kept them in, so
// searches break ties as they always did.
struct ArcTable {
  std::vector<std::uint32_t> out_begin;
  std::vector<Arc> out_arcs;
  std::vector<std::uint32_t> in_begin;
  std::vector<Arc> in_arcs;
};

// The arc table of a layout, built on first use after the layout changed:
// layouts are mutated only while loading, and building once then is linear,
// where keeping the table sorted on every add_aisle would be quadratic.
// Concurrent readers of one layout (parallel runs) build it once under the
// mutex. A copy starts unbuilt and builds from its own layout's aisles.
class LazyArcTable {
 public:
  LazyArcTable() = default;
  LazyArcTable(const LazyArcTable&) {}
  LazyArcTable& operator=(const LazyArcTable&) {
    invalidate();
    return *this;
  }
  ~LazyArcTable() = default;

  // Only from a layout's mutators, which have it to themselves.
  void invalidate() { built_.store(false, std::memory_order_relaxed); }

  template <class Build>
  const ArcTable& get(const Build& build) const {
    if (!built_.load(std::memory_order_acquire)) {
      const std::lock_guard lock(mutex_);
      if (!built_.load(std::memory_order_relaxed)) {
        table_ = build();
        built_.store(true, std::memory_order_release);
      }
    }
    return table_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::atomic<bool> built_{false};
  mutable ArcTable table_;
};

class Layout {
 public:
  // Throws std::invalid_argument on a duplicate id or an alias equal to a node id.
  NodeIndex add_node(Node node);
  // Throws std::invalid_argument for unknown endpoints or a self-loop; the
  // geometric checks belong to the importer (see geometry.hpp).
  AisleIndex add_aisle(Aisle aisle);
  void add_obstacle(Obstacle obstacle);
  void set_outline(Outline outline);

  std::size_t node_count() const { return nodes_.size(); }
  std::size_t aisle_count() const { return aisles_.size(); }
  const Node& node(NodeIndex n) const { return nodes_.at(n); }
  const Aisle& aisle(AisleIndex a) const { return aisles_.at(a); }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<Aisle>& aisles() const { return aisles_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }

  // The explicit outline, or the bounding box of nodes and obstacles grown by
  // kOutlineMargin_m on every side (an empty layout: 0 x 0 at the origin).
  Outline outline() const;
  bool has_explicit_outline() const { return outline_.has_value(); }

  std::optional<NodeIndex> find(std::string_view id) const;
  // A node id names one node; an alias may name several ("Door" = every door bay).
  // Empty when nothing matches.
  std::vector<NodeIndex> resolve(std::string_view id_or_alias) const;

  std::vector<NodeIndex> nodes_of_kind(NodeKind kind) const;
  // Directed ways out of / into a node (a forward aisle gives one arc only),
  // valid until the layout next changes. An in-arc's `to` is the node it
  // comes from.
  std::span<const Arc> arcs_from(NodeIndex n) const;
  std::span<const Arc> arcs_into(NodeIndex n) const;
  // Directed arcs in all (a two-way aisle counts twice).
  std::size_t arc_count() const { return arc_table().out_arcs.size(); }
  // The shortest aisle joining a and b that may be driven a -> b (the first
  // added among equals), if any.
  std::optional<Arc> arc_between(NodeIndex a, NodeIndex b) const;

 private:
  std::vector<Node> nodes_;
  std::vector<Aisle> aisles_;
  std::vector<Obstacle> obstacles_;
  std::optional<Outline> outline_;
  std::unordered_map<std::string, NodeIndex> by_id_;
  std::unordered_map<std::string, std::vector<NodeIndex>> by_alias_;
  const ArcTable& arc_table() const;
  ArcTable build_arc_table() const;
  LazyArcTable arcs_;
};

}  // namespace agvsim
