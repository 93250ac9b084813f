// Eq. 4 of the paper (see reward.hpp).
#include "agvsim/policies/reward.hpp"

#include <cassert>
#include <cmath>

namespace agvsim {

double target_energy_j(const RewardContext& context) {
  assert(context.energy != nullptr && "RewardContext needs an energy model");
  const double progress_m = context.route_from_m - context.route_to_m;
  // Off the route (unreachable) or no progress: the route would not have paid
  // for this step at all, so every joule spent is waste.
  if (!std::isfinite(progress_m) || progress_m <= 0.0) return 0.0;
  return context.energy->drive_j(progress_m, context.route_speed_mps, context.payload_kg,
                                 context.accelerate);
}

RewardTerms compute_reward(const RewardConfig& config, const Transition& transition,
                           const RewardContext& context) {
  RewardTerms r;
  r.d_position_m = distance_m(context.from_position, context.goal_position) -
                   distance_m(context.to_position, context.goal_position);
  r.speed_mps = transition.speed_mps;
  r.omega_radps = transition.duration_s > 0.0 ? transition.turn_rad / transition.duration_s : 0.0;
  r.e_target_j = target_energy_j(context);
  r.e_agv_j = transition.energy_j;
  r.c_agv = transition.refused ? config.collision_value : config.no_collision_value;
  r.c_obstacles = transition.invalid ? config.collision_value : config.no_collision_value;

  r.position = config.k_position * r.d_position_m;
  r.velocity = config.k_velocity * config.velocity_coefficient_s_per_m * r.speed_mps *
               std::cos(r.omega_radps);
  r.energy = config.k_energy * config.energy_coefficient_per_j * (r.e_target_j - r.e_agv_j);
  r.agv_collision = config.k_agv_collision * r.c_agv;
  r.obstacle_collision = config.k_obstacle_collision * r.c_obstacles;
  r.total = r.position + r.velocity + r.energy + r.agv_collision + r.obstacle_collision;
  return r;
}

RewardContext make_reward_context(const Layout& layout, const Transition& t, NodeIndex goal,
                                  const std::vector<double>& route_to_goal_m,
                                  const MotionConfig& motion, const EnergyModel& energy,
                                  double payload_kg) {
  RewardContext context;
  context.from_position = layout.node(t.from).position;
  context.to_position = layout.node(t.to).position;
  context.goal_position = layout.node(goal).position;
  context.route_from_m = route_to_goal_m[t.from];
  context.route_to_m = route_to_goal_m[t.to];
  context.route_speed_mps = motion.max_speed_mps;
  context.payload_kg = payload_kg;
  context.accelerate = motion.acceleration_mps2 > 0.0;
  context.energy = &energy;
  return context;
}

}  // namespace agvsim
