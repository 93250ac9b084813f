#include "agvsim/core/safety_layer.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

SafetyLayer::SafetyLayer(const Layout& layout)
    : layout_(&layout),
      node_holder_(layout.node_count(), kFree),
      node_claimer_(layout.node_count(), kFree),
      aisle_traffic_(layout.aisle_count()),
      node_waiters_(layout.node_count()),
      aisle_waiters_(layout.aisle_count()) {}

bool SafetyLayer::place(std::size_t agv, NodeIndex node) {
  if (node_holder_.at(node) != kFree) return false;
  node_holder_[node] = agv;
  return true;
}

int SafetyLayer::direction(NodeIndex from, AisleIndex aisle) const {
  return layout_->aisle(aisle).from == from ? 0 : 1;
}

std::optional<Refusal> SafetyLayer::check(std::size_t agv, NodeIndex from, const Arc& arc) const {
  const std::size_t h = node_holder_.at(arc.to);
  if (h != kFree && h != agv) return Refusal{h, arc.to, kNoAisle};
  const std::size_t c = node_claimer_[arc.to];
  if (h == kFree && c != kFree && c != agv) return Refusal{c, arc.to, kNoAisle};
  const Aisle& aisle = layout_->aisle(arc.aisle);
  if (aisle.lanes <= 1) {
    const auto& traffic = aisle_traffic_[arc.aisle];
    const int opposite = 1 - direction(from, arc.aisle);
    if (traffic.count[opposite] > 0) {
      return Refusal{traffic.last_agv[opposite], kNoNode, arc.aisle};
    }
  }
  return std::nullopt;
}

void SafetyLayer::begin_move(std::size_t agv, NodeIndex from, const Arc& arc) {
  assert(!check(agv, from, arc) && "begin_move needs a granted move");
  node_holder_[arc.to] = agv;
  if (node_claimer_[arc.to] == agv) node_claimer_[arc.to] = kFree;  // held now, no longer only kept
  auto& traffic = aisle_traffic_[arc.aisle];
  const int d = direction(from, arc.aisle);
  ++traffic.count[d];
  traffic.last_agv[d] = agv;
}

void SafetyLayer::end_move(std::size_t agv, NodeIndex from, const Arc& arc) {
  auto& traffic = aisle_traffic_[arc.aisle];
  const int d = direction(from, arc.aisle);
  assert(traffic.count[d] > 0);
  --traffic.count[d];
  if (traffic.count[d] == 0) traffic.last_agv[d] = kFree;
  static_cast<void>(agv);
}

void SafetyLayer::release_node(std::size_t agv, NodeIndex node) {
  assert(node_holder_.at(node) == agv && "only the holder releases a node");
  static_cast<void>(agv);
  node_holder_[node] = kFree;
}

bool SafetyLayer::claim(std::size_t agv, NodeIndex node) {
  std::size_t& c = node_claimer_.at(node);
  if (c != kFree && c != agv) return false;
  c = agv;
  return true;
}

bool SafetyLayer::release_claim(std::size_t agv, NodeIndex node) {
  std::size_t& c = node_claimer_.at(node);
  if (c != agv) return false;
  c = kFree;
  return true;
}

std::optional<std::size_t> SafetyLayer::claimer(NodeIndex node) const {
  const std::size_t c = node_claimer_.at(node);
  if (c == kFree) return std::nullopt;
  return c;
}

std::optional<std::size_t> SafetyLayer::holder(NodeIndex node) const {
  const std::size_t h = node_holder_.at(node);
  if (h == kFree) return std::nullopt;
  return h;
}

std::size_t SafetyLayer::aisle_users(AisleIndex aisle) const {
  const auto& t = aisle_traffic_.at(aisle);
  return static_cast<std::size_t>(t.count[0] + t.count[1]);
}

void SafetyLayer::wait_for_node(std::size_t agv, NodeIndex node) {
  auto& w = node_waiters_.at(node);
  if (std::find(w.begin(), w.end(), agv) == w.end()) w.push_back(agv);
}

void SafetyLayer::wait_for_aisle(std::size_t agv, AisleIndex aisle) {
  auto& w = aisle_waiters_.at(aisle);
  if (std::find(w.begin(), w.end(), agv) == w.end()) w.push_back(agv);
}

std::vector<std::size_t> SafetyLayer::take_node_waiters(NodeIndex node) {
  return std::exchange(node_waiters_.at(node), {});
}

std::vector<std::size_t> SafetyLayer::take_aisle_waiters(AisleIndex aisle) {
  return std::exchange(aisle_waiters_.at(aisle), {});
}

}  // namespace agvsim
