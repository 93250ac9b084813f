#include "trace_check_zones.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace agvsim::trace_check {
namespace {

// Each zone once per node (or aisle), however often the zone names it.
template <typename Members>
void add_members(std::vector<std::vector<std::uint32_t>>& lists, const Members& members, std::uint32_t zone) {
  for (const auto k : members) {
    std::vector<std::uint32_t>& list = lists.at(k);
    if (list.empty() || list.back() != zone) list.push_back(zone);
  }
}

bool contains(std::span<const std::uint32_t> zones, std::uint32_t zone) {
  return std::find(zones.begin(), zones.end(), zone) != zones.end();
}

}  // namespace

std::span<const std::uint32_t> ZoneSweep::ZonesBy::of(std::uint32_t k) const {
  if (first.empty() || k >= first.size() - 1) return {};  // kNoNode, kNoAisle, or no zones at all
  return {zones.data() + first[k], zones.data() + first[k + 1]};
}

ZoneSweep::ZoneSweep(const Layout& layout, const std::vector<TrafficZone>& zones) : inside_(zones.size()) {
  if (zones.empty()) return;
  std::vector<std::vector<std::uint32_t>> node_lists(layout.node_count()), aisle_lists(layout.aisle_count());
  for (std::uint32_t z = 0; z < zones.size(); ++z) {
    zones_.push_back({zones[z].id, zones[z].rule});
    add_members(node_lists, zones[z].nodes, z);
    add_members(aisle_lists, zones[z].aisles, z);
  }
  const auto flatten = [](const std::vector<std::vector<std::uint32_t>>& lists, ZonesBy& by) {
    by.first.push_back(0);
    for (const auto& list : lists) {
      by.zones.insert(by.zones.end(), list.begin(), list.end());
      by.first.push_back(static_cast<std::uint32_t>(by.zones.size()));
    }
  };
  flatten(node_lists, by_node_);
  flatten(aisle_lists, by_aisle_);
}

bool ZoneSweep::in(const Where& w, std::uint32_t zone) const {
  return contains(by_node_.of(w.node), zone) || contains(by_aisle_.of(w.aisle), zone);
}

void ZoneSweep::leave(std::uint32_t zone, std::size_t agv) {
  std::erase_if(inside_[zone], [agv](const Inside& x) { return x.agv == agv; });
}

void ZoneSweep::on_move(const TraceEvent& e, int direction, std::uint64_t seq) {
  if (zones_.empty()) return;
  const bool depart = e.kind == TraceKind::depart;
  const Where now = depart ? Where{e.to_node, e.aisle} : Where{e.node, kNoAisle};
  if (e.agv >= where_.size()) where_.resize(e.agv + 1);
  const Where was = where_[e.agv];
  for (const auto& zones : {by_node_.of(was.node), by_aisle_.of(was.aisle)}) {
    for (std::uint32_t z : zones) {
      if (!in(now, z)) leave(z, e.agv);
    }
  }
  const Inside who{e.agv, seq, depart ? e.aisle : kNoAisle, depart ? direction : 0};
  const auto enter = [&](std::uint32_t z) {
    if (in(was, z)) return;  // moving within it: still the first way in
    inside_[z].push_back(who);
    entries_.push_back({z, who, e.time_s});
  };
  const auto node_zones = by_node_.of(now.node);
  for (std::uint32_t z : node_zones) enter(z);
  for (std::uint32_t z : by_aisle_.of(now.aisle)) {
    if (!contains(node_zones, z)) enter(z);
  }
  where_[e.agv] = now;
}

void ZoneSweep::end_instant(Findings& out) {
  for (const Entry& entry : entries_) {
    if (entry.who.entry_aisle == kNoAisle) continue;  // placed there
    const Zone& zone = zones_[entry.zone];
    for (const Inside& other : inside_[entry.zone]) {
      if (other.agv == entry.who.agv || other.seq >= entry.who.seq) continue;
      const bool same_way =
          other.entry_aisle == entry.who.entry_aisle && other.entry_direction == entry.who.entry_direction;
      if (zone.rule == ZoneRule::same_direction && (other.entry_aisle == kNoAisle || same_way)) continue;
      out.push_back({{entry.time_s, other.agv, entry.who.agv,
                      fmt::format("AGV {} enters {} zone '{}' at {:.3f} s while AGV {} is inside{}",
                                  entry.who.agv + 1, to_string(zone.rule), zone.id, entry.time_s, other.agv + 1,
                                  zone.rule == ZoneRule::same_direction ? " having entered another way" : "")},
                     FindingKind::zone, entry.zone});
    }
  }
  entries_.clear();
}

}  // namespace agvsim::trace_check
