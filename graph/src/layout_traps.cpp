// The trap finder (layout_traps.hpp). Reachability and strong components come
// from connectivity.hpp (Boost.Graph); runs and cul-de-sacs are walks over the
// aisles as undirected edges, since a one-lane aisle is one lane whichever
// way it is driven.
#include "agvsim/graph/layout_traps.hpp"

#include "agvsim/graph/connectivity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <utility>

namespace agvsim {
namespace {

bool narrow_two_way(const Aisle& aisle) {
  return aisle.lanes <= 1 && aisle.direction == AisleDirection::both;
}

NodeIndex other_end(const Aisle& aisle, NodeIndex n) { return aisle.from == n ? aisle.to : aisle.from; }

std::string quoted(const Layout& layout, NodeIndex n) { return "'" + layout.node(n).id + "'"; }

// "charger 'C1'", "waypoint 'x'".
std::string named(const Layout& layout, NodeIndex n) {
  return std::string(to_string(layout.node(n).kind)) + " " + quoted(layout, n);
}

// Metres as people write them: "7.5 m", "25 m".
std::string metres(double length_m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g m", length_m);
  return text;
}

// The aisles as undirected edges, and the walks over them.
class AisleWalker {
 public:
  explicit AisleWalker(const Layout& layout) : layout_(layout), aisles_at_(layout.node_count()) {
    for (AisleIndex a = 0; a < layout.aisle_count(); ++a) {
      aisles_at_[layout.aisle(a).from].push_back(a);
      aisles_at_[layout.aisle(a).to].push_back(a);
    }
  }

  const std::vector<AisleIndex>& aisles_at(NodeIndex n) const { return aisles_at_[n]; }
  bool dead_end(NodeIndex n) const { return aisles_at_[n].size() == 1; }

  // A node a one-lane run passes through: exactly two aisles, both one-lane
  // and two-way, to two different neighbours (two aisles to one neighbour
  // are two lanes side by side).
  bool through(NodeIndex n) const {
    const auto& at = aisles_at_[n];
    if (at.size() != 2) return false;
    const Aisle& a = layout_.aisle(at[0]);
    const Aisle& b = layout_.aisle(at[1]);
    return narrow_two_way(a) && narrow_two_way(b) && other_end(a, n) != other_end(b, n);
  }

  // The aisle of a through node that is not `came_by`.
  AisleIndex onward(NodeIndex n, AisleIndex came_by) const {
    const auto& at = aisles_at_[n];
    return at[0] == came_by ? at[1] : at[0];
  }

