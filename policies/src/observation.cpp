#include "agvsim/policies/observation.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace agvsim {
namespace {
constexpr Eigen::Index kFixedFeatures = ObservationBuilder::kMaskRow + kActionCount;
constexpr Eigen::Index kPerNeighbour = 4;
constexpr std::array<Action, 4> kDirections = {Action::forward, Action::left, Action::backward,
                                               Action::right};
}  // namespace

ObservationBuilder::ObservationBuilder(const Layout& layout, ObservationConfig config)
    : layout_(&layout), config_(config), planner_(layout) {}

Eigen::Index ObservationBuilder::dim() const {
  return kFixedFeatures + kPerNeighbour * static_cast<Eigen::Index>(config_.nearest_agvs);
}

const std::vector<double>& ObservationBuilder::distances_to(NodeIndex goal) {
  auto it = to_goal_m_.find(goal);
  if (it == to_goal_m_.end()) it = to_goal_m_.emplace(goal, planner_.distances_to(goal)).first;
  return it->second;
}

Action ObservationBuilder::route_action(const WorldView& world, std::size_t agv) {
  const AgvSnapshot me = world.agv(agv);
  if (me.goal == kNoNode || me.goal == me.node) return Action::halt;
  const auto& to_goal = distances_to(me.goal);
  NodeIndex best = kNoNode;
  double best_m = kUnreachable;
  for (const Arc& arc : layout_->arcs_from(me.node)) {
    const double d = arc.length_m + to_goal[arc.to];
    if (d < best_m) {
      best_m = d;
      best = arc.to;
    }
  }
  if (best == kNoNode) return Action::halt;
  const auto m = maneuver_to(*layout_, me.node, me.heading_rad, best);
  return m->reverse ? Action::backward : action_for_relative_angle(m->turn_rad);
}

void ObservationBuilder::build(const WorldView& world, std::size_t agv, double last_speed_mps,
                               Eigen::Ref<Eigen::VectorXd> out) {
  assert(out.size() == dim());
  out.setZero();
  const AgvSnapshot me = world.agv(agv);
  const Outline outline = layout_->outline();
  const Point here = layout_->node(me.node).position;
  const double scale = config_.distance_scale_m;
  const double c = std::cos(me.heading_rad), s = std::sin(me.heading_rad);
  Eigen::Index k = 0;
  // Position within the outline, 0..1 wherever the plant's origin is.
  out[k++] = outline.width_m > 0 ? (here.x_m - outline.min_x_m) / outline.width_m : 0.0;
  out[k++] = outline.height_m > 0 ? (here.y_m - outline.min_y_m) / outline.height_m : 0.0;
  out[k++] = c;
  out[k++] = s;
  out[k++] = last_speed_mps / world.motion().max_speed_mps;
  out[k + static_cast<Eigen::Index>(me.phase)] = 1.0;
  k += 4;
  if (me.goal != kNoNode) {
    const double d = distances_to(me.goal)[me.node];
    out[k] = std::isfinite(d) ? d / scale : -1.0;
    const Point goal = layout_->node(me.goal).position;
    if (distance_m(here, goal) > 0.0) {
      const double rel = turn_angle_rad(me.heading_rad, heading_rad(here, goal));
      out[k + 1] = std::cos(rel);
      out[k + 2] = std::sin(rel);
    }
  }
  k += 3;
  out[k + static_cast<Eigen::Index>(route_action(world, agv))] = 1.0;
  k += kActionCount;
  for (Action a : kDirections) {
    if (const auto m = resolve_action(*layout_, me.node, me.heading_rad, a)) {
      out[k] = 1.0;
      out[k + 1] = world.can_move(agv, m->arc.to) ? 1.0 : 0.0;
    }
    k += 2;
  }
  assert(k == kMaskRow);
  for (const Action a : kAllActions) {
    out[k++] = a == Action::halt || resolve_action(*layout_, me.node, me.heading_rad, a) ? 1.0 : 0.0;
  }
  // Nearest other AGVs, nearest first; missing ones stay zero.
  std::vector<std::pair<double, std::size_t>> others;
  for (std::size_t j = 0; j < world.agv_count(); ++j) {
    if (j != agv) others.emplace_back(distance_m(here, layout_->node(world.agv(j).node).position), j);
  }
  const std::size_t n = std::min(config_.nearest_agvs, others.size());
  std::partial_sort(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(n), others.end());
  for (std::size_t i = 0; i < n; ++i) {
    const AgvSnapshot o = world.agv(others[i].second);
    const Point p = layout_->node(o.node).position;
    const double dx = p.x_m - here.x_m, dy = p.y_m - here.y_m;
    out[k++] = (c * dx + s * dy) / scale;   // ahead
    out[k++] = (-s * dx + c * dy) / scale;  // to the left
    const double rel = turn_angle_rad(me.heading_rad, o.heading_rad);
    out[k++] = std::cos(rel);
    out[k++] = std::sin(rel);
  }
}

}  // namespace agvsim
