// Which agvsim node kind a LIF node is, from the actions the robot type may do
// there, its stations and an optional mapping file. Internal to the LIF
// importer; the rules are in docs/formats.md ("Node kinds").
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"

#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace agvsim::lif {

// The action types agvsim's exporter writes for kinds VDA 5050 has no action
// for (manufacturer-specific actions, which LIF allows), and the one for lanes.
inline constexpr const char* kParkAction = "agvsimPark";
inline constexpr const char* kHaltAction = "agvsimHalt";
inline constexpr const char* kRepairAction = "agvsimRepair";
inline constexpr const char* kLanesAction = "agvsimLanes";

struct LifAction {
  std::string type;
  std::optional<std::string> station_type;  // its actionParameter `stationType`, when a string
};

// The `--kinds FILE` table: node id, station id or action type -> kind.
struct KindRules {
  std::unordered_map<std::string, NodeKind> by_node, by_station, by_action;
};

// Reads `node,station,action,kind` (one of the first three per row); every
// problem goes to the sink at its line.
KindRules read_kind_rules(const std::string& path, DiagnosticSink& sink, const CsvLimits& limits);

struct NodeKindEvidence {
  std::string node_id;
  std::vector<LifAction> actions;          // for the chosen robot type, forbidden ones removed
  std::vector<std::string> station_ids;    // stations the node is an interaction node of
  std::vector<std::string> station_types;  // their stationType (2.0.0), when given
};

// The kinds file first (node, then station, then action type), then a
// stationType naming an agvsim kind, then the built-in action rules; among
// several candidates the first of charger, repair, park, door, rack, halt.
NodeKind decide_node_kind(const NodeKindEvidence& evidence, const KindRules& rules);

// Reads a kind name as agvsim writes it ("rack", "door", ...), any case.
std::optional<NodeKind> kind_named(std::string_view text);

}  // namespace agvsim::lif
