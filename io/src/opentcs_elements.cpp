// Locations (and the node kinds they give their linked points), blocks,
// vehicles and the --kinds file of an openTCS plant model (docs/formats.md,
// "openTCS plant models").
#include "opentcs_reader.hpp"

#include "kinds_file.hpp"


#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <unordered_set>

namespace agvsim::opentcs {
namespace {

// Highest first: a point beside a charger and a rack slot is a charger (an
// AGV must be able to charge there); a halt is the weakest claim.
constexpr std::array kKindPrecedence = {NodeKind::charger, NodeKind::repair, NodeKind::park,
                                        NodeKind::door,    NodeKind::rack,   NodeKind::halt};

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

bool names_a_door(std::string_view name) {
  const std::string text = lower(name);
  return text.find("door") != std::string::npos || text.find("dock") != std::string::npos ||
         text.find("gate") != std::string::npos;
}

struct LocationType {
  std::vector<std::string> operations;
  std::optional<NodeKind> kind_property;
};

// The kind the operations say: charging makes a charger; loading or
// unloading a rack slot, or a door when the type or location is named like
// one (door, dock, gate). Other operations say nothing.
std::optional<NodeKind> kind_of_operations(const std::vector<std::string>& operations, std::string_view type_name,
                                           std::string_view location_name) {
  std::vector<NodeKind> found;
  for (const auto& operation : operations) {
    const std::string text = lower(operation);
    if (text.find("charge") != std::string::npos) {
      found.push_back(NodeKind::charger);
    } else if (text.find("load") != std::string::npos) {
      found.push_back(names_a_door(type_name) || names_a_door(location_name) ? NodeKind::door : NodeKind::rack);
    }
  }
  if (found.empty()) return std::nullopt;
  return strongest(found);
}

std::string join_quoted(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += fmt::format("{}'{}'", text.empty() ? "" : ", ", name);
  return text.empty() ? "none" : text;
}

}  // namespace

std::optional<NodeKind> kind_named(std::string_view text) { return parse_node_kind(lower(text)); }

NodeKind strongest(const std::vector<NodeKind>& candidates) {
  for (const NodeKind kind : kKindPrecedence) {
    if (std::find(candidates.begin(), candidates.end(), kind) != candidates.end()) return kind;
  }
  return candidates.empty() ? NodeKind::halt : candidates.front();
}

void read_kind_rules(Reading& reading, const std::string& path) {
  auto [by_point, by_location, by_type] =
      read_kinds_file(path, {"point", "location", "type"}, reading.errors, reading.options->limits.csv);
  reading.kinds = KindRules{std::move(by_point), std::move(by_location), std::move(by_type)};
}

void read_locations(Reading& reading, const pugi::xml_node& model) {
  std::unordered_map<std::string, LocationType> types;
  for (const auto& element : model.children("locationType")) {
    const auto name = text_attribute(reading, element, "name", true);
    if (!name) continue;
    LocationType type;
    for (const auto& operation : element.children("allowedOperation")) type.operations.emplace_back(operation.attribute("name").value());
    if (const auto kind = property(element, kOpenTcsKindProperty)) {
      type.kind_property = kind_named(*kind);
      if (!type.kind_property) reading.error(element, fmt::format("{} '{}' is not an agvsim node kind", kOpenTcsKindProperty, *kind));
    }
    if (!types.emplace(*name, std::move(type)).second) reading.error(element, fmt::format("duplicate location type '{}'", *name));
  }
  for (const auto& element : model.children("location")) {
    ++reading.locations;
    const auto name = text_attribute(reading, element, "name", true);
    const auto type_name = text_attribute(reading, element, "type", true);
    // The position only draws the location; an AGV serves it at its linked point.
    number_attribute(reading, element, "positionX", true);
    number_attribute(reading, element, "positionY", true);
    if (!name || !type_name) continue;
    if (!reading.location_line.emplace(*name, reading.line(element)).second) {
      reading.error(element, fmt::format("duplicate location name '{}'", *name));
      continue;
    }
    const auto type = types.find(*type_name);
    if (type == types.end()) {
      reading.error(element, fmt::format("type '{}' is not a location type of the model", *type_name));
      continue;
    }
    const bool alias = property(element, kOpenTcsAliasProperty) != std::optional<std::string>("false");
    if (alias && reading.point_by_name.contains(*name)) {
      reading.warning(element, fmt::format("location '{}' has the name of a point: it is not made an alias", *name));
    }
    std::optional<NodeKind> from_file;
    if (const auto it = reading.kinds.by_location.find(*name); it != reading.kinds.by_location.end()) {
      from_file = it->second;
    } else if (const auto by_type = reading.kinds.by_type.find(*type_name); by_type != reading.kinds.by_type.end()) {
      from_file = by_type->second;
    }
    bool any_link = false, undecided = false;
    std::vector<std::string> unknown_operations;
    for (const auto& link : element.children("link")) {
      any_link = true;
      const auto point_name = text_attribute(reading, link, "point", true);
      if (!point_name) continue;
      const auto point = reading.point_by_name.find(*point_name);
      if (point == reading.point_by_name.end()) {
        reading.errors.add(reading.file, reading.line(link), fmt::format("{}: {}: '{}' is not a point of the model",
                                                                         describe(element), describe(link), *point_name));
        continue;
      }
      auto& draft = reading.points[point->second];
      reading.location_points[*name].push_back(static_cast<NodeIndex>(point->second));
      // A link's own operations narrow the type's for that point.
      std::vector<std::string> operations;
      for (const auto& operation : link.children("allowedOperation")) operations.emplace_back(operation.attribute("name").value());
      if (operations.empty()) operations = type->second.operations;
      std::optional<NodeKind> kind = type->second.kind_property;
      if (!kind) kind = kind_of_operations(operations, *type_name, *name);
      if (from_file) draft.kinds_from_file.push_back(*from_file);
      if (kind) draft.kinds_from_locations.push_back(*kind);
      // A location without operations asks nothing of the AGV: no kind is missing.
      if (!kind && !from_file && !draft.kind_property && !operations.empty()) {
        undecided = true;
        unknown_operations = operations;
      }
      const bool new_alias = std::find(draft.aliases.begin(), draft.aliases.end(), *name) == draft.aliases.end();
      if (alias && new_alias && !reading.point_by_name.contains(*name)) draft.aliases.push_back(*name);
    }
    if (!any_link) {
      reading.warning(element, fmt::format("location '{}' is linked to no point: no AGV can reach it, it is left out", *name));
    } else if (undecided) {
      reading.warning(element, fmt::format("location '{}' of type '{}': its operations ({}) tell no agvsim node kind, so "
                                           "its point keeps the kind of its point type; give one with --kinds",
                                           *name, *type_name, join_quoted(unknown_operations)));
    }
  }
}

NodeKind decide_kind(const PointDraft& point, const KindRules& rules) {
  if (const auto it = rules.by_point.find(point.name); it != rules.by_point.end()) return it->second;
  if (!point.kinds_from_file.empty()) return strongest(point.kinds_from_file);
  if (point.kind_property) return *point.kind_property;
  if (!point.kinds_from_locations.empty()) return strongest(point.kinds_from_locations);
  return point.park ? NodeKind::park : NodeKind::halt;
}

std::vector<OpenTcsBlock> read_blocks(Reading& reading, const pugi::xml_node& model) {
  std::vector<OpenTcsBlock> blocks;
  std::unordered_set<std::string> names;
  for (const auto& element : model.children("block")) {
    const auto name = text_attribute(reading, element, "name", true);
    const auto type = text_attribute(reading, element, "type", true);
    if (!name || !type) continue;
    if (!names.insert(*name).second) reading.error(element, fmt::format("duplicate block name '{}'", *name));
    if (*type != "SINGLE_VEHICLE_ONLY" && *type != "SAME_DIRECTION_ONLY") {
      reading.error(element, fmt::format("type '{}' is neither SINGLE_VEHICLE_ONLY nor SAME_DIRECTION_ONLY", *type));
    }
    OpenTcsBlock block{*name, *type, {}, reading.line(element)};
    for (const auto& member : element.children("member")) {
      const auto member_name = text_attribute(reading, member, "name", true);
      if (!member_name) continue;
      if (!reading.point_by_name.contains(*member_name) && !reading.path_line.contains(*member_name) &&
          !reading.location_line.contains(*member_name)) {
        reading.errors.add(reading.file, reading.line(member),
                           fmt::format("{}: member '{}' is no point, path or location of the model", describe(element),
                                       *member_name));
      }
      block.members.push_back(*member_name);
    }
    blocks.push_back(std::move(block));
  }
  return blocks;
}

std::vector<TrafficZone> zones_of_blocks(Reading& reading, const std::vector<OpenTcsBlock>& blocks,
                                         const Layout& layout) {
  std::vector<TrafficZone> zones;
  for (const auto& block : blocks) {
    TrafficZone zone{block.name,
                     block.type == "SINGLE_VEHICLE_ONLY" ? ZoneRule::single_vehicle : ZoneRule::same_direction,
                     {},
                     {}};
    const auto add_node = [&zone](NodeIndex n) {
      if (std::find(zone.nodes.begin(), zone.nodes.end(), n) == zone.nodes.end()) zone.nodes.push_back(n);
    };
    const auto warn = [&](const std::string& message) {
      reading.warnings.push_back({reading.file, block.line, fmt::format("<block name=\"{}\">: {}", block.name, message)});
    };
    for (const auto& member : block.members) {
      if (const auto point = reading.point_by_name.find(member); point != reading.point_by_name.end()) {
        add_node(static_cast<NodeIndex>(point->second));
      } else if (const auto path = reading.path_ends.find(member); path != reading.path_ends.end()) {
        const auto [source, destination] = path->second;
        auto arc = layout.arc_between(source, destination);
        if (!arc) arc = layout.arc_between(destination, source);
        if (!arc) {
          warn(fmt::format("member path '{}' is no aisle (it cannot be driven): the zone goes without it", member));
        } else if (std::find(zone.aisles.begin(), zone.aisles.end(), arc->aisle) == zone.aisles.end()) {
          zone.aisles.push_back(arc->aisle);
        }
      } else if (const auto location = reading.location_points.find(member);
                 location != reading.location_points.end()) {
        for (NodeIndex n : location->second) add_node(n);
      } else {
        warn(fmt::format("member location '{}' is linked to no point: the zone goes without it", member));
      }
    }
    if (zone.nodes.empty() && zone.aisles.empty()) {
      // A block without members constrains nothing in openTCS either: no warning.
      if (!block.members.empty()) {
        warn("no member is a point, path or linked location agvsim drives on: it constrains nothing and "
             "gives no traffic zone");
      }
      continue;
    }
    zones.push_back(std::move(zone));
  }
  return zones;
}

OpenTcsFleet read_vehicles(Reading& reading, const pugi::xml_node& model) {
  OpenTcsFleet fleet;
  const auto level = [&](const pugi::xml_node& element, const char* name) -> std::optional<double> {
    const auto percent = number_attribute(reading, element, name, false);
    if (!percent) return std::nullopt;
    if (*percent < 0.0 || *percent > 100.0) {
      reading.error(element, fmt::format("{} {} is not a percentage from 0 to 100", name, *percent));
      return std::nullopt;
    }
    return *percent / 100.0;
  };
  const auto speed = [&](const pugi::xml_node& element, const char* name) -> std::optional<double> {
    const auto mmps = number_attribute(reading, element, name, false);
    if (!mmps) return std::nullopt;
    if (*mmps < 0.0) reading.error(element, fmt::format("{} must not be negative, got {}", name, *mmps));
    return *mmps / 1000.0;
  };
  for (const auto& element : model.children("vehicle")) {
    text_attribute(reading, element, "name", true);
    OpenTcsFleet vehicle;
    vehicle.low_soc = level(element, "energyLevelCritical");
    vehicle.good_soc = level(element, "energyLevelGood");
    vehicle.target_soc = level(element, "energyLevelFullyRecharged");
    vehicle.sufficient_soc = level(element, "energyLevelSufficientlyRecharged");
    vehicle.max_speed_mps = speed(element, "maxVelocity");
    vehicle.max_reverse_speed_mps = speed(element, "maxReverseVelocity");
    if (fleet.vehicle_count == 0) {
      fleet = vehicle;
    } else if (vehicle.low_soc != fleet.low_soc || vehicle.target_soc != fleet.target_soc ||
               vehicle.max_speed_mps != fleet.max_speed_mps) {
      fleet.vehicles_differ = true;
    }
    ++fleet.vehicle_count;
  }
  return fleet;
}

}  // namespace agvsim::opentcs
