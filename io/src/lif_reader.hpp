// The parts of the LIF importer (lif_import.cpp: the file, its layouts and
// the agvsim layout built; lif_elements.cpp: nodes, edges and stations of the
// chosen layouts for the chosen robot type). Internal to agvsim_io.
#pragma once

#include "lif_json.hpp"
#include "lif_kinds.hpp"

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/lif_io.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace agvsim::lif {

// The member names that differ between LIF 1.0.0 and 2.0.0.
struct Format {
  bool v2 = false;
  const char* node_properties() const { return v2 ? "mobileRobotTypeNodeProperties" : "vehicleTypeNodeProperties"; }
  const char* edge_properties() const { return v2 ? "mobileRobotTypeEdgeProperties" : "vehicleTypeEdgeProperties"; }
  const char* maximum_speed() const { return v2 ? "maximumSpeed" : "maxSpeed"; }
};

// One LIF layout: where it is and what names it.
struct LayoutEntry {
  const Json* json = nullptr;
  std::string pointer;  // /layouts/0 or /origins/0/layouts/0
  std::string id;
  std::string level;   // layoutLevelId, may be empty
  std::string origin;  // originId (2.0.0), empty in 1.0.0
};

struct NodeDraft {
  std::string id;
  Point position;
  std::string pointer;
  std::size_t layout = 0;  // index into the LayoutEntry list
  bool imported = false;   // in a chosen layout and usable by the robot type
  std::vector<LifAction> actions;
  std::vector<std::string> station_ids, station_types;
  std::vector<std::string> aliases;
};

struct EdgeDraft {
  std::string id;
  std::string pointer;
  NodeIndex from = kNoNode, to = kNoNode;  // into the imported nodes
  double length_m = 0.0;
  double max_speed_mps = kNoSpeedLimit;
  int lanes = 1;
};

// Everything read from a LIF file on the way to an agvsim layout.
struct Reading {
  Format format;
  const LifImportOptions* options = nullptr;
  JsonChecker check;
  std::vector<LayoutEntry> layouts;
  std::vector<std::size_t> chosen;  // indices into layouts
  std::vector<NodeDraft> nodes;     // every node of every layout
  std::unordered_map<std::string, std::size_t> node_by_id;
  std::vector<NodeIndex> imported_index;  // [node] -> index among imported nodes, or kNoNode
  std::vector<std::size_t> imported;      // imported nodes in order
  std::string robot_type;
  std::vector<EdgeDraft> edges;
};

// The robot types a node or edge property applies to, reported at `pointer`.
std::vector<std::string> property_types(Reading& reading, const Json& property, const std::string& pointer);

// Every robot type the chosen layouts' nodes and edges name, in order of first use.
std::vector<std::string> robot_types_named(Reading& reading);

// Reads the nodes of every layout (ids across layouts tell an edge to another
// layout from an unknown node) and marks those imported for the robot type.
void read_nodes(Reading& reading);
// Reads the chosen layouts' edges usable by the robot type.
void read_edges(Reading& reading);
// Reads the chosen layouts' stations: node aliases and kind evidence.
void read_stations(Reading& reading);

}  // namespace agvsim::lif
