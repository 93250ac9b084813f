#include "agvsim/policies/route_reward.hpp"

#include <cmath>

namespace agvsim {

std::string_view to_string(RewardKind kind) { return kind == RewardKind::paper ? "paper" : "energy"; }

std::optional<RewardKind> parse_reward_kind(std::string_view text) {
  if (text == "energy") return RewardKind::energy;
  if (text == "paper") return RewardKind::paper;
  return std::nullopt;
}

double energy_reward(const EnergyRewardConfig& config, const Transition& t, const EnergyModel& energy,
                     const MotionConfig& motion, double payload_kg) {
  double cost_j = t.energy_j;
  if (t.refused || t.invalid) {  // an AGV or an obstacle would have been hit
    const double second_of_driving_j = energy.drive_j(motion.max_speed_mps, motion.max_speed_mps, payload_kg, false);
    cost_j += config.refusal_penalty_s * second_of_driving_j;
  }
  if (t.reached_goal) cost_j -= config.completion_bonus_j;
  return -cost_j / config.energy_unit_j;
}

double next_value_discount(const LearnerRewardConfig& config, double duration_s) {
  if (config.kind == RewardKind::paper) return config.paper_discount_per_decision;
  return std::pow(config.energy.discount_per_s, std::max(0.0, duration_s));
}

double reward_per_m(const LearnerRewardConfig& config, const EnergyModel& energy, double payload_kg) {
  if (config.kind == RewardKind::paper) return config.paper.k_position;
  return energy.drive_j(1.0, 1.0, payload_kg, false) / config.energy.energy_unit_j;
}

double route_potential(const LearnerRewardConfig& config, double cost_to_go_m, double per_m) {
  if (!config.shaping || !std::isfinite(cost_to_go_m)) return 0.0;
  return -cost_to_go_m * per_m;
}

LearnerReward::LearnerReward(const Layout& layout, LearnerRewardConfig config)
    : layout_(&layout), config_(config), planner_(layout) {}

void LearnerReward::start_run(const WorldView& world) {
  energy_ = world.energy();
  motion_ = world.motion();
}

double LearnerReward::reward(const Transition& t, double payload_kg) {
  if (config_.kind == RewardKind::energy) return energy_reward(config_.energy, t, energy_, motion_, payload_kg);
  const NodeIndex goal = t.goal != kNoNode ? t.goal : t.to;
  auto it = route_to_goal_m_.find(goal);
  if (it == route_to_goal_m_.end()) it = route_to_goal_m_.emplace(goal, planner_.distances_to(goal)).first;
  const RewardContext context = make_reward_context(*layout_, t, goal, it->second, motion_, energy_, payload_kg);
  return compute_reward(config_.paper, t, context).total;
}

}  // namespace agvsim
