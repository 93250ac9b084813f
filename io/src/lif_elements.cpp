// Nodes, edges and stations of the chosen LIF layouts, for one robot type
// (VDA LIF 1.0.0 sections 8.3.4-8.3.13; 2.0.0 renames, see lif_import.cpp).
#include "lif_nurbs.hpp"
#include "lif_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <unordered_set>

namespace agvsim::lif {
namespace {

bool is_chosen(const Reading& reading, std::size_t layout) {
  return std::find(reading.chosen.begin(), reading.chosen.end(), layout) != reading.chosen.end();
}

// The property of `owner` (a node or edge) for the robot type, or nullptr;
// a second one for the same type is refused (LIF allows one per type).
const Json* property_for_type(Reading& reading, const Json& owner, const std::string& pointer, const char* member,
                              std::string* property_pointer) {
  const Json* properties = reading.check.array(owner, pointer, member, true);
  if (properties == nullptr) return nullptr;
  const std::string list_pointer = pointer_child(pointer, member);
  if (properties->empty()) reading.check.error(list_pointer, "must not be empty");
  const Json* found = nullptr;
  for (std::size_t p = 0; p < properties->size(); ++p) {
    const std::string at = pointer_child(list_pointer, p);
    const auto types = property_types(reading, (*properties)[p], at);
    if (std::find(types.begin(), types.end(), reading.robot_type) == types.end()) continue;
    if (found != nullptr) {
      reading.check.error(at, fmt::format("a second property for robot type '{}' (the first is {})", reading.robot_type,
                                          *property_pointer));
      continue;
    }
    found = &(*properties)[p];
    *property_pointer = at;
  }
  return found;
}

std::vector<LifAction> read_action_list(Reading& reading, const Json& property, const std::string& pointer,
                                        const char* member) {
  std::vector<LifAction> actions;
  const Json* list = reading.check.array(property, pointer, member, false);
  if (list == nullptr) return actions;
  const std::string list_pointer = pointer_child(pointer, member);
  for (std::size_t a = 0; a < list->size(); ++a) {
    const std::string at = pointer_child(list_pointer, a);
    const Json& action = (*list)[a];
    if (!reading.check.expect_object(action, at)) continue;
    const auto type = reading.check.id(action, at, "actionType", true);
    if (!type) continue;
    LifAction read{*type, std::nullopt};
    if (const Json* parameters = reading.check.array(action, at, "actionParameters", false)) {
      for (const Json& parameter : *parameters) {
        if (parameter.is_object() && peek_string(parameter, "key") == "stationType" && parameter.contains("value") &&
            parameter["value"].is_string()) {
          read.station_type = parameter["value"].get<std::string>();
        }
      }
    }
    actions.push_back(std::move(read));
  }
  return actions;
}

// 1.0.0: `actions` (whatever their requirementType); 2.0.0: `requiredActions`
// and `feasibleActions`, less the `forbiddenActionTypes`.
std::vector<LifAction> read_actions(Reading& reading, const Json& property, const std::string& pointer) {
  if (!reading.format.v2) return read_action_list(reading, property, pointer, "actions");
  auto actions = read_action_list(reading, property, pointer, "requiredActions");
  auto feasible = read_action_list(reading, property, pointer, "feasibleActions");
  actions.insert(actions.end(), feasible.begin(), feasible.end());
  std::unordered_set<std::string> forbidden;
  if (const Json* list = reading.check.array(property, pointer, "forbiddenActionTypes", false)) {
    for (const Json& type : *list) {
      if (type.is_string()) forbidden.insert(type.get<std::string>());
    }
  }
  std::erase_if(actions, [&](const LifAction& a) { return forbidden.contains(a.type); });
  return actions;
}

// The lanes an agvsim export wrote as its `agvsimLanes` action; 1 without one.
int read_lanes(Reading& reading, const Json& property, const std::string& pointer) {
  int lanes = 1;
  const char* list_name = reading.format.v2 ? "feasibleActions" : "actions";
  const Json* list = property.is_object() && property.contains(list_name) ? &property[list_name] : nullptr;
  if (list == nullptr || !list->is_array()) return lanes;
  for (std::size_t a = 0; a < list->size(); ++a) {
    const Json& action = (*list)[a];
    if (!action.is_object() || peek_string(action, "actionType") != kLanesAction) continue;
    const std::string at = pointer_child(pointer_child(pointer, list_name), a);
    bool read = false;
    if (action.contains("actionParameters") && action["actionParameters"].is_array()) {
      for (const Json& parameter : action["actionParameters"]) {
        if (!parameter.is_object() || peek_string(parameter, "key") != "lanes" || !parameter.contains("value")) continue;
        const Json& value = parameter["value"];
        const std::string text = value.is_string() ? value.get<std::string>() : value.dump();
        int parsed = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), parsed);
        if (ec == std::errc{} && end == text.data() + text.size() && parsed >= 1) {
          lanes = parsed;
          read = true;
        }
      }
    }
    if (!read) reading.check.error(at, "an agvsimLanes action needs a parameter 'lanes', a whole number >= 1");
  }
  return lanes;
}

