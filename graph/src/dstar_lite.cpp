// D* Lite, optimized version: S. Koenig, M. Likhachev, "D* Lite", AAAI 2002,
// Fig. 4. Comments cite the figure's procedure names.
#include "agvsim/graph/dstar_lite.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace agvsim {

DStarLiteGraph make_dstar_lite_graph(const Layout& layout) {
  return make_dstar_lite_graph(layout, ArcCosts::distance(layout));
}

DStarLiteGraph make_dstar_lite_graph(const Layout& layout, const ArcCosts& costs) {
  return make_dstar_lite_graph(layout, costs, costs.heuristic_scale());
}

DStarLiteGraph make_dstar_lite_graph(const Layout& layout, const ArcCosts& costs,
                                     double heuristic_scale) {
  if (costs.slot_count() != 2 * layout.aisle_count()) {
    throw std::invalid_argument("arc costs were made for another layout");
  }
  if (!(heuristic_scale >= 0.0)) throw std::invalid_argument("heuristic scale must be >= 0");
  DStarLiteGraph graph;
  graph.layout = &layout;
  graph.heuristic_scale = heuristic_scale;
  graph.positions.reserve(layout.node_count());
  for (const Node& node : layout.nodes()) graph.positions.push_back(node.position);
  for (AisleIndex a = 0; a < layout.aisle_count(); ++a) {
    const Aisle& aisle = layout.aisle(a);
    graph.arcs.push_back({aisle.from, aisle.to});
    graph.base_costs.push_back(costs[2 * a]);
    if (aisle.direction == AisleDirection::both) {
      graph.arcs.push_back({aisle.to, aisle.from});
      graph.base_costs.push_back(costs[2 * a + 1]);
    }
  }
  const auto build_csr = [&](std::vector<std::size_t>& begin, std::vector<std::uint32_t>& list,
                             auto endpoint) {
    begin.assign(layout.node_count() + 1, 0);
    for (const DStarLiteArc& arc : graph.arcs) ++begin[endpoint(arc) + 1];
    for (std::size_t n = 0; n < layout.node_count(); ++n) begin[n + 1] += begin[n];
    list.resize(graph.arcs.size());
    std::vector<std::size_t> fill(begin.begin(), begin.end() - 1);
    for (std::uint32_t i = 0; i < graph.arcs.size(); ++i) list[fill[endpoint(graph.arcs[i])]++] = i;
  };
  build_csr(graph.out_begin, graph.out_arcs, [](const DStarLiteArc& arc) { return arc.tail; });
  build_csr(graph.in_begin, graph.in_arcs, [](const DStarLiteArc& arc) { return arc.head; });
  return graph;
}

DStarLite::DStarLite(const DStarLiteGraph& graph, NodeIndex start, NodeIndex goal)
    : graph_(&graph),
      cost_(graph.base_costs),
      g_(graph.node_count(), kUnreachable),
      rhs_(graph.node_count(), kUnreachable),
      key_(graph.node_count()),
      open_pos_(graph.node_count(), kNotOpen),
      is_touched_(graph.node_count(), 0) {
  initialize(start, goal);
}

DStarLite::DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal)
    : DStarLite(layout, start, goal, ArcCosts::distance(layout)) {}

DStarLite::DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal,
                     const ArcCosts& costs)
    : DStarLite(layout, start, goal, costs, costs.heuristic_scale()) {}

DStarLite::DStarLite(const Layout& layout, NodeIndex start, NodeIndex goal,
                     const ArcCosts& costs, double heuristic_scale)
    : DStarLite(std::make_unique<const DStarLiteGraph>(
                    make_dstar_lite_graph(layout, costs, heuristic_scale)),
                start, goal) {}

DStarLite::DStarLite(std::unique_ptr<const DStarLiteGraph> graph, NodeIndex start,
                     NodeIndex goal)
    : DStarLite(*graph, start, goal) {
  owned_graph_ = std::move(graph);
}

// Initialize() of the paper, on arrays that hold no search state.
void DStarLite::initialize(NodeIndex start, NodeIndex goal) {
  if (start >= graph_->node_count() || goal >= graph_->node_count()) {
    throw std::invalid_argument("D* Lite start or goal is not a node of the layout");
  }
  start_ = start;
  goal_ = goal;
  last_ = start;
  km_ = 0.0;
  needs_repair_ = true;
  expansions_ = 0;
  rhs_[goal_] = 0.0;
  open_insert(goal_, Key{heuristic(start_, goal_), 0.0});
}

