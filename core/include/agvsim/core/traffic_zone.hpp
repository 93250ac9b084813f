// Traffic zones: groups of nodes and aisles with a rule for the AGVs inside,
// openTCS's blocks (docs/engine.md, "Safety layer"; docs/formats.md,
// zones.csv). They live beside the Layout, not in it, so that the graph
// library (and everything built on it) does not change with them.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

enum class ZoneRule : std::uint8_t {
  // At most one AGV inside at a time (openTCS SINGLE_VEHICLE_ONLY).
  single_vehicle,
  // AGVs may share the zone only when they entered it the same way: over the
  // same aisle in the same direction as the AGVs inside (openTCS
  // SAME_DIRECTION_ONLY, whose entry direction is the path a vehicle enters by).
  same_direction,
};
std::string_view to_string(ZoneRule rule);
std::optional<ZoneRule> parse_zone_rule(std::string_view text);

struct TrafficZone {
  std::string id;
  ZoneRule rule = ZoneRule::single_vehicle;
  std::vector<NodeIndex> nodes;
  std::vector<AisleIndex> aisles;
};

// Throws std::invalid_argument for a zone naming a node or an aisle the
// layout does not have, or two zones with one id.
void check_zones(const Layout& layout, const std::vector<TrafficZone>& zones);

}  // namespace agvsim
