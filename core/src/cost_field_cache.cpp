// Reverse Dijkstra with early stopping and the LRU cache of its fields; see
// cost_field_cache.hpp for the reference and why the values are exact.
#include "agvsim/core/cost_field_cache.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

ReverseCostSearch::ReverseCostSearch(const Layout& layout)
    : layout_(&layout),
      in_begin_(layout.node_count() + 1, 0),
      cost_(layout.node_count(), kUnreachable),
      reached_stamp_(layout.node_count(), 0),
      settled_stamp_(layout.node_count(), 0),
      heap_pos_(layout.node_count(), 0) {
  // The slots as ArcCosts numbers them (shortest_path.hpp: arc_slot).
  const auto for_each_arc = [&](auto&& visit) {
    for (AisleIndex a = 0; a < layout.aisle_count(); ++a) {
      const Aisle& aisle = layout.aisle(a);
      visit(aisle.from, aisle.to, ArcSlot{2 * a});
      if (aisle.direction == AisleDirection::both) visit(aisle.to, aisle.from, ArcSlot{2 * a + 1});
    }
  };
  for_each_arc([&](NodeIndex, NodeIndex head, ArcSlot) { ++in_begin_[head + 1]; });
  for (std::size_t n = 0; n < layout.node_count(); ++n) in_begin_[n + 1] += in_begin_[n];
  in_tail_.resize(in_begin_.back());
  in_slot_.resize(in_begin_.back());
  std::vector<std::size_t> fill(in_begin_.begin(), in_begin_.end() - 1);
  for_each_arc([&](NodeIndex tail, NodeIndex head, ArcSlot slot) {
    in_tail_[fill[head]] = tail;
    in_slot_[fill[head]++] = slot;
  });
}

void ReverseCostSearch::start(std::span<const NodeIndex> targets, const ArcCosts& costs) {
  assert(costs.slot_count() == 2 * layout_->aisle_count());
  if (++stamp_ == 0) {  // wrapped: old marks would read as current
    std::ranges::fill(reached_stamp_, 0U);
    std::ranges::fill(settled_stamp_, 0U);
    stamp_ = 1;
  }
  costs_ = &costs;
  heap_.clear();
  settled_ = 0;
  for (const NodeIndex t : targets) relax(t, 0.0);
}

void ReverseCostSearch::relax(NodeIndex node, double cost) {
  if (reached_stamp_[node] == stamp_) {
    if (!(cost < cost_[node])) return;
    cost_[node] = cost;  // still open: only settled nodes are never relaxed again
    heap_[heap_pos_[node]].cost = cost;
    sift_up(heap_pos_[node]);
    return;
  }
  reached_stamp_[node] = stamp_;
  cost_[node] = cost;
  heap_.push_back({cost, node});
  sift_up(heap_.size() - 1);
}

void ReverseCostSearch::sift_up(std::size_t i) {
  const Open moving = heap_[i];
  while (i > 0) {
    const std::size_t parent = (i - 1) / 2;
    if (!moving.before(heap_[parent])) break;
    heap_[i] = heap_[parent];
    heap_pos_[heap_[i].node] = static_cast<std::uint32_t>(i);
    i = parent;
  }
  heap_[i] = moving;
  heap_pos_[moving.node] = static_cast<std::uint32_t>(i);
}

void ReverseCostSearch::sift_down(std::size_t i) {
  const Open moving = heap_[i];
  for (;;) {
    std::size_t child = 2 * i + 1;
    if (child >= heap_.size()) break;
    if (child + 1 < heap_.size() && heap_[child + 1].before(heap_[child])) ++child;
    if (!heap_[child].before(moving)) break;
    heap_[i] = heap_[child];
    heap_pos_[heap_[i].node] = static_cast<std::uint32_t>(i);
    i = child;
  }
  heap_[i] = moving;
  heap_pos_[moving.node] = static_cast<std::uint32_t>(i);
}

std::optional<SettledNode> ReverseCostSearch::next() {
  if (heap_.empty()) return std::nullopt;
  const auto [cost, node] = heap_.front();
  heap_.front() = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) sift_down(0);
  settled_stamp_[node] = stamp_;
  ++settled_;
  for (std::size_t i = in_begin_[node]; i < in_begin_[node + 1]; ++i) {
    const NodeIndex tail = in_tail_[i];
    if (settled_stamp_[tail] == stamp_) continue;
    // The cost of driving tail -> node, then on to the target: the sum
    // Boost's reverse search forms, in the same order.
    const double via = cost + (*costs_)[in_slot_[i]];
    if (via < kUnreachable) relax(tail, via);
  }
  return SettledNode{node, cost};
}

void ReverseCostSearch::finish_into(std::vector<double>& field) {
  while (next()) {
  }
  field.assign(layout_->node_count(), kUnreachable);
  for (NodeIndex n = 0; n < layout_->node_count(); ++n) field[n] = settled_cost(n);
}

bool CostFieldCache::TargetsLess::operator()(std::span<const NodeIndex> a,
                                             std::span<const NodeIndex> b) const {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end());
}

CostFieldCache::CostFieldCache(const Layout& layout, ArcCosts costs, CostFieldCacheConfig config)
    : costs_(std::move(costs)),
      search_(layout),
      field_bytes_(std::max<std::size_t>(1, layout.node_count()) * sizeof(double)),
      max_fields_(std::max<std::size_t>(1, config.max_bytes / field_bytes_)) {}

std::span<const NodeIndex> CostFieldCache::normalised(std::span<const NodeIndex> targets) {
  if (targets.size() <= 1) return targets;
  scratch_targets_.assign(targets.begin(), targets.end());
  std::ranges::sort(scratch_targets_);
  scratch_targets_.erase(std::unique(scratch_targets_.begin(), scratch_targets_.end()), scratch_targets_.end());
  return scratch_targets_;
}

const std::vector<double>* CostFieldCache::find(std::span<const NodeIndex> targets) {
  const auto it = index_.find(normalised(targets));
  if (it == index_.end()) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second);
  return &it->second->field;
}

const std::vector<double>& CostFieldCache::field(std::span<const NodeIndex> targets) {
  if (const std::vector<double>* kept = find(targets)) return *kept;
  const std::span<const NodeIndex> key = normalised(targets);
  Entry entry;
  if (index_.size() >= max_fields_) {
    // Reuse the least recently used field's storage for the new one.
    entry = std::move(lru_.back());
    lru_.pop_back();
    index_.erase(entry.targets);
  }
  entry.targets.assign(key.begin(), key.end());
  search_.start(entry.targets, costs_);
  search_.finish_into(entry.field);
  ++computed_;
  lru_.push_front(std::move(entry));
  index_.emplace(lru_.front().targets, lru_.begin());
  assert(index_.size() <= max_fields_);
  return lru_.front().field;
}

}  // namespace agvsim
