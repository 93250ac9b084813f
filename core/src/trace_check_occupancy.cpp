#include "trace_check_occupancy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>

namespace agvsim::trace_check {

OccupancySweep::OccupancySweep(const Layout& layout)
    : layout_(layout),
      one_lane_(layout.aisle_count(), 0),
      at_node_(layout.node_count(), kNoAgv),
      on_aisle_(layout.aisle_count(), kNoAgv) {
  // Wider aisles let AGVs pass each other, so their drives are not tracked.
  for (AisleIndex a = 0; a < layout.aisle_count(); ++a) one_lane_[a] = layout.aisle(a).lanes > 1 ? 0 : 1;
}

int OccupancySweep::direction(const TraceEvent& depart) const {
  return layout_.aisle(depart.aisle).from == depart.node ? 0 : 1;
}

OccupancySweep::Track& OccupancySweep::track(std::size_t agv) {
  if (agv >= tracks_.size()) tracks_.resize(agv + 1);
  return tracks_[agv];
}

std::size_t& OccupancySweep::head(Place place, std::uint32_t index) {
  assert(place != Place::none);
  return place == Place::node ? at_node_[index] : on_aisle_[index];
}

void OccupancySweep::join(std::size_t agv, Place place, std::uint32_t index, const TraceEvent& e,
                          std::uint64_t seq) {
  Track& s = tracks_[agv];
  std::size_t& first = head(place, index);
  s.next = first;
  first = agv;
  s.on = place;
  s.on_index = index;
  s.since_s = e.time_s;
  s.since_seq = seq;
  arrivals_.push_back({place, index, agv, seq, s.direction, e.time_s});
}

void OccupancySweep::leave(std::size_t agv, Findings& out) {
  Track& s = tracks_[agv];
  if (s.on == Place::none) return;
  std::size_t* link = &head(s.on, s.on_index);
  while (*link != agv) {
    assert(*link != kNoAgv && "an AGV is on the list it names");
    link = &tracks_[*link].next;
  }
  *link = s.next;
  s.next = kNoAgv;
  // A clash of two stays begun at one instant names first the one that ends first.
  for (std::size_t k = 0; k < ties_.size();) {
    const Tie& tie = ties_[k];
    const bool x = tie.agv_x == agv && tie.seq_x == s.since_seq;
    const bool y = tie.agv_y == agv && tie.seq_y == s.since_seq;
    if (!x && !y) {
      ++k;
      continue;
    }
    report(tie.place, tie.index, agv, x ? tie.agv_y : tie.agv_x, tie.time_s, out);
    ties_[k] = ties_.back();
    ties_.pop_back();
  }
  s.on = Place::none;
}

void OccupancySweep::on_place(const TraceEvent& e, std::uint64_t seq, Findings& out) {
  Track& s = track(e.agv);
  const std::uint32_t node = e.node;
  (void)at_node_.at(node);  // a node of this layout
  leave(e.agv, out);
  s.node = node;
  join(e.agv, Place::node, node, e, seq);
}

void OccupancySweep::on_depart(const TraceEvent& e, std::uint64_t seq, Findings& out) {
  Track& s = track(e.agv);
  const int way = direction(e);  // throws for an aisle the layout does not have
  if (s.node != e.node || s.driving_to != kNoNode) {
    out.push_back({{e.time_s, e.agv, e.agv, fmt::format("AGV {} departs from a node it is not at", e.agv + 1)},
                   FindingKind::inconsistency, 0});
  }
  leave(e.agv, out);
  s.driving_to = e.to_node;
  s.direction = way;
  if (one_lane_[e.aisle] != 0) join(e.agv, Place::aisle, e.aisle, e, seq);
}

void OccupancySweep::on_arrive(const TraceEvent& e, std::uint64_t seq, Findings& out) {
  Track& s = track(e.agv);
  const std::uint32_t node = e.node;
  (void)at_node_.at(node);  // a node of this layout
  if (s.driving_to != e.node) {
    out.push_back({{e.time_s, e.agv, e.agv, fmt::format("AGV {} arrives where it was not driving", e.agv + 1)},
                   FindingKind::inconsistency, 0});
  }
  leave(e.agv, out);
  s.node = node;
  s.driving_to = kNoNode;
  join(e.agv, Place::node, node, e, seq);
}

void OccupancySweep::end_instant(Findings& out) {
  for (const Arrival& j : arrivals_) {
    const Track& tj = tracks_[j.agv];
    // False when the stay ended within its instant: it clashes only with a stay begun before.
    const bool j_open = tj.on == j.place && tj.on_index == j.index && tj.since_seq == j.seq;
    for (std::size_t i = head(j.place, j.index); i != kNoAgv; i = tracks_[i].next) {
      const Track& ti = tracks_[i];
      if (i == j.agv || (j.place == Place::aisle && ti.direction == j.direction)) continue;
      if (ti.since_s < j.time_s) {
        report(j.place, j.index, i, j.agv, j.time_s, out);
      } else if (j_open && ti.since_seq < j.seq) {
        ties_.push_back({j.place, j.index, i, j.agv, ti.since_seq, j.seq, j.time_s});
      }
    }
  }
  arrivals_.clear();
}

void OccupancySweep::end_trace(Findings& out) {
  assert(arrivals_.empty() && "end_instant first");
  for (const Tie& tie : ties_) {
    report(tie.place, tie.index, std::min(tie.agv_x, tie.agv_y), std::max(tie.agv_x, tie.agv_y), tie.time_s,
           out);
  }
  ties_.clear();
}

void OccupancySweep::report(Place place, std::uint32_t index, std::size_t first, std::size_t second,
                            double time_s, Findings& out) const {
  if (place == Place::node) {
    out.push_back({{time_s, first, second,
                    fmt::format("AGV {} and AGV {} both at node {} at {:.3f} s", first + 1, second + 1,
                                layout_.node(index).id, time_s)},
                   FindingKind::node, index});
    return;
  }
  const Aisle& a = layout_.aisle(index);
  out.push_back({{time_s, first, second,
                  fmt::format("AGV {} and AGV {} both head-on on the one-lane aisle {}-{} at {:.3f} s", first + 1,
                              second + 1, layout_.node(a.from).id, layout_.node(a.to).id, time_s)},
                 FindingKind::aisle, index});
}

}  // namespace agvsim::trace_check
