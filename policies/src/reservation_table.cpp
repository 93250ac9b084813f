// Reservation table (Silver 2005) with safe intervals (Phillips & Likhachev 2011).
#include "agvsim/policies/reservation_table.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {
namespace {

std::optional<Reservation> first_overlap(std::span<const Reservation> list, std::size_t agv,
                                         TimeInterval during) {
  for (const Reservation& r : list) {
    if (r.during.begin_s >= during.end_s) break;  // sorted by begin: the rest start later
    if (r.agv != agv && r.during.overlaps(during)) return r;
  }
  return std::nullopt;
}

void insert_sorted(std::vector<Reservation>& list, Reservation r) {
  const auto at = std::upper_bound(
      list.begin(), list.end(), r.during.begin_s,
      [](double begin_s, const Reservation& x) { return begin_s < x.during.begin_s; });
  list.insert(at, r);
}

// Cuts the AGV's reservations at from_s: later ones go, straddling ones end there.
void cut_from(std::vector<Reservation>& list, std::size_t agv, double from_s) {
  for (Reservation& r : list) {
    if (r.agv == agv && r.during.end_s > from_s) r.during.end_s = std::max(r.during.begin_s, from_s);
  }
  std::erase_if(list, [agv](const Reservation& r) { return r.agv == agv && r.during.empty(); });
}

template <typename Index>
void sort_unique(std::vector<Index>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

}  // namespace

ReservationTable::ReservationTable(const Layout& layout)
    : layout_(&layout),
      nodes_(layout.node_count()),
      aisle_ways_(2 * layout.aisle_count()) {}

std::size_t ReservationTable::way(AisleIndex aisle, NodeIndex from) const {
  const Aisle& a = layout_->aisle(aisle);
  assert((from == a.from || from == a.to) && "the aisle must start at `from`");
  return a.from == from ? 0 : 1;
}

std::vector<Reservation>& ReservationTable::passages(AisleIndex aisle, std::size_t way_index) {
  return aisle_ways_.at(2 * static_cast<std::size_t>(aisle) + way_index);
}

bool ReservationTable::is_one_lane(AisleIndex aisle) const {
  return layout_->aisle(aisle).lanes <= 1;
}

void ReservationTable::note_owner(std::size_t agv, NodeIndex node, AisleIndex aisle) {
  if (agv >= owned_nodes_.size()) {
    owned_nodes_.resize(agv + 1);
    owned_aisles_.resize(agv + 1);
  }
  if (node != kNoNode) owned_nodes_[agv].push_back(node);
  if (aisle != kNoAisle) owned_aisles_[agv].push_back(aisle);
}

bool ReservationTable::reserve_node(std::size_t agv, NodeIndex node, TimeInterval during) {
  if (during.empty()) return true;
  if (node_conflict(agv, node, during)) return false;
  insert_sorted(nodes_.at(node), Reservation{during, agv});
  note_owner(agv, node, kNoAisle);
  return true;
}

bool ReservationTable::reserve_aisle(std::size_t agv, AisleIndex aisle, NodeIndex from,
                                     TimeInterval during) {
  if (during.empty() || !is_one_lane(aisle)) return true;
  if (aisle_conflict(agv, aisle, from, during)) return false;
  insert_sorted(passages(aisle, way(aisle, from)), Reservation{during, agv});
  note_owner(agv, kNoNode, aisle);
  return true;
}

void ReservationTable::reserve_standing(std::size_t agv, NodeIndex node, TimeInterval during) {
  if (during.empty()) return;
  insert_sorted(nodes_.at(node), Reservation{during, agv});
  note_owner(agv, node, kNoAisle);
}

std::optional<Reservation> ReservationTable::node_conflict(std::size_t agv, NodeIndex node,
                                                           TimeInterval during) const {
  if (during.empty()) return std::nullopt;
  return first_overlap(nodes_.at(node), agv, during);
}

std::optional<Reservation> ReservationTable::aisle_conflict(std::size_t agv, AisleIndex aisle,
                                                            NodeIndex from,
                                                            TimeInterval during) const {
  if (during.empty() || !is_one_lane(aisle)) return std::nullopt;
  const std::size_t opposite = 1 - way(aisle, from);
  return first_overlap(aisle_ways_.at(2 * static_cast<std::size_t>(aisle) + opposite), agv,
                       during);
}

std::vector<TimeInterval> ReservationTable::safe_intervals(NodeIndex node, double from_s,
                                                           std::size_t agv) const {
  std::vector<TimeInterval> gaps;
  safe_intervals(node, from_s, agv, gaps);
  return gaps;
}

void ReservationTable::safe_intervals(NodeIndex node, double from_s, std::size_t agv,
                                      std::vector<TimeInterval>& gaps) const {
  gaps.clear();
  double free_from = from_s;  // everything before has been accounted for
  for (const Reservation& r : nodes_.at(node)) {
    if (r.agv == agv || r.during.end_s <= free_from) continue;
    // Sorted by begin, so once free_from is past a begin the gap is closed;
    // another AGV's reservation may still stretch further (own ones may overlap).
    if (r.during.begin_s > free_from) gaps.push_back({free_from, r.during.begin_s});
    free_from = r.during.end_s;
    if (free_from == kForever_s) return;
  }
  gaps.push_back({free_from, kForever_s});
}

TimeInterval ReservationTable::standing_interval(NodeIndex node, double t_s,
                                                std::size_t agv) const {
  for (const Reservation& r : nodes_.at(node)) {
    if (r.agv != agv && r.during.begin_s > t_s) return {t_s, r.during.begin_s};
  }
  return {t_s, kForever_s};
}

void ReservationTable::release(std::size_t agv) { release_from(agv, -kForever_s); }

void ReservationTable::release_from(std::size_t agv, double from_s) {
  if (agv >= owned_nodes_.size()) return;
  sort_unique(owned_nodes_[agv]);
  sort_unique(owned_aisles_[agv]);
  for (NodeIndex n : owned_nodes_[agv]) cut_from(nodes_[n], agv, from_s);
  for (AisleIndex a : owned_aisles_[agv]) {
    cut_from(passages(a, 0), agv, from_s);
    cut_from(passages(a, 1), agv, from_s);
  }
  const auto still_owns_node = [&](NodeIndex n) {
    return std::any_of(nodes_[n].begin(), nodes_[n].end(),
                       [agv](const Reservation& r) { return r.agv == agv; });
  };
  const auto still_owns_aisle = [&](AisleIndex a) {
    const auto mine = [agv](const Reservation& r) { return r.agv == agv; };
    return std::any_of(passages(a, 0).begin(), passages(a, 0).end(), mine) ||
           std::any_of(passages(a, 1).begin(), passages(a, 1).end(), mine);
  };
  std::erase_if(owned_nodes_[agv], [&](NodeIndex n) { return !still_owns_node(n); });
  std::erase_if(owned_aisles_[agv], [&](AisleIndex a) { return !still_owns_aisle(a); });
}

void ReservationTable::forget_before(double t_s) {
  const auto ended = [t_s](const Reservation& r) { return r.during.end_s <= t_s; };
  for (auto& list : nodes_) std::erase_if(list, ended);
  for (auto& list : aisle_ways_) std::erase_if(list, ended);
}

std::span<const Reservation> ReservationTable::node_reservations(NodeIndex node) const {
  return nodes_.at(node);
}

std::span<const Reservation> ReservationTable::aisle_passages(AisleIndex aisle,
                                                              NodeIndex from) const {
  return aisle_ways_.at(2 * static_cast<std::size_t>(aisle) + way(aisle, from));
}

std::size_t ReservationTable::reservation_count() const {
  std::size_t count = 0;
  for (const auto& list : nodes_) count += list.size();
  for (const auto& list : aisle_ways_) count += list.size();
  return count;
}

}  // namespace agvsim
