// Writing an agvsim layout as a VDA LIF file (1.0.0, valid against its JSON
// schema, or 2.0.0), so that importing it gives the same graph back
// (docs/formats.md, "VDA LIF": "Export").
#include "agvsim/io/lif_io.hpp"

#include "lif_json.hpp"
#include "lif_kinds.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <unordered_set>

namespace agvsim {
namespace {

// Members in the order the specification lists them, for readers of the file.
using Json = nlohmann::ordered_json;

std::string robot_type_id() { return fmt::format("{}.{}", kLifRobotManufacturer, kLifRobotSeries); }

// 1.0.0 names the type on each property; 2.0.0 lists the types it applies to.
Json property_head(bool v2) {
  Json property = Json::object();
  if (v2) {
    property["mobileRobotTypes"] =
        Json::array({{{"manufacturer", kLifRobotManufacturer}, {"seriesName", kLifRobotSeries}}});
  } else {
    property["vehicleTypeId"] = robot_type_id();
  }
  return property;
}

// 1.0.0 actions carry a requirementType; 2.0.0 files them under feasibleActions.
Json action(bool v2, std::string_view type, std::string_view blocking, Json parameters = Json::array()) {
  Json a = {{"actionType", type}};
  if (!v2) a["requirementType"] = "CONDITIONAL";
  a["blockingType"] = blocking;
  if (!parameters.empty()) a["actionParameters"] = std::move(parameters);
  return a;
}

// What a node of this kind offers a robot: VDA 5050 actions where they exist
// (pick/drop with the served station type, charging), agvsim's own otherwise.
Json kind_actions(bool v2, NodeKind kind) {
  const auto station = [](std::string_view type) { return Json::array({{{"key", "stationType"}, {"value", type}}}); };
  switch (kind) {
    case NodeKind::rack:
    case NodeKind::door: {
      const std::string_view type = kind == NodeKind::rack ? "rack" : "door";
      return Json::array({action(v2, "pick", "HARD", station(type)), action(v2, "drop", "HARD", station(type))});
    }
    case NodeKind::charger:
      return Json::array({action(v2, "startCharging", "HARD"), action(v2, "stopCharging", "HARD")});
    case NodeKind::park: return Json::array({action(v2, lif::kParkAction, "NONE")});
    case NodeKind::halt: return Json::array({action(v2, lif::kHaltAction, "NONE")});
    case NodeKind::repair: return Json::array({action(v2, lif::kRepairAction, "HARD")});
    case NodeKind::waypoint: break;
  }
  return Json::array();
}

Json node_json(bool v2, const Node& node, const std::string& map_id) {
  Json property = property_head(v2);
  if (auto actions = kind_actions(v2, node.kind); !actions.empty())
    property[v2 ? "feasibleActions" : "actions"] = actions;
  return {{"nodeId", node.id},
          {"mapId", map_id},
          {"nodePosition", {{"x", node.position.x_m}, {"y", node.position.y_m}}},
          {v2 ? "mobileRobotTypeNodeProperties" : "vehicleTypeNodeProperties", Json::array({property})}};
}

// An aisle longer than the straight line is drawn as a degree-1 NURBS tent of
// exactly its length (agvsim knows the length, not the curve), so the
// importer reads the same length back.
std::optional<Json> tent_trajectory(Point from, Point to, double length_m) {
  const double straight_m = distance_m(from, to);
  if (!(length_m > straight_m + 1e-9)) return std::nullopt;
  const double rise_m = std::sqrt(std::max(0.0, length_m * length_m / 4.0 - straight_m * straight_m / 4.0));
  Point normal{0.0, 1.0};
  if (straight_m > 0.0) normal = {-(to.y_m - from.y_m) / straight_m, (to.x_m - from.x_m) / straight_m};
  const Point apex{(from.x_m + to.x_m) / 2.0 + normal.x_m * rise_m, (from.y_m + to.y_m) / 2.0 + normal.y_m * rise_m};
  Json points = Json::array();
  for (const Point p : {from, apex, to}) points.push_back({{"x", p.x_m}, {"y", p.y_m}});
  return Json{{"degree", 1}, {"knotVector", {0.0, 0.0, 0.5, 1.0, 1.0}}, {"controlPoints", points}};
}

Json edge_json(bool v2, const std::string& id, const Layout& layout, NodeIndex from, NodeIndex to, const Aisle& aisle) {
  Json property = property_head(v2);
  // agvsim does not model the robot's heading, so it restricts no rotation.
  if (v2) {
    property["reachOrientationBeforeEntering"] = false;
  } else {
    property["rotationAllowed"] = true;
  }
  if (std::isfinite(aisle.max_speed_mps)) property[v2 ? "maximumSpeed" : "maxSpeed"] = aisle.max_speed_mps;
  if (auto trajectory = tent_trajectory(layout.node(from).position, layout.node(to).position, aisle.length_m)) {
    property["trajectory"] = std::move(*trajectory);
  }
  if (aisle.lanes > 1) {
    property[v2 ? "feasibleActions" : "actions"] = Json::array({action(
        v2, lif::kLanesAction, "NONE", Json::array({{{"key", "lanes"}, {"value", std::to_string(aisle.lanes)}}}))});
  }
  return {{"edgeId", id},
          {"startNodeId", layout.node(from).id},
          {"endNodeId", layout.node(to).id},
          {v2 ? "mobileRobotTypeEdgeProperties" : "vehicleTypeEdgeProperties", Json::array({property})}};
}

// Aliases become stations: a station's interaction nodes are the nodes
// that one name may mean ("Door": any door bay), as an alias is.
Json stations_json(const Layout& layout) {
  Json stations = Json::array();
  std::vector<std::string> order;
  std::unordered_map<std::string, std::vector<std::string>> members;
  for (const auto& node : layout.nodes()) {
    for (const auto& alias : node.aliases) {
      auto& list = members[alias];
      if (list.empty()) order.push_back(alias);
      list.push_back(node.id);
    }
  }
  for (const auto& alias : order) stations.push_back({{"stationId", alias}, {"interactionNodeIds", members[alias]}});
  return stations;
}

std::string now_timestamp() {
  const auto now = std::chrono::time_point_cast<std::chrono::milliseconds>(std::chrono::system_clock::now());
  const auto ms = now.time_since_epoch().count() % 1000;
  return fmt::format("{:%Y-%m-%dT%H:%M:%S}.{:02}Z", fmt::gmtime(std::chrono::system_clock::to_time_t(now)), ms / 10);
}

}  // namespace

std::string_view to_string(LifVersion version) { return version == LifVersion::v2_0_0 ? "2.0.0" : "1.0.0"; }

std::string export_lif(const Layout& layout, const LifExportOptions& options) {
  const bool v2 = options.version == LifVersion::v2_0_0;
  Json nodes = Json::array();
  for (const auto& node : layout.nodes()) nodes.push_back(node_json(v2, node, options.layout_id));
  Json edges = Json::array();
  std::unordered_set<std::string> edge_ids;
  const auto add_edge = [&](NodeIndex from, NodeIndex to, const Aisle& aisle) {
    std::string id = fmt::format("{}-{}", layout.node(from).id, layout.node(to).id);
    for (int copy = 2; edge_ids.contains(id); ++copy)
      id = fmt::format("{}-{}~{}", layout.node(from).id, layout.node(to).id, copy);
    edge_ids.insert(id);
    edges.push_back(edge_json(v2, id, layout, from, to, aisle));
  };
  for (const auto& aisle : layout.aisles()) {
    add_edge(aisle.from, aisle.to, aisle);
    if (aisle.direction == AisleDirection::both) add_edge(aisle.to, aisle.from, aisle);
  }
  Json lif_layout = {{"layoutId", options.layout_id}, {"layoutName", options.project},
                     {"layoutVersion", "1"},          {"nodes", std::move(nodes)},
                     {"edges", std::move(edges)},     {"stations", stations_json(layout)}};
  const std::string timestamp = options.export_timestamp.empty() ? now_timestamp() : options.export_timestamp;
  Json document;
  if (v2) {
    document["metaInformation"] = {{"lifId", options.layout_id},
                                   {"creator", options.creator},
                                   {"exportTimestamp", timestamp},
                                   {"lifVersion", "2.0.0"}};
    document["origins"] = Json::array({{{"originId", options.layout_id}, {"layouts", Json::array({lif_layout})}}});
  } else {
    document["metaInformation"] = {{"projectIdentification", options.project},
                                   {"creator", options.creator},
                                   {"exportTimestamp", timestamp},
                                   {"lifVersion", "1.0.0"}};
    document["layouts"] = Json::array({lif_layout});
  }
  return document.dump(2) + "\n";
}

}  // namespace agvsim
