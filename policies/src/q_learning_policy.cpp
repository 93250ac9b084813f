// Tabular Q-learning (Watkins & Dayan 1992) with the paper's reward; see
// q_learning_policy.hpp for the state and docs/learning.md for the schedule.
#include "agvsim/policies/q_learning_policy.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace {

constexpr std::array<Action, 4> kMoveActions = {Action::forward, Action::backward, Action::left,
                                                Action::right};

// Heading rounded to the nearest of E, N, W, S (0..3).
int heading_sector(double heading_rad) {
  const double quarter = std::numbers::pi / 2.0;
  const auto sector = static_cast<long>(std::lround(heading_rad / quarter));
  return static_cast<int>(((sector % 4) + 4) % 4);
}

constexpr std::size_t kHaltIndex = static_cast<std::size_t>(Action::halt);
static_assert(kAllActions[kHaltIndex] == Action::halt);

bool is_valid(unsigned valid, std::size_t action) { return (valid >> action) & 1U; }

}  // namespace

QLearningPolicy::QLearningPolicy(const Layout& layout, QLearningConfig config)
    : layout_(&layout), config_(config), rng_(config.seed), planner_(layout) {}

QLearningPolicy::StateKey QLearningPolicy::state_key(NodeIndex node, TaskPhase phase,
                                                     int heading_sector_index,
                                                     unsigned free_mask) {
  assert(heading_sector_index >= 0 && heading_sector_index < 4 && free_mask < 16);
  return (static_cast<StateKey>(node) << 8) | (static_cast<StateKey>(phase) << 6) |
         (static_cast<StateKey>(heading_sector_index) << 4) | free_mask;
}

void QLearningPolicy::start_run(const WorldView& world) {
  world_ = &world;
  energy_ = world.energy();
  motion_ = world.motion();
  if (tables_.size() < world.agv_count()) tables_.resize(world.agv_count());
  steps_.assign(world.agv_count(), AgentStep{});
  last_rewards_.assign(world.agv_count(), RewardTerms{});
  episode_reward_ = 0.0;
  if (training_) {
    epsilon_ = std::max(config_.epsilon_min,
                        config_.epsilon_start *
                            std::pow(config_.epsilon_decay_per_episode,
                                     static_cast<double>(training_episodes_)));
  } else {
    epsilon_ = 0.0;
  }
}

void QLearningPolicy::end_run(const WorldView& world) {
  world_ = &world;
  // A run cut short while an AGV was between a transition and its next
  // decision (loading, say) leaves a step whose reward is known: not a
  // terminal state either, so it bootstraps from where the AGV stands. A step
  // still unobserved has no reward and is dropped.
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const AgentStep& step = steps_[i];
    if (training_ && step.open && step.observed) {
      update(i, step, step.reward + config_.discount * bootstrap_value(i));
    }
    steps_[i] = AgentStep{};
  }
  if (training_) ++training_episodes_;
  world_ = nullptr;
}

QLearningPolicy::StateView QLearningPolicy::observe_state(const WorldView& world, std::size_t agv,
                                                          NodeIndex node, double heading_rad,
                                                          TaskPhase phase) const {
  unsigned free_mask = 0;
  unsigned valid = 1U << kHaltIndex;
  for (std::size_t i = 0; i < kMoveActions.size(); ++i) {
    const auto m = resolve_action(*layout_, node, heading_rad, kMoveActions[i]);
    if (!m) continue;
    valid |= 1U << static_cast<unsigned>(kMoveActions[i]);
    if (world.can_move(agv, m->arc.to)) free_mask |= 1U << i;
  }
  return {state_key(node, phase, heading_sector(heading_rad), free_mask), valid};
}

double QLearningPolicy::max_valid(std::size_t agv, const StateView& state) {
  const ActionValues& q = values(agv, state.key);
  double best = q[kHaltIndex];  // halt is always valid
  for (std::size_t a = 0; a < q.size(); ++a) {
    if (is_valid(state.valid, a)) best = std::max(best, q[a]);
  }
  return best;
}

