#include "agvsim/core/trace_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <map>

namespace agvsim {
namespace {

struct Interval {
  double begin_s;
  double end_s;
  std::size_t agv;
  int direction = 0;  // aisles only: 0 = aisle.from -> aisle.to
};

constexpr double kOpenEnd = std::numeric_limits<double>::infinity();

// Reports every pair of intervals of different AGVs that overlap (touching
// ends are fine: one leaves as the other arrives). `clash` filters aisle pairs.
template <typename Clash>
void overlaps(std::vector<Interval>& list, const std::string& where, Clash clash,
              std::vector<TraceViolation>& out) {
  std::sort(list.begin(), list.end(),
            [](const Interval& a, const Interval& b) { return a.begin_s < b.begin_s; });
  for (std::size_t i = 0; i < list.size(); ++i) {
    for (std::size_t j = i + 1; j < list.size() && list[j].begin_s < list[i].end_s; ++j) {
      if (list[i].agv == list[j].agv || !clash(list[i], list[j])) continue;
      out.push_back({list[j].begin_s, list[i].agv, list[j].agv,
                     fmt::format("AGV {} and AGV {} both {} at {:.3f} s", list[i].agv + 1,
                                 list[j].agv + 1, where, list[j].begin_s)});
    }
  }
}

// One AGV's stay in a zone.
struct ZoneStay {
  double begin_s = 0.0;
  double end_s = kOpenEnd;
  std::size_t agv = 0;
  AisleIndex entry_aisle = kNoAisle;  // kNoAisle: placed there
  int entry_direction = 0;
};

void check_zone(const Layout& layout, const TrafficZone& zone, const std::vector<TraceEvent>& trace,
                std::vector<TraceViolation>& out) {
  std::vector<char> node_in(layout.node_count(), 0), aisle_in(layout.aisle_count(), 0);
  for (NodeIndex n : zone.nodes) node_in.at(n) = 1;
  for (AisleIndex a : zone.aisles) aisle_in.at(a) = 1;
  std::map<std::size_t, std::size_t> open;  // AGV -> its stay in `stays`
  std::vector<ZoneStay> stays;
  const auto inside_now = [&](std::size_t agv) { return open.count(agv) > 0; };
  const auto leave = [&](std::size_t agv, double time_s) {
    stays[open.at(agv)].end_s = time_s;
    open.erase(agv);
  };
  for (const TraceEvent& e : trace) {
    bool inside = false;
    if (e.kind == TraceKind::place) {
      inside = node_in[e.node] != 0;
    } else if (e.kind == TraceKind::depart) {
      inside = node_in[e.to_node] != 0 || aisle_in[e.aisle] != 0;
    } else if (e.kind == TraceKind::arrive) {
      inside = node_in[e.node] != 0;
    } else {
      continue;
    }
    if (!inside) {
      if (inside_now(e.agv)) leave(e.agv, e.time_s);
      continue;
    }
    if (inside_now(e.agv)) continue;
    ZoneStay stay{e.time_s, kOpenEnd, e.agv};
    if (e.kind == TraceKind::depart) {
      stay.entry_aisle = e.aisle;
      stay.entry_direction = layout.aisle(e.aisle).from == e.node ? 0 : 1;
    }
    open[e.agv] = stays.size();
    stays.push_back(stay);
  }
  // An entry while another AGV is inside (a stay begun earlier, or at the
  // same instant but first in the trace, not yet over): refused by
  // single_vehicle, and by same_direction when both entered and by different
  // ways. Stays are in trace order, so those still open are few (one per AGV).
  std::vector<const ZoneStay*> active;
  for (const ZoneStay& entry : stays) {
    std::erase_if(active, [&](const ZoneStay* s) { return s->end_s <= entry.begin_s; });
    active.push_back(&entry);
    if (entry.entry_aisle == kNoAisle) continue;
    for (const ZoneStay* other_stay : active) {
      const ZoneStay& other = *other_stay;
      if (other.agv == entry.agv) continue;
      const bool same_way = other.entry_aisle == entry.entry_aisle && other.entry_direction == entry.entry_direction;
      if (zone.rule == ZoneRule::same_direction && (other.entry_aisle == kNoAisle || same_way)) continue;
      out.push_back({entry.begin_s, other.agv, entry.agv,
                     fmt::format("AGV {} enters {} zone '{}' at {:.3f} s while AGV {} is inside{}", entry.agv + 1,
                                 to_string(zone.rule), zone.id, entry.begin_s, other.agv + 1,
                                 zone.rule == ZoneRule::same_direction ? " having entered another way" : "")});
    }
  }
}

}  // namespace

std::vector<TraceViolation> validate(const Layout& layout, const std::vector<TraceEvent>& trace,
                                     const std::vector<TrafficZone>& zones) {
  auto out = validate(layout, trace);
  for (const TrafficZone& zone : zones) check_zone(layout, zone, trace, out);
  std::stable_sort(out.begin(), out.end(),
                   [](const TraceViolation& a, const TraceViolation& b) { return a.time_s < b.time_s; });
  return out;
}

std::vector<TraceViolation> validate(const Layout& layout, const std::vector<TraceEvent>& trace) {
  std::vector<TraceViolation> out;
  std::map<NodeIndex, std::vector<Interval>> at_node;
  std::map<AisleIndex, std::vector<Interval>> on_aisle;
  struct AgvTrack {
    NodeIndex node = kNoNode;
    double since_s = 0.0;
    NodeIndex driving_to = kNoNode;
    AisleIndex aisle = kNoAisle;
    int direction = 0;
  };
  std::map<std::size_t, AgvTrack> agvs;

  for (const TraceEvent& e : trace) {
    AgvTrack& s = agvs[e.agv];
    switch (e.kind) {
      case TraceKind::place:
        s.node = e.node;
        s.since_s = e.time_s;
        break;
      case TraceKind::depart:
        if (s.node != e.node || s.driving_to != kNoNode) {
          out.push_back({e.time_s, e.agv, e.agv,
                         fmt::format("AGV {} departs from a node it is not at", e.agv + 1)});
        }
        at_node[e.node].push_back({s.since_s, e.time_s, e.agv});
        s.driving_to = e.to_node;
        s.aisle = e.aisle;
        s.direction = layout.aisle(e.aisle).from == e.node ? 0 : 1;
        s.since_s = e.time_s;
        break;
      case TraceKind::arrive:
        if (s.driving_to != e.node) {
          out.push_back({e.time_s, e.agv, e.agv,
                         fmt::format("AGV {} arrives where it was not driving", e.agv + 1)});
        }
        on_aisle[s.aisle].push_back({s.since_s, e.time_s, e.agv, s.direction});
        s.node = e.node;
        s.driving_to = kNoNode;
        s.since_s = e.time_s;
        break;
      default: break;
    }
  }
  for (const auto& [agv, s] : agvs) {
    if (s.driving_to == kNoNode && s.node != kNoNode) {
      at_node[s.node].push_back({s.since_s, kOpenEnd, agv});
    }
  }
  for (auto& [node, list] : at_node) {
    overlaps(list, "at node " + layout.node(node).id,
             [](const Interval&, const Interval&) { return true; }, out);
  }
  for (auto& [aisle, list] : on_aisle) {
    if (layout.aisle(aisle).lanes > 1) continue;
    const Aisle& a = layout.aisle(aisle);
    overlaps(list,
             fmt::format("head-on on the one-lane aisle {}-{}", layout.node(a.from).id,
                         layout.node(a.to).id),
             [](const Interval& x, const Interval& y) { return x.direction != y.direction; }, out);
  }
  std::sort(out.begin(), out.end(),
            [](const TraceViolation& a, const TraceViolation& b) { return a.time_s < b.time_s; });
  return out;
}

}  // namespace agvsim
