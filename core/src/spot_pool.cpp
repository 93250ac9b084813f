#include "spot_pool.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

SpotPool::SpotPool(std::vector<NodeIndex> spots) : spots_(std::move(spots)), holders_(spots_.size()) {
  assert(std::none_of(spots_.begin(), spots_.end(), [](NodeIndex n) { return n == kNoNode; }));
}

bool SpotPool::contains(NodeIndex node) const {
  return std::find(spots_.begin(), spots_.end(), node) != spots_.end();
}

std::size_t SpotPool::index_of(NodeIndex node) const {
  const auto it = std::find(spots_.begin(), spots_.end(), node);
  assert(it != spots_.end() && "not a spot of this pool");
  return static_cast<std::size_t>(it - spots_.begin());
}

std::optional<std::size_t> SpotPool::holder(NodeIndex node) const {
  const auto it = std::find(spots_.begin(), spots_.end(), node);
  if (it == spots_.end()) return std::nullopt;
  return holders_[static_cast<std::size_t>(it - spots_.begin())];
}

void SpotPool::claim(NodeIndex node, std::size_t agv) { holders_[index_of(node)] = agv; }

void SpotPool::release(NodeIndex node) { holders_[index_of(node)].reset(); }

std::size_t SpotPool::held_count() const {
  return static_cast<std::size_t>(
      std::count_if(holders_.begin(), holders_.end(), [](const auto& h) { return h.has_value(); }));
}

std::optional<std::size_t> SpotPool::dequeue() {
  if (queue_.empty()) return std::nullopt;
  const std::size_t agv = queue_.front();
  queue_.pop_front();
  return agv;
}

}  // namespace agvsim
