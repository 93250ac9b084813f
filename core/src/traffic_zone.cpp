#include "agvsim/core/traffic_zone.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>

namespace agvsim {

std::string_view to_string(ZoneRule rule) {
  switch (rule) {
    case ZoneRule::single_vehicle: return "single_vehicle";
    case ZoneRule::same_direction: return "same_direction";
  }
  return "single_vehicle";
}

std::optional<ZoneRule> parse_zone_rule(std::string_view text) {
  if (text == "single_vehicle") return ZoneRule::single_vehicle;
  if (text == "same_direction") return ZoneRule::same_direction;
  return std::nullopt;
}

void check_zones(const Layout& layout, const std::vector<TrafficZone>& zones) {
  std::set<std::string> ids;
  for (const TrafficZone& zone : zones) {
    if (!ids.insert(zone.id).second) throw std::invalid_argument(fmt::format("two traffic zones are named '{}'", zone.id));
    for (NodeIndex n : zone.nodes) {
      if (n >= layout.node_count()) {
        throw std::invalid_argument(fmt::format("traffic zone '{}' names node {}, beyond the layout's {}", zone.id, n,
                                                layout.node_count()));
      }
    }
    for (AisleIndex a : zone.aisles) {
      if (a >= layout.aisle_count()) {
        throw std::invalid_argument(fmt::format("traffic zone '{}' names aisle {}, beyond the layout's {}", zone.id, a,
                                                layout.aisle_count()));
      }
    }
  }
}

}  // namespace agvsim
