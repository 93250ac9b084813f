#include "agvsim/core/safety_layer.hpp"

#include <algorithm>
#include <cassert>
#include <utility>

namespace agvsim {

namespace {
const std::vector<std::size_t> kNoZones;
}  // namespace

SafetyLayer::SafetyLayer(const Layout& layout, const std::vector<TrafficZone>& zones)
    : layout_(&layout),
      node_holder_(layout.node_count(), kFree),
      node_claimer_(layout.node_count(), kFree),
      aisle_traffic_(layout.aisle_count()),
      node_waiters_(layout.node_count()),
      aisle_waiters_(layout.aisle_count()) {
  if (zones.empty()) return;
  check_zones(layout, zones);
  node_zones_.resize(layout.node_count());
  aisle_zones_.resize(layout.aisle_count());
  for (std::size_t z = 0; z < zones.size(); ++z) {
    ZoneState state;
    state.rule = zones[z].rule;
    zones_.push_back(state);
    // A member named twice still counts once, so holding it is one hold.
    for (NodeIndex n : zones[z].nodes) {
      if (node_zones_[n].empty() || node_zones_[n].back() != z) node_zones_[n].push_back(z);
    }
    for (AisleIndex a : zones[z].aisles) {
      if (aisle_zones_[a].empty() || aisle_zones_[a].back() != z) aisle_zones_[a].push_back(z);
    }
  }
}

const std::vector<std::size_t>& SafetyLayer::zones_of_node(NodeIndex node) const {
  return node_zones_.empty() ? kNoZones : node_zones_[node];
}

const std::vector<std::size_t>& SafetyLayer::zones_of_aisle(AisleIndex aisle) const {
  return aisle_zones_.empty() ? kNoZones : aisle_zones_[aisle];
}

bool SafetyLayer::place(std::size_t agv, NodeIndex node) {
  if (node_holder_.at(node) != kFree) return false;
  node_holder_[node] = agv;
  // Placed inside a zone it is inside, whatever the rule and however many
  // are placed there: the zone starts occupied by them all, and nobody
  // else enters until they all left (docs/engine.md, "Safety layer").
  for (std::size_t z : zones_of_node(node)) enter_zone(z, agv, kNoAisle, 0);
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
  return zone_refusal(agv, from, arc);
}

std::optional<Refusal> SafetyLayer::zone_refusal(std::size_t agv, NodeIndex from, const Arc& arc) const {
  if (zones_.empty()) return std::nullopt;
  for (std::size_t z : zones_of_node(arc.to)) {
    if (auto refusal = zone_refuses(z, agv, from, arc)) return refusal;
  }
  for (std::size_t z : zones_of_aisle(arc.aisle)) {
    if (auto refusal = zone_refuses(z, agv, from, arc)) return refusal;
  }
  return std::nullopt;
}

std::optional<Refusal> SafetyLayer::zone_refuses(std::size_t zone, std::size_t agv, NodeIndex from,
                                                 const Arc& arc) const {
  const ZoneState& state = zones_[zone];
  if (state.inside.empty()) return std::nullopt;
  for (const auto& [user, holds] : state.inside) {
    if (user == agv) return std::nullopt;  // moving within its own zone
  }
  // The AGV that entered first is named: it has been inside longest.
  const Refusal refusal{state.inside.front().first, kNoNode, kNoAisle, zone};
  if (state.rule == ZoneRule::single_vehicle) return refusal;
  // same_direction, as openTCS's SameDirectionBlockModule: an AGV from
  // outside follows the AGVs inside only through the way they came in.
  // AGVs placed inside at the start came in by no way, so nobody follows
  // them until they all left (whichever way each leaves by, nobody meets it).
  if (state.entry_aisle == kNoAisle) return refusal;
  if (arc.aisle == state.entry_aisle && direction(from, arc.aisle) == state.entry_direction) return std::nullopt;
  return refusal;
}

void SafetyLayer::enter_zone(std::size_t zone, std::size_t agv, AisleIndex by_aisle, int direction) {
  ZoneState& state = zones_[zone];
  for (auto& [user, holds] : state.inside) {
    if (user == agv) {
      ++holds;
      return;
    }
  }
  state.inside.emplace_back(agv, 1);
  if (state.entry_aisle == kNoAisle && by_aisle != kNoAisle) {
    state.entry_aisle = by_aisle;
    state.entry_direction = direction;
  }
}

void SafetyLayer::leave_zone(std::size_t zone, std::size_t agv) {
  ZoneState& state = zones_[zone];
  const auto it = std::find_if(state.inside.begin(), state.inside.end(),
                               [agv](const std::pair<std::size_t, int>& u) { return u.first == agv; });
  assert(it != state.inside.end() && it->second > 0 && "only an AGV inside leaves a zone");
  if (it == state.inside.end()) return;
  if (--it->second > 0) return;
  state.inside.erase(it);
  if (state.inside.empty()) state.entry_aisle = kNoAisle;
  zone_woken_.insert(zone_woken_.end(), state.waiters.begin(), state.waiters.end());
  state.waiters.clear();
}

void SafetyLayer::begin_move(std::size_t agv, NodeIndex from, const Arc& arc) {
  assert(!check(agv, from, arc) && "begin_move needs a granted move");
  node_holder_[arc.to] = agv;
  if (node_claimer_[arc.to] == agv) node_claimer_[arc.to] = kFree;  // held now, no longer only kept
  auto& traffic = aisle_traffic_[arc.aisle];
  const int d = direction(from, arc.aisle);
  ++traffic.count[d];
  traffic.last_agv[d] = agv;
  if (zones_.empty()) return;
  // The zones it holds resources of, one hold per resource (node and aisle).
  for (std::size_t z : zones_of_node(arc.to)) enter_zone(z, agv, arc.aisle, d);
  for (std::size_t z : zones_of_aisle(arc.aisle)) enter_zone(z, agv, arc.aisle, d);
}

void SafetyLayer::end_move(std::size_t agv, NodeIndex from, const Arc& arc) {
  auto& traffic = aisle_traffic_[arc.aisle];
  const int d = direction(from, arc.aisle);
  assert(traffic.count[d] > 0);
  --traffic.count[d];
  if (traffic.count[d] == 0) traffic.last_agv[d] = kFree;
  for (std::size_t z : zones_of_aisle(arc.aisle)) leave_zone(z, agv);
}

void SafetyLayer::release_node(std::size_t agv, NodeIndex node) {
  assert(node_holder_.at(node) == agv && "only the holder releases a node");
  static_cast<void>(agv);
  node_holder_[node] = kFree;
  for (std::size_t z : zones_of_node(node)) leave_zone(z, agv);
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

std::vector<std::size_t> SafetyLayer::zone_users(std::size_t zone) const {
  std::vector<std::size_t> users;
  for (const auto& [user, holds] : zones_.at(zone).inside) users.push_back(user);
  return users;
}

void SafetyLayer::wait_for_zone(std::size_t agv, std::size_t zone) {
  auto& w = zones_.at(zone).waiters;
  if (std::find(w.begin(), w.end(), agv) == w.end()) w.push_back(agv);
}

void SafetyLayer::wait_for(std::size_t agv, const Refusal& refusal) {
  if (refusal.zone != kNoZone) wait_for_zone(agv, refusal.zone);
  else if (refusal.aisle != kNoAisle) wait_for_aisle(agv, refusal.aisle);
  else wait_for_node(agv, refusal.node);
}

std::vector<std::size_t> SafetyLayer::take_zone_waiters() { return std::exchange(zone_woken_, {}); }

std::vector<std::size_t> SafetyLayer::take_node_waiters(NodeIndex node) {
  return std::exchange(node_waiters_.at(node), {});
}

std::vector<std::size_t> SafetyLayer::take_aisle_waiters(AisleIndex aisle) {
  return std::exchange(aisle_waiters_.at(aisle), {});
}

}  // namespace agvsim
