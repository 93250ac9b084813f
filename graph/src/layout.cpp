#include "agvsim/graph/layout.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace agvsim {
namespace {
constexpr std::array<std::string_view, kNodeKindCount> kKindNames = {
    "waypoint", "rack", "halt", "park", "door", "charger", "repair"};
}

std::string_view to_string(NodeKind kind) { return kKindNames.at(static_cast<std::size_t>(kind)); }

std::optional<NodeKind> parse_node_kind(std::string_view text) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i) {
    if (kKindNames[i] == text) return static_cast<NodeKind>(i);
  }
  return std::nullopt;
}

std::string_view to_string(AisleDirection direction) {
  return direction == AisleDirection::both ? "both" : "forward";
}

std::optional<AisleDirection> parse_aisle_direction(std::string_view text) {
  if (text == "both") return AisleDirection::both;
  if (text == "forward") return AisleDirection::forward;
  return std::nullopt;
}

double distance_m(Point a, Point b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

NodeIndex Layout::add_node(Node node) {
  if (by_id_.contains(node.id) || by_alias_.contains(node.id)) {
    throw std::invalid_argument("duplicate node id '" + node.id + "'");
  }
  for (const auto& alias : node.aliases) {
    if (by_id_.contains(alias)) {
      throw std::invalid_argument("alias '" + alias + "' is already a node id");
    }
  }
  const auto index = static_cast<NodeIndex>(nodes_.size());
  by_id_.emplace(node.id, index);
  for (const auto& alias : node.aliases) by_alias_[alias].push_back(index);
  nodes_.push_back(std::move(node));
  arcs_.invalidate();
  return index;
}

AisleIndex Layout::add_aisle(Aisle aisle) {
  if (aisle.from >= nodes_.size() || aisle.to >= nodes_.size()) {
    throw std::invalid_argument("aisle endpoint is not a node");
  }
  if (aisle.from == aisle.to) throw std::invalid_argument("aisle is a self-loop");
  const auto index = static_cast<AisleIndex>(aisles_.size());
  aisles_.push_back(aisle);
  arcs_.invalidate();
  return index;
}

void Layout::add_obstacle(Obstacle obstacle) { obstacles_.push_back(std::move(obstacle)); }

void Layout::set_outline(Outline outline) { outline_ = outline; }

Outline Layout::outline() const {
  if (outline_) return *outline_;
  if (nodes_.empty() && obstacles_.empty()) return {};
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double min_x = kInf, min_y = kInf, max_x = -kInf, max_y = -kInf;
  const auto cover = [&](double x0, double y0, double x1, double y1) {
    min_x = std::min(min_x, x0);
    min_y = std::min(min_y, y0);
    max_x = std::max(max_x, x1);
    max_y = std::max(max_y, y1);
  };
  for (const auto& n : nodes_) cover(n.position.x_m, n.position.y_m, n.position.x_m, n.position.y_m);
  for (const auto& o : obstacles_) cover(o.x_m, o.y_m, o.x_m + o.width_m, o.y_m + o.height_m);
  Outline box;
  box.min_x_m = min_x - kOutlineMargin_m;
  box.min_y_m = min_y - kOutlineMargin_m;
  box.width_m = (max_x - min_x) + 2.0 * kOutlineMargin_m;
  box.height_m = (max_y - min_y) + 2.0 * kOutlineMargin_m;
  return box;
}

std::optional<NodeIndex> Layout::find(std::string_view id) const {
  const auto it = by_id_.find(std::string(id));
  if (it == by_id_.end()) return std::nullopt;
  return it->second;
}

std::vector<NodeIndex> Layout::resolve(std::string_view id_or_alias) const {
  if (auto n = find(id_or_alias)) return {*n};
  const auto it = by_alias_.find(std::string(id_or_alias));
  if (it == by_alias_.end()) return {};
  return it->second;
}

std::vector<NodeIndex> Layout::nodes_of_kind(NodeKind kind) const {
  std::vector<NodeIndex> out;
  for (NodeIndex i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].kind == kind) out.push_back(i);
  }
  return out;
}

const ArcTable& Layout::arc_table() const {
  return arcs_.get([this] { return build_arc_table(); });
}

// A counting sort of the arcs by tail (out) and by head (in). It is stable, so
// each node's arcs keep the order they were added in: aisle by aisle, the
// forward arc then the reverse one.
ArcTable Layout::build_arc_table() const {
  ArcTable t;
  t.out_begin.assign(nodes_.size() + 1, 0);
  t.in_begin.assign(nodes_.size() + 1, 0);
  const auto for_each_arc = [&](const auto& visit) {
    for (AisleIndex a = 0; a < aisles_.size(); ++a) {
      const Aisle& aisle = aisles_[a];
      visit(aisle.from, aisle.to, a, aisle);
      if (aisle.direction == AisleDirection::both) visit(aisle.to, aisle.from, a, aisle);
    }
  };
  for_each_arc([&](NodeIndex tail, NodeIndex head, AisleIndex, const Aisle&) {
    ++t.out_begin[tail + 1];
    ++t.in_begin[head + 1];
  });
  for (std::size_t n = 0; n < nodes_.size(); ++n) {
    t.out_begin[n + 1] += t.out_begin[n];
    t.in_begin[n + 1] += t.in_begin[n];
  }
  t.out_arcs.resize(t.out_begin.back());
  t.in_arcs.resize(t.in_begin.back());
  std::vector<std::uint32_t> out_next(t.out_begin.begin(), t.out_begin.end() - 1);
  std::vector<std::uint32_t> in_next(t.in_begin.begin(), t.in_begin.end() - 1);
  for_each_arc([&](NodeIndex tail, NodeIndex head, AisleIndex a, const Aisle& aisle) {
    const double heading = heading_rad(nodes_[tail].position, nodes_[head].position);
    t.out_arcs[out_next[tail]++] = Arc{head, a, aisle.length_m, aisle.max_speed_mps, heading};
    t.in_arcs[in_next[head]++] = Arc{tail, a, aisle.length_m, aisle.max_speed_mps, heading};
  });
  return t;
}

std::span<const Arc> Layout::arcs_from(NodeIndex n) const {
  assert(n < nodes_.size());
  const ArcTable& t = arc_table();
  return std::span<const Arc>(t.out_arcs).subspan(t.out_begin[n], t.out_begin[n + 1] - t.out_begin[n]);
}

std::span<const Arc> Layout::arcs_into(NodeIndex n) const {
  assert(n < nodes_.size());
  const ArcTable& t = arc_table();
  return std::span<const Arc>(t.in_arcs).subspan(t.in_begin[n], t.in_begin[n + 1] - t.in_begin[n]);
}

std::optional<Arc> Layout::arc_between(NodeIndex a, NodeIndex b) const {
  const Arc* best = nullptr;
  for (const Arc& arc : arcs_from(a)) {
    if (arc.to == b && (best == nullptr || arc.length_m < best->length_m)) best = &arc;
  }
  if (best == nullptr) return std::nullopt;
  return *best;
}

}  // namespace agvsim
