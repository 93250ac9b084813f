// The learners' default reward: what the paper optimises, in energy and time
// (docs/learning.md, "The energy reward"), for a semi-MDP where decisions
// come at irregular times:
//
//   r = -(E_i + refusal_penalty_s * P_move * [refused] - completion_bonus_j * [goal reached]) / energy_unit_j
//   target = r + discount_per_s ^ (seconds to the next decision) * max_a' Q(s', a')
//
// E_i is the engine's own account of the step (driving, turning, waiting,
// standing), so turns and waits cost what they cost; P_move is the energy of
// one second of driving at full speed. Eq. 4 with Table 2's weights remains
// as RewardKind::paper (reward.hpp).
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/core/policy.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/policies/reward.hpp"

#include <unordered_map>

#include <optional>
#include <string_view>
#include <vector>

namespace agvsim {

enum class RewardKind : std::uint8_t { energy, paper };
std::string_view to_string(RewardKind kind);
std::optional<RewardKind> parse_reward_kind(std::string_view text);

struct EnergyRewardConfig {
  // Rewards in kJ: a task leg of the paper scenario costs 5-15.
  double energy_unit_j = 1000.0;
  // A refused move (a conflict) costs as much as this many seconds of driving.
  double refusal_penalty_s = 3.0;
  // Paid when a step reaches its goal (a load, unload or home node): larger
  // than any leg's energy, so finishing beats standing still however cheap rest is.
  double completion_bonus_j = 20'000.0;
  // Per second of simulated time: 0.995 gives a horizon of ~200 s, about a
  // task leg, so the value of a decision reaches to the end of the leg.
  double discount_per_s = 0.995;
};

struct LearnerRewardConfig {
  RewardKind kind = RewardKind::energy;
  EnergyRewardConfig energy;
  // RewardKind::paper: Eq. 4, Table 2's weights, 0 (not +50) for "no collision"
  // for the reason in docs/learning.md; discounted per decision, as the paper does.
  RewardConfig paper = [] {
    RewardConfig r;
    r.no_collision_value = 0.0;
    return r;
  }();
  double paper_discount_per_decision = 0.99;  // Table 2
  // Potential-based shaping (Ng, Harada & Russell, "Policy invariance under
  // reward transformations", ICML 1999) with Phi(s) = -(energy of driving
  // route 1's cost to go): r + gamma^dt Phi(s') - Phi(s). It leaves the best
  // policy unchanged and makes the learnt values local (near 0 along the
  // planner's route), so actions compare fairly across places.
  bool shaping = true;
};

// The reward of one metre of driving at full speed: its energy in reward
// units (energy reward) or Eq. 4's position weight (paper reward).
double reward_per_m(const LearnerRewardConfig& config, const EnergyModel& energy, double payload_kg);
// Phi(s) for an AGV whose best route to its goal costs cost_to_go_m (0 without a route, or without shaping).
double route_potential(const LearnerRewardConfig& config, double cost_to_go_m, double per_m);

// The energy reward of one transition.
double energy_reward(const EnergyRewardConfig& config, const Transition& transition,
                     const EnergyModel& energy, const MotionConfig& motion, double payload_kg);

// The discount to apply to the next decision's value after a transition of
// duration_s (energy: per second; paper: per decision).
double next_value_discount(const LearnerRewardConfig& config, double duration_s);

// The reward of either kind for the learners' transitions: holds the route
// distance fields Eq. 4 needs and the run's energy model and motion limits.
class LearnerReward {
 public:
  LearnerReward(const Layout& layout, LearnerRewardConfig config);
  void start_run(const WorldView& world);
  double reward(const Transition& transition, double payload_kg);
  double discount(double duration_s) const { return next_value_discount(config_, duration_s); }
  const LearnerRewardConfig& config() const { return config_; }

 private:
  const Layout* layout_;  // not owned
  LearnerRewardConfig config_;
  RoutePlanner planner_;
  std::unordered_map<NodeIndex, std::vector<double>> route_to_goal_m_;
  EnergyModel energy_;
  MotionConfig motion_;
};

}  // namespace agvsim