std::optional<NurbsCurve> read_trajectory(Reading& reading, const Json& trajectory, const std::string& at) {
  auto& check = reading.check;
  if (!check.expect_object(trajectory, at)) return std::nullopt;
  NurbsCurve curve;
  const std::size_t errors = check.error_count();
  if (const auto degree = check.number(trajectory, at, "degree", false)) {
    if (*degree < 1.0 || *degree > 32.0 || *degree != std::floor(*degree)) {
      check.error(pointer_child(at, "degree"), fmt::format("must be a whole number from 1 to 32, got {}", *degree));
    } else {
      curve.degree = static_cast<int>(*degree);
    }
  }
  if (const Json* knots = check.array(trajectory, at, "knotVector", true)) {
    for (std::size_t k = 0; k < knots->size(); ++k) {
      const Json& knot = (*knots)[k];
      if (!knot.is_number() || knot.get<double>() < 0.0 || knot.get<double>() > 1.0) {
        check.error(pointer_child(pointer_child(at, "knotVector"), k), "expected a number from 0 to 1");
      } else {
        curve.knots.push_back(knot.get<double>());
      }
    }
  }
  if (const Json* points = check.array(trajectory, at, "controlPoints", true)) {
    for (std::size_t c = 0; c < points->size(); ++c) {
      const std::string point_at = pointer_child(pointer_child(at, "controlPoints"), c);
      if (!check.expect_object((*points)[c], point_at)) continue;
      const auto x = check.number((*points)[c], point_at, "x", true);
      const auto y = check.number((*points)[c], point_at, "y", true);
      const auto weight = check.number((*points)[c], point_at, "weight", false);
      if (weight && !(*weight > 0.0)) check.error(pointer_child(point_at, "weight"), "must be positive");
      if (x && y) {
        curve.points.push_back({*x, *y});
        curve.weights.push_back(weight.value_or(1.0));
      }
    }
  }
  if (check.error_count() != errors) return std::nullopt;
  if (const auto problem = nurbs_problem(curve); !problem.empty()) {
    check.error(at, problem);
    return std::nullopt;
  }
  return curve;
}

// The driving length of an edge: its trajectory's, or else (2.0.0) the
// line-guided length, or else the straight line between its nodes.
// `curve` is the property's trajectory, read (and checked) beforehand.
std::optional<double> edge_length_m(Reading& reading, const Json& property, const std::string& at,
                                    const NodeDraft& from, const NodeDraft& to,
                                    const std::optional<NurbsCurve>& curve) {
  const double straight_m = distance_m(from.position, to.position);
  const double tolerance_m = reading.options->trajectory_endpoint_tolerance_m;
  if (property.contains("trajectory")) {
    const std::string trajectory_at = pointer_child(at, "trajectory");
    if (!curve) return std::nullopt;
    const Point start = nurbs_point(*curve, nurbs_first_parameter(*curve));
    const Point end = nurbs_point(*curve, nurbs_last_parameter(*curve));
    const double start_miss_m = distance_m(start, from.position);
    const double end_miss_m = distance_m(end, to.position);
    if (start_miss_m <= tolerance_m && end_miss_m <= tolerance_m) {
      // A curve is never shorter than its chord; the max only absorbs the
      // tolerated offset of its ends from the nodes.
      return std::max(nurbs_length_m(*curve), straight_m);
    }
    const bool start_missed = start_miss_m > tolerance_m;
    reading.check.warning(
        trajectory_at,
        fmt::format(
            "the trajectory {} at ({:g}, {:g}), {:.3f} m from its {} node '{}' at ({:g}, {:g}): it is not "
            "used, the edge is the straight line",
            start_missed ? "starts" : "ends", start_missed ? start.x_m : end.x_m, start_missed ? start.y_m : end.y_m,
            start_missed ? start_miss_m : end_miss_m, start_missed ? "start" : "end", start_missed ? from.id : to.id,
            start_missed ? from.position.x_m : to.position.x_m, start_missed ? from.position.y_m : to.position.y_m));
  } else if (reading.format.v2 && property.contains("physicalLineGuidedProperty")) {
    const std::string guided_at = pointer_child(at, "physicalLineGuidedProperty");
    if (reading.check.expect_object(property["physicalLineGuidedProperty"], guided_at)) {
      if (const auto length =
              reading.check.number(property["physicalLineGuidedProperty"], guided_at, "length", false)) {
        if (*length < straight_m - reading.options->limits.length_tolerance_m || *length <= 0.0) {
          reading.check.error(pointer_child(guided_at, "length"),
                              fmt::format("{:g} m is shorter than the straight line {:.3f} m between '{}' and '{}'",
                                          *length, straight_m, from.id, to.id));
          return std::nullopt;
        }
        return std::max(*length, straight_m);
      }
    }
  }
  if (straight_m <= 0.0) {
    // A turn on the spot (a rotation station's two nodes at one place):
    // agvsim's aisles have a length, and its AGVs turn without one.
    reading.check.warning(at, fmt::format("nodes '{}' and '{}' are both at ({:g}, {:g}) and the edge has no "
                                          "trajectory: an edge of no length (a turn on the spot) is left out",
                                          from.id, to.id, from.position.x_m, from.position.y_m));
    return std::nullopt;
  }
  return straight_m;
}

}  // namespace

