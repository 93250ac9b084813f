// D* Lite: S. Koenig, M. Likhachev, "D* Lite", AAAI 2002 — the optimized
// version (Fig. 4 of the paper).
//
// Incremental replanning for one AGV: the search runs backwards from the goal,
// so when the AGV advances (move_start) or arc costs change (set_arc_cost, e.g.
// an aisle blocked by a stalled vehicle), only the affected part of the search
// is repaired instead of planning from scratch.
//
// The layout-derived tables (arcs, adjacency, base costs) live in a
// DStarLiteGraph built once per layout and shared by every AGV's search; a
// search's node-sized arrays are reused across legs by reset(), which clears
// only the vertices the previous leg touched. A new leg therefore costs what it
// searches, not O(V + E) (a fleet's shift starts thousands of legs).
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace agvsim {

// One directed arc of the layout, as D* Lite walks it.
struct DStarLiteArc {
  NodeIndex tail;
  NodeIndex head;
};

// Everything a D* Lite search needs from the layout, tabulated once. Plain
// data: build it with make_dstar_lite_graph and keep it alive (and the layout
// unchanged) while searches refer to it.
struct DStarLiteGraph {
  const Layout* layout = nullptr;  // not owned
  std::vector<Point> positions;    // by node, for the heuristic (no Node strings in the way)
  std::vector<DStarLiteArc> arcs;  // per aisle: from -> to, then to -> from if two-way
  std::vector<double> base_costs;  // by arc; what a fresh search or reset() starts from
  std::vector<std::size_t> out_begin;  // CSR over arcs, by tail
  std::vector<std::uint32_t> out_arcs;
  std::vector<std::size_t> in_begin;   // CSR over arcs, by head
  std::vector<std::uint32_t> in_arcs;
  // Multiplies the Euclidean distance; must keep the heuristic admissible for
  // every cost set later (cost >= scale * straight length for every arc) or
  // routes may be suboptimal. 0 = Dijkstra-like.
  double heuristic_scale = 0.0;

  std::size_t node_count() const { return positions.size(); }
};

// Distance costs; heuristic scale = ArcCosts::heuristic_scale().
DStarLiteGraph make_dstar_lite_graph(const Layout& layout);
DStarLiteGraph make_dstar_lite_graph(const Layout& layout, const ArcCosts& costs);
DStarLiteGraph make_dstar_lite_graph(const Layout& layout, const ArcCosts& costs,
                                     double heuristic_scale);

class DStarLite {
 public:
  // Shares `graph`, which must outlive the search.
  DStarLite(const DStarLiteGraph& graph, NodeIndex start, NodeIndex goal);
  // Stand-alone searches that build (and own) their graph: O(V + E) each.
  DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal);
  DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal, const ArcCosts& costs);
  DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal, const ArcCosts& costs,
            double heuristic_scale);

  NodeIndex start() const { return start_; }
  NodeIndex goal() const { return goal_; }

  // A new leg: afterwards the search behaves exactly as a freshly constructed
  // DStarLite(graph, start, goal) — same routes, costs and expansion counts.
  // In particular every cost changed by set_arc_cost returns to the graph's
  // base cost: a raised or blocked arc belonged to the old leg's situation, and
  // keeping it would make the result depend on the search's history.
  // Costs O(vertices and arcs the previous leg touched).
  void reset(NodeIndex start, NodeIndex goal);

  // The AGV is now at `node` (normally the previous next_hop()).
  void move_start(NodeIndex node);
  // New cost for every arc from -> to (parallel aisles alike); kUnreachable
  // blocks them. Throws std::invalid_argument when no arc from -> to exists.
  // Lasts until the next reset().
  void set_arc_cost(NodeIndex from, NodeIndex to, double cost);
  // Cheapest current arc from -> to; kUnreachable when there is none.
  double arc_cost(NodeIndex from, NodeIndex to) const;

  // The successor minimising arc cost + cost-to-goal; kNoNode at the goal or
  // when the goal is unreachable.
  NodeIndex next_hop();
  // start ... goal along next hops; empty when the goal is unreachable.
  std::vector<NodeIndex> path();
  // kUnreachable when the goal cannot be reached.
  double cost_to_goal();

  // Vertices expanded by ComputeShortestPath since construction or reset().
  std::size_t expansions() const { return expansions_; }

 private:
  using Key = std::pair<double, double>;

  DStarLite(std::unique_ptr<const DStarLiteGraph> graph, NodeIndex start, NodeIndex goal);
  void initialize(NodeIndex start, NodeIndex goal);
  double heuristic(NodeIndex a, NodeIndex b) const;
  Key calculate_key(NodeIndex s) const;
  void update_vertex(NodeIndex u);
  void compute_shortest_path();
  void repair();
  void rebase_start();
  // rhs(u) = min over arcs u -> s' of c + g(s').
  double best_successor_cost(NodeIndex u, NodeIndex* best) const;

  // Open list U: binary min-heap indexed by node. Boost.Graph's
  // d_ary_heap_indirect cannot remove an arbitrary vertex and Boost.Heap's
  // mutable heaps allocate per push, so the few lines are written here.
  bool open_contains(NodeIndex n) const { return open_pos_[n] != kNotOpen; }
  void open_insert(NodeIndex n, Key key);
  void open_update(NodeIndex n, Key key);
  void open_remove(NodeIndex n);
  void sift_up(std::size_t i);
  void sift_down(std::size_t i);
  void open_place(std::size_t i, NodeIndex n);

  static constexpr std::uint32_t kNotOpen = std::numeric_limits<std::uint32_t>::max();

  std::unique_ptr<const DStarLiteGraph> owned_graph_;  // only for the Layout constructors
  const DStarLiteGraph* graph_;                        // owned_graph_ or the caller's
  NodeIndex start_ = kNoNode;
  NodeIndex goal_ = kNoNode;
  NodeIndex last_ = kNoNode;  // s_last of the paper: start when km was last updated
  double km_ = 0.0;
  bool needs_repair_ = true;
  std::size_t expansions_ = 0;

  std::vector<double> cost_;                // by arc: the graph's base cost unless changed
  std::vector<std::uint32_t> changed_arcs_;  // arcs whose cost_ may differ from the base

  std::vector<double> g_;
  std::vector<double> rhs_;
  std::vector<Key> key_;  // valid only while the node is open
  std::vector<NodeIndex> open_;
  std::vector<std::uint32_t> open_pos_;
  // Vertices whose g or rhs may differ from kUnreachable: every such vertex
  // has been open since the last reset (g and rhs only change next to an
  // update_vertex), so open_insert records them.
  std::vector<NodeIndex> touched_;
  std::vector<std::uint8_t> is_touched_;
};

}  // namespace agvsim
