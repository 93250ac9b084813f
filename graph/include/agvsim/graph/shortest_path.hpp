// Shortest routes on the layout's directed arcs.
//
// A*: P. E. Hart, N. J. Nilsson, B. Raphael, "A Formal Basis for the Heuristic
// Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968.
// Dijkstra: E. W. Dijkstra, "A note on two problems in connexion with graphs",
// Numerische Mathematik 1, 1959.
//
// Both run on Boost.Graph (astar_search_no_init, dijkstra_shortest_paths). A
// RoutePlanner owns its search maps and resets only the vertices a query touched,
// so one planner per thread/AGV answers many queries without O(V) set-up each.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <boost/graph/properties.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

namespace agvsim {

inline constexpr double kUnreachable = std::numeric_limits<double>::infinity();

// Euclidean distance for search heuristics: std::hypot (distance_m) guards
// against overflow that warehouse coordinates never reach, and its cost showed
// up as ~8 % of an A* query.
inline double straight_line_m(Point a, Point b) {
  const double dx = a.x_m - b.x_m, dy = a.y_m - b.y_m;
  return std::sqrt(dx * dx + dy * dy);
}

// A directed arc named by its aisle and the way it is driven: slot 2a runs
// aisle a from -> to, slot 2a+1 runs it to -> from (only for two-way aisles).
using ArcSlot = std::uint32_t;
ArcSlot arc_slot(const Layout& layout, NodeIndex from, AisleIndex aisle);

// Cost of driving one arc (metres, joules, seconds, ...). Must be >= 0;
// infinity forbids the arc.
using ArcCostFn = std::function<double(NodeIndex from, const Arc& arc)>;

// A cost per directed arc, tabulated once so the search loops do an O(1) lookup
// instead of a std::function call per relaxed arc.
class ArcCosts {
 public:
  // cost = aisle length in metres.
  static ArcCosts distance(const Layout& layout);
  static ArcCosts from_function(const Layout& layout, const ArcCostFn& cost);

  double operator[](ArcSlot slot) const { return cost_[slot]; }
  std::size_t slot_count() const { return cost_.size(); }
  // The largest s with cost(arc) >= s * straight-line length for every arc, so
  // that s * Euclidean distance never overestimates a route's cost (admissible
  // A* heuristic). 0 when an arc is cheaper than any positive s allows.
  double heuristic_scale() const { return heuristic_scale_; }

 private:
  ArcCosts(const Layout& layout, const ArcCostFn& cost);
  std::vector<double> cost_;
  double heuristic_scale_ = 0.0;
};

// Energy of driving each arc at constant power: power_w * length_m / speed,
// where speed is the cruise speed capped by the aisle's speed limit.
ArcCosts travel_energy_costs(const Layout& layout, double power_w, double cruise_speed_mps);

// Nodes and aisles a query may not enter (back-off, replanning around a stalled
// AGV). The start node is exempt: the AGV is already there.
struct RouteBlocks {
  std::span<const NodeIndex> nodes;
  std::span<const AisleIndex> aisles;  // both directions of each aisle
};

struct Route {
  std::vector<NodeIndex> nodes;     // from ... to; empty when no route exists
  std::vector<AisleIndex> aisles;   // aisles[i] joins nodes[i] and nodes[i+1]
  double length_m = kUnreachable;
  double cost = kUnreachable;       // in the units of the ArcCosts used (metres by default)
  bool found() const { return !nodes.empty(); }
};

class RoutePlanner {
 public:
  // The planner keeps a reference: the layout must outlive it and stay unchanged.
  explicit RoutePlanner(const Layout& layout);

  // Shortest by distance (A*, Euclidean heuristic).
  Route shortest_route(NodeIndex from, NodeIndex to, const RouteBlocks& blocks = {});
  Route shortest_route(NodeIndex from, NodeIndex to, const ArcCosts& costs,
                       const RouteBlocks& blocks = {});
  // Cheapest route to whichever target is nearest (an alias such as "Door").
  Route shortest_route_to_any(NodeIndex from, std::span<const NodeIndex> targets,
                              const RouteBlocks& blocks = {});
  Route shortest_route_to_any(NodeIndex from, std::span<const NodeIndex> targets,
                              const ArcCosts& costs, const RouteBlocks& blocks = {});

  // Distance from every node to target following arc directions (reverse
  // Dijkstra); kUnreachable where no route exists.
  std::vector<double> distances_to(NodeIndex target, const RouteBlocks& blocks = {});
  std::vector<double> costs_to(NodeIndex target, const ArcCosts& costs,
                               const RouteBlocks& blocks = {});

  const Layout& layout() const { return *layout_; }
  const ArcCosts& distance_costs() const { return distance_costs_; }
  // Vertices expanded by the last query (for benchmarks and tuning).
  std::size_t last_expansions() const { return expansions_; }

 private:
  void begin_query(std::span<const NodeIndex> targets, const RouteBlocks& blocks);
  Route search(NodeIndex from, std::span<const NodeIndex> targets, const ArcCosts& costs,
               const RouteBlocks& blocks);
  Route trace_back(NodeIndex from, NodeIndex to, const ArcCosts& costs) const;
  void reset_touched();

  const Layout* layout_;  // not owned
  ArcCosts distance_costs_;
  std::vector<double> distance_;  // g: cost from the start
  std::vector<double> estimate_;  // f = g + h
  std::vector<boost::default_color_type> color_;
  std::vector<NodeIndex> pred_node_;
  std::vector<ArcSlot> pred_slot_;
  std::vector<NodeIndex> touched_;
  std::vector<Point> target_points_;
  // A node/aisle is blocked (or a target) for the current query when its stamp
  // equals stamp_, so marks never need clearing between queries.
  std::vector<std::uint32_t> node_block_stamp_;
  std::vector<std::uint32_t> aisle_block_stamp_;
  std::vector<std::uint32_t> target_stamp_;
  std::uint32_t stamp_ = 0;
  std::size_t expansions_ = 0;
};

}  // namespace agvsim