 private:
  const Layout& layout_;
  std::vector<std::vector<AisleIndex>> aisles_at_;
};

void find_unreachable_homes(const Layout& layout, std::vector<LayoutTrap>& traps) {
  const auto parks = layout.nodes_of_kind(NodeKind::park);
  const auto chargers = layout.nodes_of_kind(NodeKind::charger);
  const auto to_park = reaching(layout, parks);
  const auto to_charger = reaching(layout, chargers);
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const bool no_park = !parks.empty() && !to_park[n];
    const bool no_charger = !chargers.empty() && !to_charger[n];
    if (!no_park && !no_charger) continue;
    std::string message;
    if (no_park && no_charger) {
      message = "neither a park spot nor a charger can be reached from " + named(layout, n) +
                ": an AGV there can never go home or charge";
    } else if (no_park) {
      message = "no park spot can be reached from " + named(layout, n) + ": an AGV there can never go home";
    } else {
      message = "no charger can be reached from " + named(layout, n) + ": an AGV there goes flat";
    }
    traps.push_back({LayoutTrapKind::no_park_or_charger, n, kNoAisle, std::move(message)});
  }
}

void find_dead_end_bays(const Layout& layout, const AisleWalker& walker, std::vector<LayoutTrap>& traps) {
  for (NodeIndex end = 0; end < layout.node_count(); ++end) {
    if (!walker.dead_end(end)) continue;
    AisleIndex aisle = walker.aisles_at(end).front();
    if (!narrow_two_way(layout.aisle(aisle))) continue;  // a one-way dead end: no_park_or_charger
    std::vector<NodeIndex> inside{end};
    double length_m = layout.aisle(aisle).length_m;
    NodeIndex mouth = other_end(layout.aisle(aisle), end);
    // From a dead end through two-aisle nodes no node comes twice: the walk ends.
    while (walker.through(mouth)) {
      inside.push_back(mouth);
      aisle = walker.onward(mouth, aisle);
      length_m += layout.aisle(aisle).length_m;
      mouth = other_end(layout.aisle(aisle), mouth);
    }
    if (inside.size() < 2) continue;  // a single bay off a junction
    // Both ends dead: the whole part is one line, reported once, from its lower end.
    const bool line = walker.dead_end(mouth);
    if (line && mouth < end) continue;
    if (line) inside.push_back(mouth);
    const auto stop = std::find_if(inside.begin(), inside.end(), [&](NodeIndex n) {
      return layout.node(n).kind != NodeKind::waypoint;
    });
    if (stop == inside.end()) continue;
    std::string message;
    if (line) {
      message = "the one-lane aisles from " + quoted(layout, end) + " to " + quoted(layout, mouth) + " (" +
                std::to_string(inside.size()) + " nodes, " + metres(length_m) +
                ") form a line with no junction: two AGVs in it can never pass each other";
    } else {
      message = named(layout, end) + " is the dead end of a one-lane cul-de-sac of " +
                std::to_string(inside.size()) + " nodes (" + metres(length_m) + ") from junction " +
                quoted(layout, mouth) + ": an AGV standing in it" +
                (*stop == end ? std::string() : " (at " + named(layout, *stop) + ")") +
                " shuts it for every other AGV, and one meeting it there must back out";
    }
    traps.push_back({LayoutTrapKind::dead_end_bay, end, kNoAisle, std::move(message)});
  }
}

void find_narrow_runs(const Layout& layout, const AisleWalker& walker, const LayoutTrapConfig& config,
                      std::vector<LayoutTrap>& traps) {
  std::vector<bool> seen(layout.aisle_count(), false);
  for (AisleIndex first = 0; first < layout.aisle_count(); ++first) {
    if (seen[first] || !narrow_two_way(layout.aisle(first))) continue;
    seen[first] = true;
    double length_m = layout.aisle(first).length_m;
    std::size_t aisles = 1;
    // Walks from one end of `first` outwards; stops at the run's end, or
    // where a ring closes on an aisle already counted.
    auto walk = [&](NodeIndex from) {
      NodeIndex at = from;
      AisleIndex came_by = first;
      while (walker.through(at)) {
        const AisleIndex next = walker.onward(at, came_by);
        if (seen[next]) break;
        seen[next] = true;
        length_m += layout.aisle(next).length_m;
        ++aisles;
        came_by = next;
        at = other_end(layout.aisle(next), at);
      }
      return at;
    };
    const NodeIndex a = walk(layout.aisle(first).from);
    const NodeIndex b = walk(layout.aisle(first).to);
    if (walker.dead_end(a) || walker.dead_end(b)) continue;  // a cul-de-sac: dead_end_bay's domain
    if (!(length_m > config.max_narrow_two_way_run_m)) continue;
    const bool ring = a == b && walker.through(a);
    std::string message = "one-lane two-way " + std::string(ring ? "ring" : "run") + " of " +
                          std::to_string(aisles) + " aisles (" + metres(length_m) + ")";
    if (!ring) message += " from " + quoted(layout, a) + " to " + quoted(layout, b);
    message += " has no passing place over " + metres(config.max_narrow_two_way_run_m) +
               ": two AGVs meeting head-on in it cannot pass, one must back out";
    traps.push_back({LayoutTrapKind::narrow_run, kNoNode, first, std::move(message)});
  }
}

// Can `to` be reached from `from` without driving through `avoid`?
bool reaches_avoiding(const Layout& layout, NodeIndex from, NodeIndex to, NodeIndex avoid) {
  std::vector<bool> reached(layout.node_count(), false);
  std::deque<NodeIndex> queue{from};
  reached[from] = true;
  reached[avoid] = true;
  while (!queue.empty()) {
    const NodeIndex n = queue.front();
    queue.pop_front();
    if (n == to) return true;
    for (const Arc& arc : layout.arcs_from(n)) {
      const NodeIndex next = arc.to;
      if (!reached[next]) {
        reached[next] = true;
        queue.push_back(next);
      }
    }
  }
  return false;
}

// The neighbour before and after `stop` between which it is the only way, if any.
std::optional<std::pair<NodeIndex, NodeIndex>> only_way_through(const Layout& layout, NodeIndex stop) {
  for (const Arc& in : layout.arcs_into(stop)) {
    for (const Arc& out : layout.arcs_from(stop)) {
      if (in.to == out.to) continue;  // in and back out the same way: a spur, not a way through
      if (!reaches_avoiding(layout, in.to, out.to, stop)) return std::pair{in.to, out.to};
    }
  }
  return std::nullopt;
}

void find_park_and_charger_spurs(const Layout& layout, std::vector<LayoutTrap>& traps) {
  auto stops = layout.nodes_of_kind(NodeKind::park);
  const auto chargers = layout.nodes_of_kind(NodeKind::charger);
  stops.insert(stops.end(), chargers.begin(), chargers.end());
  if (stops.empty()) return;
  std::sort(stops.begin(), stops.end());
  const auto component = strong_component_of(layout);
  std::vector<std::size_t> size(layout.node_count(), 0);
  for (const std::size_t c : component) ++size[c];
  const auto main = static_cast<std::size_t>(std::max_element(size.begin(), size.end()) - size.begin());
  const auto hub = static_cast<NodeIndex>(std::find(component.begin(), component.end(), main) -
                                          component.begin());
  ReachabilityCache reachability(layout);
  for (const NodeIndex stop : stops) {
    std::string message;
    if (component[stop] != main) {
      const bool in = reachability.reaches(hub, stop);
      const bool out = reachability.reaches(stop, hub);
      message = named(layout, stop) +
                (in    ? " is on a one-way spur in: an AGV that drives to it can never get back out"
                 : out ? " is on a one-way spur out: an AGV that leaves it can never come back"
                       : " is cut off from the main circulation: no AGV gets there and back");
    } else if (const auto way = only_way_through(layout, stop)) {
      message = named(layout, stop) + " is the only way from " + quoted(layout, way->first) + " to " +
                quoted(layout, way->second) + ": an AGV standing there blocks everyone driving through";
    } else {
      continue;
    }
    traps.push_back({LayoutTrapKind::park_or_charger_spur, stop, kNoAisle, std::move(message)});
  }
}

}  // namespace

std::string_view to_string(LayoutTrapKind kind) {
  switch (kind) {
    case LayoutTrapKind::no_park_or_charger: return "no-park-or-charger";
    case LayoutTrapKind::dead_end_bay: return "dead-end-bay";
    case LayoutTrapKind::narrow_run: return "narrow-run";
    case LayoutTrapKind::park_or_charger_spur: return "park-or-charger-spur";
  }
  return "?";
}

std::vector<LayoutTrap> find_layout_traps(const Layout& layout, const LayoutTrapConfig& config) {
  std::vector<LayoutTrap> traps;
  const AisleWalker walker(layout);
  find_unreachable_homes(layout, traps);
  find_dead_end_bays(layout, walker, traps);
  find_narrow_runs(layout, walker, config, traps);
  find_park_and_charger_spurs(layout, traps);
  return traps;
}

}  // namespace agvsim
