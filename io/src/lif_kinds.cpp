// Node kinds of imported LIF nodes (docs/formats.md, "VDA LIF": "Node kinds").
#include "lif_kinds.hpp"

#include "kinds_file.hpp"


#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>

namespace agvsim::lif {
namespace {

// Highest first: a node with a charging action is a charger even when goods
// may also be picked there; a halt is the weakest claim.
constexpr std::array kKindPrecedence = {NodeKind::charger, NodeKind::repair, NodeKind::park,
                                        NodeKind::door,    NodeKind::rack,   NodeKind::halt};

std::optional<NodeKind> builtin_action_kind(const LifAction& action) {
  const std::string& t = action.type;
  if (t == "startCharging" || t == "stopCharging") return NodeKind::charger;
  if (t == kParkAction) return NodeKind::park;
  if (t == kHaltAction) return NodeKind::halt;
  if (t == kRepairAction) return NodeKind::repair;
  if (t == "pick" || t == "drop") {
    // VDA 5050's stationType parameter may say what is served ("door");
    // goods are otherwise picked and dropped at rack slots.
    if (action.station_type) {
      if (const auto kind = kind_named(*action.station_type); kind && *kind != NodeKind::waypoint) return kind;
    }
    return NodeKind::rack;
  }
  return std::nullopt;
}

NodeKind strongest(const std::vector<NodeKind>& candidates) {
  for (const NodeKind kind : kKindPrecedence) {
    if (std::find(candidates.begin(), candidates.end(), kind) != candidates.end()) return kind;
  }
  return candidates.empty() ? NodeKind::waypoint : candidates.front();
}

}  // namespace

std::optional<NodeKind> kind_named(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return parse_node_kind(lower);
}

KindRules read_kind_rules(const std::string& path, DiagnosticSink& sink, const CsvLimits& limits) {
  auto [by_node, by_station, by_action] = read_kinds_file(path, {"node", "station", "action"}, sink, limits);
  return KindRules{std::move(by_node), std::move(by_station), std::move(by_action)};
}

NodeKind decide_node_kind(const NodeKindEvidence& evidence, const KindRules& rules) {
  if (const auto it = rules.by_node.find(evidence.node_id); it != rules.by_node.end()) return it->second;
  for (const auto& station : evidence.station_ids) {
    if (const auto it = rules.by_station.find(station); it != rules.by_station.end()) return it->second;
  }
  std::vector<NodeKind> from_file;
  for (const auto& action : evidence.actions) {
    if (const auto it = rules.by_action.find(action.type); it != rules.by_action.end()) {
      from_file.push_back(it->second);
    }
  }
  if (!from_file.empty()) return strongest(from_file);
  std::vector<NodeKind> candidates;
  for (const auto& type : evidence.station_types) {
    if (const auto kind = kind_named(type); kind && *kind != NodeKind::waypoint) candidates.push_back(*kind);
  }
  if (!candidates.empty()) return strongest(candidates);
  for (const auto& action : evidence.actions) {
    if (const auto kind = builtin_action_kind(action)) candidates.push_back(*kind);
  }
  return strongest(candidates);
}

}  // namespace agvsim::lif
