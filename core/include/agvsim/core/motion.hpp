// AGV motion on the layout graph: the paper's five actions (Section 4.2),
// resolved against the edges of a node relative to the AGV's heading.
//
// Relative angle of an edge to the heading, delta in (-pi, pi]:
//   forward  |delta| <= pi/4           turn by delta, then drive forward
//   left     pi/4 < delta <= 3pi/4     turn by delta (counter-clockwise), drive
//   right    -3pi/4 <= delta < -pi/4   turn by delta (clockwise), drive
//   backward |delta| > 3pi/4           drive in reverse (heading kept; a slanted
//                                      edge costs a turn by delta - pi first)
// halt stays at the node. Several edges in one sector: the one nearest the
// sector's centre. An action with no edge in its sector is an invalid move.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace agvsim {

enum class Action : std::uint8_t { forward, backward, left, right, halt };
inline constexpr int kActionCount = 5;
inline constexpr std::array<Action, kActionCount> kAllActions = {
    Action::forward, Action::backward, Action::left, Action::right, Action::halt};
std::string_view to_string(Action action);

struct MotionConfig {
  double max_speed_mps = 1.0;          // the paper: |v| <= 1 m/s
  double max_reverse_speed_mps = 1.0;  // backward driving, same limit in the paper
  double max_turn_rate_radps = 1.0;    // the paper: |omega| <= 1 rad/s
  // 0 = speed changes instantly (the paper). > 0: every edge is driven rest to
  // rest with a trapezoidal profile, since decisions are taken at nodes.
  double acceleration_mps2 = 0.0;
  double following_gap_m = 1.0;        // minimum gap behind the AGV ahead on an edge
  double halt_duration_s = 1.0;        // how long a policy's halt lasts
  double load_duration_s = 10.0;
  double unload_duration_s = 10.0;
};

// Unit-time grid moves, as the League of Robot Runners' MAPF_T action model
// counts them: on 1 m cells one time unit (1 s) drives one cell and turns
// 90 degrees; waiting lasts one unit; an errand is done on arrival (no load
// or unload time). LoRR has no reverse move: turning round (two units) and
// driving one cell takes 3 units, so reverse drives at 1/3 cell per unit.
// Throughput per simulated second is then throughput per LoRR time step.
inline constexpr double kGridTurnRadPerTimeUnit = 1.5707963267948966;  // pi / 2
inline MotionConfig grid_unit_time_motion() {
  MotionConfig motion;
  motion.max_speed_mps = 1.0;
  motion.max_reverse_speed_mps = 1.0 / 3.0;
  motion.max_turn_rate_radps = kGridTurnRadPerTimeUnit;
  motion.acceleration_mps2 = 0.0;
  motion.halt_duration_s = 1.0;
  motion.load_duration_s = 0.0;
  motion.unload_duration_s = 0.0;
  return motion;
}

// One resolved move: which arc, how much to turn first, forward or reverse.
struct Maneuver {
  Arc arc;
  double turn_rad = 0.0;  // signed, counter-clockwise positive
  bool reverse = false;
  double new_heading_rad = 0.0;
};

double heading_rad_of(const Layout& layout, NodeIndex from, NodeIndex to);
// The sector an edge falls in, given the relative angle (see the table above).
Action action_for_relative_angle(double delta_rad);
// The move for an action at a node, nullopt for halt or an invalid move.
std::optional<Maneuver> resolve_action(const Layout& layout, NodeIndex at, double heading_rad,
                                       Action action);
// The move along the arc at -> to, nullopt when no arc leads there.
std::optional<Maneuver> maneuver_to(const Layout& layout, NodeIndex at, double heading_rad,
                                    NodeIndex to);

// Durations under the motion limits (and an edge's own speed limit).
double cruise_speed_mps(const MotionConfig& motion, const Arc& arc, bool reverse);
double drive_duration_s(const MotionConfig& motion, double length_m, double speed_mps);
double turn_duration_s(const MotionConfig& motion, double turn_rad);

}  // namespace agvsim