std::vector<std::string> property_types(Reading& reading, const Json& property, const std::string& pointer) {
  std::vector<std::string> types;
  if (!reading.check.expect_object(property, pointer)) return types;
  if (!reading.format.v2) {
    if (auto type = reading.check.id(property, pointer, "vehicleTypeId", true)) types.push_back(std::move(*type));
    return types;
  }
  const Json* list = reading.check.array(property, pointer, "mobileRobotTypes", true);
  if (list == nullptr) return types;
  const std::string list_pointer = pointer_child(pointer, "mobileRobotTypes");
  if (list->empty()) reading.check.error(list_pointer, "must not be empty");
  for (std::size_t t = 0; t < list->size(); ++t) {
    const std::string at = pointer_child(list_pointer, t);
    if (!reading.check.expect_object((*list)[t], at)) continue;
    const auto manufacturer = reading.check.id((*list)[t], at, "manufacturer", true);
    const auto series = reading.check.id((*list)[t], at, "seriesName", true);
    if (manufacturer && series) types.push_back(*manufacturer + "." + *series);
  }
  return types;
}

std::vector<std::string> robot_types_named(Reading& reading) {
  // A throwaway checker: the same properties are read (and reported) again
  // once the type is known.
  Reading scratch;
  scratch.format = reading.format;
  scratch.options = reading.options;
  std::vector<std::string> types;
  const auto collect = [&](const Json& owner, const std::string& at, const char* member) {
    if (!owner.is_object() || !owner.contains(member) || !owner[member].is_array()) return;
    for (std::size_t p = 0; p < owner[member].size(); ++p) {
      for (auto& type : property_types(scratch, owner[member][p], pointer_child(pointer_child(at, member), p))) {
        if (std::find(types.begin(), types.end(), type) == types.end()) types.push_back(std::move(type));
      }
    }
  };
  for (const std::size_t l : reading.chosen) {
    const LayoutEntry& layout = reading.layouts[l];
    for (const char* list : {"nodes", "edges"}) {
      if (!layout.json->contains(list) || !(*layout.json)[list].is_array()) continue;
      const Json& elements = (*layout.json)[list];
      const std::string list_at = pointer_child(layout.pointer, list);
      for (std::size_t e = 0; e < elements.size(); ++e) {
        collect(elements[e], pointer_child(list_at, e),
                list[0] == 'n' ? reading.format.node_properties() : reading.format.edge_properties());
      }
    }
  }
  return types;
}

