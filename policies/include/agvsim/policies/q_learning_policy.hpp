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
//
// Invalid actions (no edge in that sector, resolve_action; halt is always
// valid) are masked out of the random choice, the greedy argmax and the max
// of the TD target (S. Huang, S. Ontañón, "A Closer Look at Invalid Action
// Masking in Policy Gradient Algorithms", FLAIRS 2022): their values would
// otherwise only ever learn "this hits a wall", at the price of exploration.
// A transition cut short by a limit (Transition::truncated) is not terminal:
// its target bootstraps from the state where the AGV stands (Pardo et al.,
// "Time Limits in Reinforcement Learning", ICML 2018).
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

  // A state and which actions are valid there (bit i: kAllActions[i]).
  struct StateView {
    StateKey key = 0;
    unsigned valid = 0;
  };

  StateView observe_state(const WorldView& world, std::size_t agv, NodeIndex node,
                          double heading_rad, TaskPhase phase) const;
  ActionValues& values(std::size_t agv, StateKey state);
  // max over the valid actions of the state's values (creating its row).
  double max_valid(std::size_t agv, const StateView& state);
  // The value of the state the AGV stands in now, for a run cut short.
  double bootstrap_value(std::size_t agv);
  void update(std::size_t agv, const AgentStep& step, double target);
  int choose_action(const ActionValues& q, unsigned valid);
  const std::vector<double>& route_distances_m(NodeIndex goal);

  const Layout* layout_;  // not owned
  const WorldView* world_ = nullptr;  // valid between start_run and end_run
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
