// `q-learning`: independent tabular Q-learning per AGV (C. J. C. H. Watkins,
// P. Dayan, "Q-learning", Machine Learning 8, 1992), the baseline of the
// paper's Section 5 (learning rate 0.15, discount 0.99 from its Table 2), with
// the paper's Eq. 4 reward (reward.hpp) and epsilon-greedy exploration.
//
// State (docs/learning.md): node x task phase x heading sector (E/N/W/S; the
// five actions are relative to the heading) x a 4-bit mask of which relative
// directions (forward, backward, left, right) lead over an edge to a node the
// safety layer would grant now. One task per AGV (the paper's dispatch), so
// the phase names the goal. Actions: the five actions of motion.hpp.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/policies/reward.hpp"
#include "agvsim/policies/training.hpp"

#include <array>
#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

namespace agvsim {

struct QLearningConfig {
  double learning_rate = 0.15;  // Table 2
  double discount = 0.99;       // Table 2
  // Exploration in episode e (counted over training episodes of this policy
  // object): max(epsilon_min, epsilon_start * epsilon_decay^e).
  double epsilon_start = 1.0;
  double epsilon_decay_per_episode = 0.99;
  double epsilon_min = 0.05;
  double initial_q = 0.0;
  std::uint64_t seed = 1;
  // Eq. 4 with Table 2 weights, but 0 instead of +50 when nothing was hit: a
  // constant +10 per step (k4 * 50 + k5 * 50) makes long episodes worth more
  // than short ones under discount 0.99, so the learner would learn to dawdle.
  RewardConfig reward = [] {
    RewardConfig r;
    r.no_collision_value = 0.0;
    return r;
  }();
};

class QLearningPolicy final : public LearningPolicy {
 public:
  using StateKey = std::uint64_t;
  using ActionValues = std::array<double, kActionCount>;
  using QTable = std::unordered_map<StateKey, ActionValues>;

  explicit QLearningPolicy(const Layout& layout, QLearningConfig config = {});
  std::string_view name() const override { return "qlearning"; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;
  void observe(const Transition& transition) override;
  void end_run(const WorldView& world) override;

  void set_training(bool training) override { training_ = training; }
  bool training() const override { return training_; }
  double episode_reward() const override { return episode_reward_; }
  double exploration_rate() const override { return epsilon_; }
  std::size_t agent_count() const override { return tables_.size(); }
  // Text: a header line, then per AGV its table sorted by state key.
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const QLearningConfig& config() const { return config_; }
  // One table per AGV, kept across runs.
  const std::vector<QTable>& q_tables() const { return tables_; }
  std::size_t training_episodes() const { return training_episodes_; }
  // The last reward terms computed for each AGV (for inspection and tests).
  const std::vector<RewardTerms>& last_rewards() const { return last_rewards_; }

  static StateKey state_key(NodeIndex node, TaskPhase phase, int heading_sector,
                            unsigned free_mask);

 private:
  struct AgentStep {
    bool open = false;      // a decision whose update is still due
    bool observed = false;  // its reward is known; waiting for the next state
    StateKey state = 0;
    int action = 0;
    double reward = 0.0;
    double payload_kg = 0.0;
  };

  StateKey observe_state(const DecisionContext& ctx) const;
  ActionValues& values(std::size_t agv, StateKey state);
  void update(std::size_t agv, const AgentStep& step, double target);
  int choose_action(const ActionValues& q);
  const std::vector<double>& route_distances_m(NodeIndex goal);

  const Layout* layout_;  // not owned
  QLearningConfig config_;
  std::mt19937_64 rng_;
  RoutePlanner planner_;
  std::unordered_map<NodeIndex, std::vector<double>> route_to_goal_m_;
  EnergyModel energy_;
  MotionConfig motion_;
  std::vector<QTable> tables_;
  std::vector<AgentStep> steps_;
  std::vector<RewardTerms> last_rewards_;
  bool training_ = true;
  double epsilon_ = 0.0;
  double episode_reward_ = 0.0;
  std::size_t training_episodes_ = 0;
};

}  // namespace agvsim