void DStarLite::reset(NodeIndex start, NodeIndex goal) {
  if (start >= graph_->node_count() || goal >= graph_->node_count()) {
    throw std::invalid_argument("D* Lite start or goal is not a node of the layout");
  }
  for (const NodeIndex n : touched_) {
    g_[n] = kUnreachable;
    rhs_[n] = kUnreachable;
    open_pos_[n] = kNotOpen;  // every open vertex is a touched one
    is_touched_[n] = 0;
  }
  touched_.clear();
  open_.clear();
  for (const std::uint32_t arc : changed_arcs_) cost_[arc] = graph_->base_costs[arc];
  changed_arcs_.clear();
  initialize(start, goal);
}

double DStarLite::heuristic(NodeIndex a, NodeIndex b) const {
  if (graph_->heuristic_scale == 0.0) return 0.0;
  return graph_->heuristic_scale * straight_line_m(graph_->positions[a], graph_->positions[b]);
}

DStarLite::Key DStarLite::calculate_key(NodeIndex s) const {
  const double m = std::min(g_[s], rhs_[s]);
  return {m + heuristic(start_, s) + km_, m};
}

void DStarLite::update_vertex(NodeIndex u) {
  const bool inconsistent = g_[u] != rhs_[u];
  if (inconsistent && open_contains(u)) open_update(u, calculate_key(u));
  else if (inconsistent) open_insert(u, calculate_key(u));
  else if (open_contains(u)) open_remove(u);
}

double DStarLite::best_successor_cost(NodeIndex u, NodeIndex* best) const {
  double lowest = kUnreachable;
  if (best) *best = kNoNode;
  const DStarLiteGraph& graph = *graph_;
  for (std::size_t i = graph.out_begin[u]; i < graph.out_begin[u + 1]; ++i) {
    const std::uint32_t k = graph.out_arcs[i];
    const DStarLiteArc arc = graph.arcs[k];
    const double through = cost_[k] + g_[arc.head];
    if (through < lowest) {
      lowest = through;
      if (best) *best = arc.head;
    }
  }
  return lowest;
}

void DStarLite::compute_shortest_path() {
  const DStarLiteGraph& graph = *graph_;
  while (!open_.empty() &&
         (key_[open_.front()] < calculate_key(start_) || rhs_[start_] > g_[start_])) {
    const NodeIndex u = open_.front();
    const Key k_old = key_[u];
    const Key k_new = calculate_key(u);
    if (k_old < k_new) {
      open_update(u, k_new);
    } else if (g_[u] > rhs_[u]) {  // overconsistent: settle g
      ++expansions_;
      g_[u] = rhs_[u];
      open_remove(u);
      for (std::size_t i = graph.in_begin[u]; i < graph.in_begin[u + 1]; ++i) {
        const std::uint32_t k = graph.in_arcs[i];
        const DStarLiteArc arc = graph.arcs[k];
        if (arc.tail != goal_) rhs_[arc.tail] = std::min(rhs_[arc.tail], cost_[k] + g_[u]);
        update_vertex(arc.tail);
      }
    } else {  // underconsistent: raise g and let predecessors find new supports
      ++expansions_;
      const double g_old = g_[u];
      g_[u] = kUnreachable;
      for (std::size_t i = graph.in_begin[u]; i < graph.in_begin[u + 1]; ++i) {
        const std::uint32_t k = graph.in_arcs[i];
        const DStarLiteArc arc = graph.arcs[k];
        if (rhs_[arc.tail] == cost_[k] + g_old && arc.tail != goal_) {
          rhs_[arc.tail] = best_successor_cost(arc.tail, nullptr);
        }
        update_vertex(arc.tail);
      }
      // u itself: without self-loops rhs(u) does not depend on g(u).
      update_vertex(u);
    }
  }
}

void DStarLite::rebase_start() {
  if (last_ == start_) return;
  km_ += heuristic(last_, start_);
  last_ = start_;
}

void DStarLite::repair() {
  if (!needs_repair_) return;
  rebase_start();
  compute_shortest_path();
  needs_repair_ = false;
}

void DStarLite::move_start(NodeIndex node) {
  assert(node < graph_->node_count());
  if (node == start_) return;
  // Stepping to the current best successor keeps the g values valid (the
  // paper moves without replanning); any other jump needs a repair first.
  NodeIndex best = kNoNode;
  const bool along_path = !needs_repair_ && start_ != goal_ &&
                          std::isfinite(best_successor_cost(start_, &best)) && best == node;
  start_ = node;
  if (!along_path) needs_repair_ = true;
}

