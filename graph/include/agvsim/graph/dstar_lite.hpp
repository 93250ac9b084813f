// D* Lite: S. Koenig, M. Likhachev, "D* Lite", AAAI 2002 — the optimized
// version (Fig. 4 of the paper).
//
// Incremental replanning for one AGV: the search runs backwards from the goal,
// so when the AGV advances (move_start) or arc costs change (set_arc_cost, e.g.
// an aisle blocked by a stalled vehicle), only the affected part of the search
// is repaired instead of planning from scratch.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace agvsim {

class DStarLite {
 public:
  // Distance costs; heuristic = Euclidean distance times
  // ArcCosts::heuristic_scale() (admissible for the initial costs).
  DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal);
  DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal, const ArcCosts& costs);
  // heuristic_scale multiplies the Euclidean distance; it must keep the
  // heuristic admissible for every cost set later (cost >= scale * straight
  // length for every arc) or routes may be suboptimal. 0 = Dijkstra-like.
  DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal, const ArcCosts& costs,
            double heuristic_scale);

  NodeIndex start() const { return start_; }
  NodeIndex goal() const { return goal_; }

  // The AGV is now at `node` (normally the previous next_hop()).
  void move_start(NodeIndex node);
  // New cost for every arc from -> to (parallel aisles alike); kUnreachable
  // blocks them. Throws std::invalid_argument when no arc from -> to exists.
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

  // Vertices expanded by ComputeShortestPath since construction.
  std::size_t expansions() const { return expansions_; }

 private:
  using Key = std::pair<double, double>;
  struct ArcRecord {
    NodeIndex tail;
    NodeIndex head;
    double cost;
  };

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

  const Layout* layout_;  // not owned
  NodeIndex start_;
  NodeIndex goal_;
  NodeIndex last_;  // s_last of the paper: start when km was last updated
  double heuristic_scale_;
  double km_ = 0.0;
  bool needs_repair_ = true;
  std::size_t expansions_ = 0;

  std::vector<ArcRecord> arcs_;
  std::vector<std::size_t> out_begin_;  // CSR over arcs_, by tail
  std::vector<std::uint32_t> out_arcs_;
  std::vector<std::size_t> in_begin_;   // CSR over arcs_, by head
  std::vector<std::uint32_t> in_arcs_;

  std::vector<double> g_;
  std::vector<double> rhs_;
  std::vector<Key> key_;
  std::vector<NodeIndex> open_;
  std::vector<std::uint32_t> open_pos_;
};

}  // namespace agvsim