void read_nodes(Reading& reading) {
  auto& check = reading.check;
  for (std::size_t l = 0; l < reading.layouts.size(); ++l) {
    const LayoutEntry& layout = reading.layouts[l];
    const bool chosen = is_chosen(reading, l);
    const Json* nodes =
        chosen ? check.array(*layout.json, layout.pointer, "nodes", true)
               : (layout.json->contains("nodes") && (*layout.json)["nodes"].is_array() ? &(*layout.json)["nodes"]
                                                                                       : nullptr);
    if (nodes == nullptr) continue;
    const std::string list_at = pointer_child(layout.pointer, "nodes");
    for (std::size_t n = 0; n < nodes->size(); ++n) {
      const Json& node = (*nodes)[n];
      NodeDraft draft;
      draft.pointer = pointer_child(list_at, n);
      draft.layout = l;
      if (!chosen) {  // only its id matters: an edge may lead there
        if (node.is_object() && node.contains("nodeId") && node["nodeId"].is_string()) {
          draft.id = node["nodeId"].get<std::string>();
          reading.node_by_id.emplace(draft.id, reading.nodes.size());
          reading.nodes.push_back(std::move(draft));
        }
        continue;
      }
      if (!check.expect_object(node, draft.pointer)) continue;
      const auto id = check.id(node, draft.pointer, "nodeId", true);
      const Json* position = check.object(node, draft.pointer, "nodePosition", true);
      const std::string position_at = pointer_child(draft.pointer, "nodePosition");
      const auto x = position ? check.number(*position, position_at, "x", true) : std::nullopt;
      const auto y = position ? check.number(*position, position_at, "y", true) : std::nullopt;
      std::string property_at;
      const Json* property =
          property_for_type(reading, node, draft.pointer, reading.format.node_properties(), &property_at);
      if (!id) continue;
      draft.id = *id;
      if (const auto [it, fresh] = reading.node_by_id.emplace(draft.id, reading.nodes.size()); !fresh) {
        check.error(pointer_child(draft.pointer, "nodeId"),
                    fmt::format("duplicate node id '{}' (first at {})", draft.id, reading.nodes[it->second].pointer));
        continue;
      }
      if (x && y) draft.position = {*x, *y};
      draft.imported = property != nullptr && x && y;
      if (property != nullptr) draft.actions = read_actions(reading, *property, property_at);
      reading.nodes.push_back(std::move(draft));
    }
  }
  reading.imported_index.assign(reading.nodes.size(), kNoNode);
  for (std::size_t n = 0; n < reading.nodes.size(); ++n) {
    if (!reading.nodes[n].imported) continue;
    reading.imported_index[n] = static_cast<NodeIndex>(reading.imported.size());
    reading.imported.push_back(n);
  }
}

void read_edges(Reading& reading) {
  auto& check = reading.check;
  for (const std::size_t l : reading.chosen) {
    const LayoutEntry& layout = reading.layouts[l];
    const Json* edges = check.array(*layout.json, layout.pointer, "edges", true);
    if (edges == nullptr) continue;
    const std::string list_at = pointer_child(layout.pointer, "edges");
    for (std::size_t e = 0; e < edges->size(); ++e) {
      const Json& edge = (*edges)[e];
      EdgeDraft draft;
      draft.pointer = pointer_child(list_at, e);
      if (!check.expect_object(edge, draft.pointer)) continue;
      const auto id = check.id(edge, draft.pointer, "edgeId", true);
      const auto start = check.id(edge, draft.pointer, "startNodeId", true);
      const auto end = check.id(edge, draft.pointer, "endNodeId", true);
      std::string property_at;
      const Json* property =
          property_for_type(reading, edge, draft.pointer, reading.format.edge_properties(), &property_at);
      if (!id || !start || !end) continue;
      draft.id = *id;
      const auto start_it = reading.node_by_id.find(*start);
      const auto end_it = reading.node_by_id.find(*end);
      if (start_it == reading.node_by_id.end()) {
        check.error(pointer_child(draft.pointer, "startNodeId"), fmt::format("unknown node '{}'", *start));
      } else if (reading.nodes[start_it->second].layout != l) {
        check.error(pointer_child(draft.pointer, "startNodeId"),
                    fmt::format("node '{}' is in layout '{}': an edge starts in its own layout", *start,
                                reading.layouts[reading.nodes[start_it->second].layout].id));
      }
      if (end_it == reading.node_by_id.end()) {
        check.error(pointer_child(draft.pointer, "endNodeId"), fmt::format("unknown node '{}'", *end));
      }
      if (start_it == reading.node_by_id.end() || end_it == reading.node_by_id.end() || property == nullptr) continue;
      const NodeDraft& from = reading.nodes[start_it->second];
      const NodeDraft& to = reading.nodes[end_it->second];
      // The property is checked whatever becomes of the edge.
      const auto speed = check.number(*property, property_at, reading.format.maximum_speed(), false);
      if (speed && !(*speed > 0.0)) {
        check.error(pointer_child(property_at, reading.format.maximum_speed()),
                    fmt::format("must be positive, got {:g} (an edge nobody may drive is no edge)", *speed));
      }
      (void)read_actions(reading, *property, property_at);
      std::optional<NurbsCurve> curve;
      if (property->contains("trajectory")) {
        curve = read_trajectory(reading, (*property)["trajectory"], pointer_child(property_at, "trajectory"));
      }
      draft.lanes = read_lanes(reading, *property, property_at);
      if (!is_chosen(reading, to.layout)) {
        check.warning(pointer_child(draft.pointer, "endNodeId"),
                      fmt::format("edge '{}' leads to node '{}' of layout '{}', which is not imported: left out",
                                  draft.id, to.id, reading.layouts[to.layout].id));
        continue;
      }
      if (from.layout != l) continue;  // reported above
      if (*start == *end) {
        check.warning(
            draft.pointer,
            fmt::format("edge '{}' starts and ends at node '{}': agvsim has no loops, left out", draft.id, *start));
        continue;
      }
      if (!from.imported || !to.imported) {
        check.warning(draft.pointer, fmt::format("edge '{}' is open to robot type '{}' but node '{}' is not: left out",
                                                 draft.id, reading.robot_type, from.imported ? to.id : from.id));
        continue;
      }
      if (const Json* restriction = check.object(*property, property_at, "loadRestriction", false)) {
        const std::string restriction_at = pointer_child(property_at, "loadRestriction");
        const auto loaded = check.boolean(*restriction, restriction_at, "loaded", true);
        const auto unloaded = check.boolean(*restriction, restriction_at, "unloaded", true);
        if (loaded == false && unloaded == false) {
          check.warning(pointer_child(property_at, "loadRestriction"),
                        fmt::format("edge '{}' may be used neither loaded nor unloaded: left out", draft.id));
          continue;
        }
      }
      const auto length = edge_length_m(reading, *property, property_at, from, to, curve);
      if (!length || (speed && !(*speed > 0.0))) continue;
      draft.from = reading.imported_index[start_it->second];
      draft.to = reading.imported_index[end_it->second];
      draft.length_m = *length;
      if (speed) draft.max_speed_mps = *speed;
      reading.edges.push_back(std::move(draft));
    }
  }
}

