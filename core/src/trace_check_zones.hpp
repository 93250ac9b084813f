// The checker's sweep over traffic zones (docs/engine.md, "Traffic zones";
// the same sweep over time as the occupancy's, Shamos & Hoey 1976). An AGV is
// inside a zone from the event that puts it on one of the zone's nodes or
// aisles (its place, a departure onto a zone node or aisle, an arrival) until
// an event puts it on none. An entry by a move clashes with every AGV inside
// that entered earlier in the trace and is still inside when the entry's
// instant ends: always in a single_vehicle zone, in a same_direction zone
// when that AGV entered by a move over another aisle or in the other
// direction. Zones are found through per-node and per-aisle lists, so an
// event costs the zones it touches, nothing with no zones.
#pragma once

#include "trace_check_findings.hpp"

#include "agvsim/core/trace.hpp"
#include "agvsim/core/traffic_zone.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace agvsim::trace_check {

class ZoneSweep {
 public:
  ZoneSweep(const Layout& layout, const std::vector<TrafficZone>& zones);

  bool empty() const { return zones_.empty(); }
  // A place, departure or arrival; `direction` is the departure's (OccupancySweep::direction).
  void on_move(const TraceEvent& e, int direction, std::uint64_t seq);
  // Every event of the current instant has been read.
  void end_instant(Findings& out);

 private:
  struct Zone {
    std::string id;
    ZoneRule rule = ZoneRule::single_vehicle;
  };
  // Where an AGV's last move put it, as far as zones go.
  struct Where {
    NodeIndex node = kNoNode;
    AisleIndex aisle = kNoAisle;
  };
  struct Inside {
    std::size_t agv = 0;
    std::uint64_t seq = 0;              // the event it entered by
    AisleIndex entry_aisle = kNoAisle;  // kNoAisle: placed there
    int entry_direction = 0;
  };
  struct Entry {
    std::uint32_t zone = 0;
    Inside who;
    double time_s = 0.0;
  };
  // Zone indices by node or aisle, as compressed rows: entry k's zones are
  // zones[first[k] .. first[k + 1]).
  struct ZonesBy {
    std::vector<std::uint32_t> first;
    std::vector<std::uint32_t> zones;
    std::span<const std::uint32_t> of(std::uint32_t k) const;
  };

  bool in(const Where& w, std::uint32_t zone) const;
  void leave(std::uint32_t zone, std::size_t agv);

  std::vector<Zone> zones_;
  ZonesBy by_node_, by_aisle_;
  std::vector<std::vector<Inside>> inside_;  // by zone, in the order they entered
  std::vector<Where> where_;                 // by AGV
  std::vector<Entry> entries_;               // in the current instant
};

}  // namespace agvsim::trace_check