void DStarLite::set_arc_cost(NodeIndex from, NodeIndex to, double cost) {
  if (!(cost >= 0.0)) throw std::invalid_argument("arc cost must be >= 0");
  if (from >= graph_->node_count() || to >= graph_->node_count()) {
    throw std::invalid_argument("D* Lite arc endpoint is not a node of the layout");
  }
  rebase_start();  // km must be current before keys are computed for the new costs
  bool found = false;
  const DStarLiteGraph& graph = *graph_;
  for (std::size_t i = graph.out_begin[from]; i < graph.out_begin[from + 1]; ++i) {
    const std::uint32_t k = graph.out_arcs[i];
    if (graph.arcs[k].head != to) continue;
    found = true;
    const double c_old = cost_[k];
    // Recorded once per departure from the base cost, for reset() to undo.
    if (c_old == graph.base_costs[k] && cost != c_old) changed_arcs_.push_back(k);
    cost_[k] = cost;
    if (from != goal_) {
      if (c_old > cost) rhs_[from] = std::min(rhs_[from], cost + g_[to]);
      else if (rhs_[from] == c_old + g_[to]) rhs_[from] = best_successor_cost(from, nullptr);
    }
    update_vertex(from);
  }
  if (!found) throw std::invalid_argument("no arc between the given nodes");
  needs_repair_ = true;
}

double DStarLite::arc_cost(NodeIndex from, NodeIndex to) const {
  double lowest = kUnreachable;
  const DStarLiteGraph& graph = *graph_;
  for (std::size_t i = graph.out_begin[from]; i < graph.out_begin[from + 1]; ++i) {
    const std::uint32_t k = graph.out_arcs[i];
    if (graph.arcs[k].head == to) lowest = std::min(lowest, cost_[k]);
  }
  return lowest;
}

NodeIndex DStarLite::next_hop() {
  repair();
  if (start_ == goal_) return kNoNode;
  NodeIndex best = kNoNode;
  return std::isfinite(best_successor_cost(start_, &best)) ? best : kNoNode;
}

double DStarLite::cost_to_goal() {
  repair();
  if (start_ == goal_) return 0.0;
  return best_successor_cost(start_, nullptr);
}

std::vector<NodeIndex> DStarLite::path() {
  repair();
  std::vector<NodeIndex> nodes{start_};
  for (NodeIndex n = start_; n != goal_;) {
    if (!std::isfinite(best_successor_cost(n, &n))) return {};
    nodes.push_back(n);
    // Positive costs make the greedy walk loop-free; zero-cost cycles would not.
    if (nodes.size() > graph_->node_count()) return {};
  }
  return nodes;
}

// --- open list -------------------------------------------------------------

void DStarLite::open_place(std::size_t i, NodeIndex n) {
  open_[i] = n;
  open_pos_[n] = static_cast<std::uint32_t>(i);
}

void DStarLite::sift_up(std::size_t i) {
  const NodeIndex n = open_[i];
  while (i > 0) {
    const std::size_t parent = (i - 1) / 2;
    if (!(key_[n] < key_[open_[parent]])) break;
    open_place(i, open_[parent]);
    i = parent;
  }
  open_place(i, n);
}

void DStarLite::sift_down(std::size_t i) {
  const NodeIndex n = open_[i];
  for (;;) {
    std::size_t child = 2 * i + 1;
    if (child >= open_.size()) break;
    if (child + 1 < open_.size() && key_[open_[child + 1]] < key_[open_[child]]) ++child;
    if (!(key_[open_[child]] < key_[n])) break;
    open_place(i, open_[child]);
    i = child;
  }
  open_place(i, n);
}

void DStarLite::open_insert(NodeIndex n, Key key) {
  assert(!open_contains(n));
  key_[n] = key;
  if (!is_touched_[n]) {
    is_touched_[n] = 1;
    touched_.push_back(n);
  }
  open_.push_back(n);
  open_pos_[n] = static_cast<std::uint32_t>(open_.size() - 1);
  sift_up(open_.size() - 1);
}

void DStarLite::open_update(NodeIndex n, Key key) {
  assert(open_contains(n));
  const bool lower = key < key_[n];
  key_[n] = key;
  if (lower) sift_up(open_pos_[n]);
  else sift_down(open_pos_[n]);
}

void DStarLite::open_remove(NodeIndex n) {
  assert(open_contains(n));
  const std::size_t i = open_pos_[n];
  open_pos_[n] = kNotOpen;
  const NodeIndex last = open_.back();
  open_.pop_back();
  if (i == open_.size()) return;
  open_place(i, last);
  sift_up(i);
  sift_down(open_pos_[last]);
}

}  // namespace agvsim