void read_stations(Reading& reading) {
  auto& check = reading.check;
  for (const std::size_t l : reading.chosen) {
    const LayoutEntry& layout = reading.layouts[l];
    const Json* stations = check.array(*layout.json, layout.pointer, "stations", false);
    if (stations == nullptr) continue;
    const std::string list_at = pointer_child(layout.pointer, "stations");
    for (std::size_t s = 0; s < stations->size(); ++s) {
      const std::string at = pointer_child(list_at, s);
      const Json& station = (*stations)[s];
      if (!check.expect_object(station, at)) continue;
      const auto id = check.id(station, at, "stationId", true);
      const auto type = reading.format.v2 ? check.id(station, at, "stationType", false) : std::nullopt;
      const Json* members = check.array(station, at, "interactionNodeIds", true);
      if (!id || members == nullptr) continue;
      const std::string members_at = pointer_child(at, "interactionNodeIds");
      if (members->empty()) check.error(members_at, "must not be empty");
      // A station named like a node (often its own node) adds no name.
      const bool alias = !reading.node_by_id.contains(*id) && id->find(';') == std::string::npos;
      if (id->find(';') != std::string::npos) {
        check.warning(pointer_child(at, "stationId"),
                      fmt::format("station '{}' contains ';', which agvsim aliases cannot: not an alias", *id));
      }
      for (std::size_t m = 0; m < members->size(); ++m) {
        const Json& member = (*members)[m];
        if (!member.is_string()) {
          check.error(pointer_child(members_at, m), fmt::format("expected a string, got {}", type_name(member)));
          continue;
        }
        if (!check.check_id(member.get_ref<const std::string&>(), pointer_child(members_at, m))) continue;
        const auto it = reading.node_by_id.find(member.get<std::string>());
        if (it == reading.node_by_id.end()) {
          check.error(pointer_child(members_at, m), fmt::format("unknown node '{}'", member.get<std::string>()));
          continue;
        }
        NodeDraft& node = reading.nodes[it->second];
        if (!node.imported) continue;
        node.station_ids.push_back(*id);
        if (type) node.station_types.push_back(*type);
        if (alias && std::find(node.aliases.begin(), node.aliases.end(), *id) == node.aliases.end()) {
          node.aliases.push_back(*id);
        }
      }
    }
  }
}

}  // namespace agvsim::lif
