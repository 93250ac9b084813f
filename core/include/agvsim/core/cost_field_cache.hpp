// Reverse cost fields: the cost of the cheapest route from every node to the
// nearest of a set of targets, under one tabulated cost per arc (metres for
// dispatch and parking, joules for the lower bounds).
//
// Reverse Dijkstra (E. W. Dijkstra, "A note on two problems in connexion with
// graphs", Numerische Mathematik 1, 1959) from the targets against the arcs,
// on a compressed in-arc table built once per layout.
//
// Why every answer is bit-identical to RoutePlanner::costs_to (Boost's
// reverse Dijkstra), however the search is cut short or which targets it
// starts from: with costs >= 0, fl(d + c) >= d, so the values any Dijkstra
// settles are the one solution of d[t] = 0, d[v] = min over arcs v -> u of
// fl(c + d[u]) (settling order among equal values changes nothing), a node is
// final once settled, and since fl(x + c) is monotone in x the field of a
// target set is the minimum of the fields of its targets, bit for bit. So a
// search that stops at the first node it wants, or one multi-source search
// for an alias set, returns what the full per-target tables held.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <cstddef>
#include <cstdint>
#include <list>
#include <map>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace agvsim {

// A node the search has settled and its final cost to the nearest target.
struct SettledNode {
  NodeIndex node = kNoNode;
  double cost = kUnreachable;
};

// One reverse search at a time, settled node by node, so a caller can stop
// as soon as it has what it needs. Buffers are reused between searches:
// starting one costs O(targets), not O(nodes).
class ReverseCostSearch {
 public:
  // Keeps a reference: the layout must outlive this and stay unchanged.
  explicit ReverseCostSearch(const Layout& layout);

  // Starts a search to the nearest of `targets` (cost 0 each) under `costs`,
  // which must stay alive while it runs; a previous search is forgotten.
  void start(std::span<const NodeIndex> targets, const ArcCosts& costs);
  // The next node in order of cost; nullopt when every reachable node is settled.
  std::optional<SettledNode> next();
  // Final cost of a node already settled by next(); kUnreachable otherwise.
  double settled_cost(NodeIndex node) const {
    return settled_stamp_[node] == stamp_ ? cost_[node] : kUnreachable;
  }
  // Settles everything and writes the whole field (kUnreachable where no
  // target is reachable) into `field`, resized to the node count.
  void finish_into(std::vector<double>& field);
  // Nodes settled by the search running (for tests and benchmarks).
  std::size_t settled_count() const { return settled_; }

 private:
  void relax(NodeIndex node, double cost);
  // The open list: a binary min-heap of nodes on (cost, node), each node in
  // it once, its place in heap_pos_, lowered in place when a cheaper way is
  // found. Settles in the order a heap of (cost, node) pairs with lazy
  // deletion did (the cheapest, the lower node among equal costs), without
  // the stale entries that heap kept and popped.
  struct Open {
    double cost;
    NodeIndex node;
    // The cheapest first, the lower node among equal costs.
    bool before(const Open& o) const { return cost < o.cost || (cost == o.cost && node < o.node); }
  };
  void sift_up(std::size_t i);
  void sift_down(std::size_t i);

  const Layout* layout_;
  const ArcCosts* costs_ = nullptr;
  // Arcs into node n: in_tail_[i], in_slot_[i] for i in [in_begin_[n], in_begin_[n + 1]).
  std::vector<std::size_t> in_begin_;
  std::vector<NodeIndex> in_tail_;
  std::vector<ArcSlot> in_slot_;
  // Per node, valid where the stamp equals stamp_.
  std::vector<double> cost_;
  std::vector<std::uint32_t> reached_stamp_;
  std::vector<std::uint32_t> settled_stamp_;
  std::vector<Open> heap_;                // costs inline: no lookup per comparison
  std::vector<std::uint32_t> heap_pos_;  // by node, valid while it is in heap_
  std::uint32_t stamp_ = 0;
  std::size_t settled_ = 0;
};

struct CostFieldCacheConfig {
  // Memory the kept fields may take at most (8 bytes per node and field).
  // 64 MiB holds about 16,000 fields of the paper warehouse (520 nodes),
  // 1,480 of a 300-AGV generated layout (5,654 nodes) and 448 of a 1,000-AGV
  // one (18,729 nodes): every park spot, charger and door of a shift, while
  // a fleet's n^2 tables (one per pickup, kept for the run) no longer fit.
  // At least one field is always kept.
  std::size_t max_bytes = std::size_t{64} << 20;
};

// Full reverse fields by target set, computed on first use and kept until
// the least recently used one must make room for a new one.
class CostFieldCache {
 public:
  // Keeps a reference to the layout, which must outlive this; owns the costs.
  CostFieldCache(const Layout& layout, ArcCosts costs, CostFieldCacheConfig config = {});
  CostFieldCache(const CostFieldCache&) = delete;
  CostFieldCache& operator=(const CostFieldCache&) = delete;

  // Cost from every node to the nearest of `targets` (in any order, repeats
  // allowed). The reference is valid until the next call that may compute a field.
  const std::vector<double>& field(std::span<const NodeIndex> targets);
  // Cost from `from` to `to`; kUnreachable when there is no route.
  double cost(NodeIndex from, NodeIndex to) { return field(std::span<const NodeIndex>(&to, 1))[from]; }
  // The field of `targets` when it is kept (and marked as used), else null.
  const std::vector<double>* find(std::span<const NodeIndex> targets);

  // The cache's own search, for searches that stop early (and keep nothing).
  ReverseCostSearch& search() { return search_; }
  const ArcCosts& costs() const { return costs_; }

  std::size_t max_fields() const { return max_fields_; }
  std::size_t field_count() const { return index_.size(); }
  std::size_t bytes() const { return index_.size() * field_bytes_; }
  std::size_t fields_computed() const { return computed_; }

 private:
  // Lexicographic order on node lists, so a span finds its key without a copy.
  struct TargetsLess {
    using is_transparent = void;
    bool operator()(std::span<const NodeIndex> a, std::span<const NodeIndex> b) const;
  };
  struct Entry {
    std::vector<NodeIndex> targets;  // sorted, no repeats
    std::vector<double> field;
  };
  using Lru = std::list<Entry>;  // most recently used first
  std::span<const NodeIndex> normalised(std::span<const NodeIndex> targets);

  ArcCosts costs_;
  ReverseCostSearch search_;
  std::size_t field_bytes_ = 0;
  std::size_t max_fields_ = 1;
  Lru lru_;
  std::map<std::vector<NodeIndex>, Lru::iterator, TargetsLess> index_;
  std::vector<NodeIndex> scratch_targets_;
  std::size_t computed_ = 0;
};

}  // namespace agvsim