double QLearningPolicy::bootstrap_value(std::size_t agv) {
  assert(world_ != nullptr);
  const AgvSnapshot now = world_->agv(agv);
  if (now.node == kNoNode) return 0.0;
  return max_valid(agv, observe_state(*world_, agv, now.node, now.heading_rad, now.phase));
}

QLearningPolicy::ActionValues& QLearningPolicy::values(std::size_t agv, StateKey state) {
  auto [it, inserted] = tables_.at(agv).try_emplace(state);
  if (inserted) it->second.fill(config_.initial_q);
  return it->second;
}

void QLearningPolicy::update(std::size_t agv, const AgentStep& step, double target) {
  double& q = values(agv, step.state)[static_cast<std::size_t>(step.action)];
  q += config_.learning_rate * (target - q);
}

int QLearningPolicy::choose_action(const ActionValues& q, unsigned valid) {
  std::array<int, kActionCount> allowed{};
  int count = 0;
  for (int a = 0; a < kActionCount; ++a) {
    if (is_valid(valid, static_cast<std::size_t>(a))) allowed[static_cast<std::size_t>(count++)] = a;
  }
  assert(count > 0);  // halt
  if (epsilon_ > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < epsilon_) {
    return allowed[static_cast<std::size_t>(std::uniform_int_distribution<int>(0, count - 1)(rng_))];
  }
  // Ties go to the first valid action, so greedy play is deterministic.
  int best = allowed[0];
  for (int k = 1; k < count; ++k) {
    const int a = allowed[static_cast<std::size_t>(k)];
    if (q[static_cast<std::size_t>(a)] > q[static_cast<std::size_t>(best)]) best = a;
  }
  return best;
}

Decision QLearningPolicy::decide(const DecisionContext& ctx) {
  assert(ctx.world != nullptr && ctx.agv < steps_.size());
  const StateView state = observe_state(*ctx.world, ctx.agv, ctx.node, ctx.heading_rad, ctx.phase);
  AgentStep& step = steps_[ctx.agv];
  if (training_ && step.open && step.observed) {
    update(ctx.agv, step, step.reward + config_.discount * max_valid(ctx.agv, state));
  }
  const int action = choose_action(values(ctx.agv, state.key), state.valid);
  step = AgentStep{true, false, state.key, action, 0.0, ctx.payload_kg};
  return Decision::act(kAllActions[static_cast<std::size_t>(action)]);
}

const std::vector<double>& QLearningPolicy::route_distances_m(NodeIndex goal) {
  auto it = route_to_goal_m_.find(goal);
  if (it == route_to_goal_m_.end()) {
    it = route_to_goal_m_.emplace(goal, planner_.distances_to(goal)).first;
  }
  return it->second;
}

void QLearningPolicy::observe(const Transition& t) {
  if (t.agv >= steps_.size()) return;
  AgentStep& step = steps_[t.agv];
  if (!step.open || t.goal == kNoNode) return;
  const std::vector<double>& route_m = route_distances_m(t.goal);
  const RewardContext context =
      make_reward_context(*layout_, t, t.goal, route_m, motion_, energy_, step.payload_kg);
  const RewardTerms terms = compute_reward(config_.reward, t, context);
  last_rewards_[t.agv] = terms;
  episode_reward_ += terms.total;

  if (t.truncated) {
    // Cut short with work left: the value of where it stands still follows.
    if (training_) update(t.agv, step, terms.total + config_.discount * bootstrap_value(t.agv));
    step = AgentStep{};
    return;
  }
  // Back at the park spot after the last task: nothing follows (the engine
  // sends an AGV home only when it has no more work).
  const bool terminal = t.episode_done || (t.reached_goal && t.phase == TaskPhase::returning);
  if (terminal) {
    if (training_) update(t.agv, step, terms.total);
    step = AgentStep{};
    return;
  }
  step.observed = true;
  step.reward = terms.total;
}

}  // namespace agvsim
