// `qlearning` with route-level actions (the default; `--actions paper` keeps
// the paper's five motions, q_learning_policy.hpp): Q-learning (Watkins &
// Dayan 1992) over the actions of route_actions.hpp, as a tabular residual
// over the planner's prior,
//
//   Q(s, a) = -prior_m(a) * prior_per_m + delta[key(s)][a],
//
// with key(s) the compact egocentric state of route_features.hpp and one
// delta table shared by the whole fleet (or one per AGV, the ablation), so a
// table learnt with 30 AGVs drives 10 or 60 on any layout. Semi-MDP updates
// with discount_per_s ^ dt, bootstrapped when a run is cut short; actions
// masked in the choice and in the max. docs/learning.md has the details.
#pragma once

#include "agvsim/policies/learning_policy.hpp"
#include "agvsim/policies/route_actions.hpp"
#include "agvsim/policies/route_reward.hpp"

#include <array>
#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>
#include <vector>

namespace agvsim {

struct RouteQLearningConfig {
  RouteActionConfig actions;
  LearnerRewardConfig reward;
  double learning_rate = 0.15;  // Table 2
  // epsilon in training episode e: max(epsilon_min, epsilon_start * epsilon_decay^e);
  // random actions are uniform over the valid ones.
  double epsilon_start = 0.1;
  double epsilon_decay_per_episode = 0.95;
  double epsilon_min = 0.02;
  bool share_parameters = true;  // false: one table per AGV (ablation)
  bool mask_actions = true;      // false: every action may be chosen (ablation)
  bool use_prior = true;         // false: Q starts at 0 everywhere (ablation)
  // Safe policy improvement with baseline bootstrapping (Laroche, Trichelair &
  // Tachet des Combes, "Safe Policy Improvement with Baseline Bootstrapping",
  // ICML 2019): greedy play leaves the prior's action for another only where
  // both were tried at least this often in that state key, and the TD
  // target's max runs over the same actions; 0 disables it.
  std::uint32_t min_visits = 10;
  std::uint64_t seed = 1;
};

class RouteQLearningPolicy final : public LearningPolicy {
 public:
  using ActionValues = std::array<double, kRouteActionCount>;
  struct Entry {
    ActionValues delta{};
    std::array<std::uint32_t, kRouteActionCount> visits{};
  };
  using QTable = std::unordered_map<std::uint64_t, Entry>;

  RouteQLearningPolicy(const Layout& layout, RouteQLearningConfig config = {});
  std::string_view name() const override { return "qlearning"; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;
  void observe(const Transition& transition) override;
  void end_run(const WorldView& world) override;

  void set_training(bool training) override { training_ = training; }
  bool training() const override { return training_; }
  double episode_reward() const override { return episode_reward_; }
  double exploration_rate() const override { return epsilon_; }
  std::size_t agent_count() const override { return config_.share_parameters ? 0 : tables_.size(); }
  bool portable() const override { return config_.share_parameters; }
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const RouteQLearningConfig& config() const { return config_; }
  const std::vector<QTable>& tables() const { return tables_; }
  // Q(s, a) for every action at this choice (masked actions included), for tests.
  ActionValues q_values(std::size_t agv, const RouteChoice& choice, TaskPhase phase, double payload_kg = 0.0);
  // The semi-MDP target r + discount(dt) * max over valid a' of Q(s', a').
  double target(double reward, double duration_s, const ActionValues& next, const std::vector<int>& next_allowed) const;
  // The actions a greedy choice may take here (SPIBB, see the config): the
  // prior's choice, plus every valid action tried at least min_visits times
  // in this key when the prior's own choice was too.
  std::vector<int> greedy_candidates(std::size_t agv, const RouteChoice& choice, std::uint64_t key,
                                     const ActionValues& prior) const;

 private:
  struct AgentStep {
    bool open = false;
    std::uint64_t key = 0;
    int action = 0;
    double prior_q = 0.0;  // the prior part of Q(s, a)
    double reward = 0.0;   // summed over the transitions since the decision
    bool observed = false;
    double decided_s = 0.0;
    double payload_kg = 0.0;
    double potential = 0.0;  // Phi at the decision (route_reward.hpp)
  };
  QTable& table(std::size_t agv);
  std::array<double, kRouteActionCount> prior_q(const RouteChoice& choice, double payload_kg) const;
  std::vector<int> allowed(const RouteChoice& choice) const;
  int choose(const ActionValues& q, const RouteChoice& choice, const std::vector<int>& candidates);
  void learn(std::size_t agv, AgentStep& step, double target_value);
  // Phi(s) + max Q(s, .) where the AGV stands (a run cut short).
  double bootstrap_value(std::size_t agv, double payload_kg);

  const Layout* layout_;
  RouteQLearningConfig config_;
  std::mt19937_64 rng_;
  RouteActionSpace actions_;
  LearnerReward reward_;
  EnergyModel energy_;
  std::vector<QTable> tables_;  // one when shared
  std::vector<AgentStep> steps_;
  const WorldView* world_ = nullptr;  // valid between start_run and end_run
  bool training_ = true;
  double epsilon_ = 0.0;
  double episode_reward_ = 0.0;
  std::size_t training_episodes_ = 0;
};

}  // namespace agvsim
