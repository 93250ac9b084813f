#include "agvsim/core/rack_stock.hpp"

#include <cassert>
#include <fmt/format.h>

namespace agvsim {

RackStock::RackStock(const Layout& layout, const RackStockConfig& config) : enabled_(config.enabled) {
  if (!enabled_) return;
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    if (layout.node(n).kind != NodeKind::rack) continue;
    const auto it = config.slots.find(n);
    const SlotStock s = it != config.slots.end()
                            ? it->second
                            : SlotStock{config.default_capacity, config.default_fill};
    assert(s.capacity >= 0 && s.fill >= 0 && s.fill <= s.capacity);
    slots_.emplace(n, Slot{s.capacity, s.fill, 0, 0});
  }
}

bool RackStock::tracks(NodeIndex node) const { return slots_.contains(node); }
int RackStock::fill(NodeIndex node) const { return tracks(node) ? slots_.at(node).fill : 0; }
int RackStock::capacity(NodeIndex node) const { return tracks(node) ? slots_.at(node).capacity : 0; }

int RackStock::pickable(NodeIndex node) const {
  const Slot& s = slots_.at(node);
  return s.fill - s.promised_out;
}

int RackStock::room(NodeIndex node) const {
  const Slot& s = slots_.at(node);
  return s.capacity - s.fill - s.promised_in;
}

std::optional<NodeIndex> RackStock::choose_pickup(const std::vector<NodeIndex>& candidates,
                                                  const Layout& layout, std::string& why) const {
  for (NodeIndex c : candidates) {
    if (!tracks(c) || pickable(c) > 0) return c;
  }
  const NodeIndex first = candidates.front();
  why = fmt::format("pick from empty rack slot {} ({} of {} units, {} already promised)",
                    layout.node(first).id, fill(first), capacity(first),
                    slots_.at(first).promised_out);
  return std::nullopt;
}

std::optional<NodeIndex> RackStock::choose_dropoff(const std::vector<NodeIndex>& candidates,
                                                   const Layout& layout, std::string& why) const {
  for (NodeIndex c : candidates) {
    if (!tracks(c) || room(c) > 0) return c;
  }
  const NodeIndex first = candidates.front();
  why = fmt::format("delivery to full rack slot {} ({} of {} units, {} already on the way)",
                    layout.node(first).id, fill(first), capacity(first),
                    slots_.at(first).promised_in);
  return std::nullopt;
}

void RackStock::promise_pick(NodeIndex node) {
  if (!tracks(node)) return;
  assert(pickable(node) > 0);
  ++slots_.at(node).promised_out;
}

void RackStock::promise_drop(NodeIndex node) {
  if (!tracks(node)) return;
  assert(room(node) > 0);
  ++slots_.at(node).promised_in;
}

void RackStock::pick(NodeIndex node) {
  if (!tracks(node)) return;
  Slot& s = slots_.at(node);
  assert(s.promised_out > 0 && s.fill > 0);
  --s.promised_out;
  --s.fill;
}

void RackStock::drop(NodeIndex node) {
  if (!tracks(node)) return;
  Slot& s = slots_.at(node);
  assert(s.promised_in > 0 && s.fill < s.capacity);
  --s.promised_in;
  ++s.fill;
}

}  // namespace agvsim
