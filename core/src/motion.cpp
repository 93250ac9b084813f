#include "agvsim/core/motion.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace agvsim {
namespace {
constexpr double kPi = std::numbers::pi;

double sector_centre_rad(Action action) {
  switch (action) {
    case Action::forward: return 0.0;
    case Action::left: return kPi / 2;
    case Action::right: return -kPi / 2;
    case Action::backward: return kPi;
    case Action::halt: break;
  }
  return 0.0;
}

Maneuver make_maneuver(const Layout& layout, NodeIndex at, double heading_rad, const Arc& arc) {
  const double edge_heading = arc.heading_rad;  // heading_rad_of(layout, at, arc.to), tabulated
  const double delta = turn_angle_rad(heading_rad, edge_heading);
  Maneuver m{arc, delta, false, edge_heading};
  if (action_for_relative_angle(delta) == Action::backward) {
    m.reverse = true;
    m.turn_rad = turn_angle_rad(heading_rad, edge_heading + kPi);
    m.new_heading_rad = std::remainder(edge_heading + kPi, 2 * kPi);
  }
  return m;
}
}  // namespace

double heading_rad_of(const Layout& layout, NodeIndex from, NodeIndex to) {
  return heading_rad(layout.node(from).position, layout.node(to).position);
}

std::string_view to_string(Action action) {
  switch (action) {
    case Action::forward: return "forward";
    case Action::backward: return "backward";
    case Action::left: return "left";
    case Action::right: return "right";
    case Action::halt: return "halt";
  }
  return "?";
}

Action action_for_relative_angle(double delta_rad) {
  const double a = std::abs(delta_rad);
  if (a <= kPi / 4) return Action::forward;
  if (a > 3 * kPi / 4) return Action::backward;
  return delta_rad > 0 ? Action::left : Action::right;
}

std::optional<Maneuver> resolve_action(const Layout& layout, NodeIndex at, double heading_rad,
                                       Action action) {
  if (action == Action::halt) return std::nullopt;
  std::optional<Arc> best;
  double best_offset = 0.0;
  for (const Arc& arc : layout.arcs_from(at)) {
    const double delta = turn_angle_rad(heading_rad, arc.heading_rad);
    if (action_for_relative_angle(delta) != action) continue;
    const double offset = std::abs(turn_angle_rad(sector_centre_rad(action), delta));
    if (!best || offset < best_offset) {
      best = arc;
      best_offset = offset;
    }
  }
  if (!best) return std::nullopt;
  return make_maneuver(layout, at, heading_rad, *best);
}

std::optional<Maneuver> maneuver_to(const Layout& layout, NodeIndex at, double heading_rad,
                                    NodeIndex to) {
  const auto arc = layout.arc_between(at, to);
  if (!arc) return std::nullopt;
  return make_maneuver(layout, at, heading_rad, *arc);
}

double cruise_speed_mps(const MotionConfig& motion, const Arc& arc, bool reverse) {
  const double limit = reverse ? motion.max_reverse_speed_mps : motion.max_speed_mps;
  return std::min(limit, arc.max_speed_mps);
}

double drive_duration_s(const MotionConfig& motion, double length_m, double speed_mps) {
  assert(speed_mps > 0.0);
  const double a = motion.acceleration_mps2;
  if (a <= 0.0) return length_m / speed_mps;
  // Rest-to-rest trapezoid; a triangle when the edge is too short to reach cruise speed.
  const double ramp_m = speed_mps * speed_mps / a;  // accelerate + brake distance
  if (length_m <= ramp_m) return 2.0 * std::sqrt(length_m / a);
  return 2.0 * speed_mps / a + (length_m - ramp_m) / speed_mps;
}

double turn_duration_s(const MotionConfig& motion, double turn_rad) {
  return std::abs(turn_rad) / motion.max_turn_rate_radps;
}

}  // namespace agvsim
