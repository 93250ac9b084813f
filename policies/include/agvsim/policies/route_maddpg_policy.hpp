// `maddpg` and `eps-maddpg` with route-level actions (the default; `--actions
// paper` keeps the paper's five motions, maddpg_policy.hpp): MADDPG (Lowe et
// al. 2017) whose centralised critic sees the deciding AGV and its
// `critic_neighbours` nearest AGVs (their latest observations and actions), a
// fixed-size input whatever the fleet, and the paper's Algorithm 1 (with
// probability epsilon a uniformly random valid action) on top.
//
// One actor and one critic for the whole fleet (the AGVs are alike), over the
// egocentric features of route_features.hpp, so a model trained with 30 AGVs
// drives 10 or 60 on any layout. The actor's logits are masked and shifted by
// the planner's prior (MaddpgConfig::mask_row, prior_row), so the untrained
// policy drives like `shortest` and learning improves on it. Semi-MDP: each
// transition's next value is discounted by discount_per_s ^ dt; runs cut
// short are bootstrapped. docs/learning.md has the details.
#pragma once

#include "agvsim/policies/learning/joint_experience.hpp"
#include "agvsim/policies/learning/maddpg.hpp"
#include "agvsim/policies/learning_policy.hpp"
#include "agvsim/policies/route_actions.hpp"
#include "agvsim/policies/route_features.hpp"
#include "agvsim/policies/route_reward.hpp"

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace agvsim {

struct RouteMaddpgConfig {
  learning::MaddpgConfig maddpg = [] {
    learning::MaddpgConfig c;  // Table 2's rates, tau; gamma is per second (reward.energy)
    c.batch_size = 256;        // small: updates come every few dozen decisions
    c.share_parameters = true;
    c.actor_output_init_scale = 0.01;
    c.residual_logit_bound = 1.0;
    c.actor_learning_rate = 1e-3;
    c.actor_delay_updates = 200;
    return c;
  }();
  RouteActionConfig actions;
  RouteFeatureConfig features = [] {
    RouteFeatureConfig f;
    f.prior_temperature_m = 0.5;  // the untrained actor's choices are the prior's, with little noise
    return f;
  }();
  LearnerRewardConfig reward;
  double epsilon = 0.0;  // 0: plain MADDPG; the paper tries 0.01, 0.05, 0.1
  std::size_t critic_neighbours = 3;
  std::size_t snapshot_capacity = 50'000;
  std::size_t update_every = 32;       // transitions between two updates
  std::size_t min_transitions = 512;   // no update before this many
  bool share_parameters = true;        // false: a learner per AGV (ablation)
  bool mask_actions = true;            // false: no mask (ablation)
  bool use_prior = true;               // false: no planner prior (ablation)
  std::uint64_t seed = 1;
};

class RouteMaddpgPolicy final : public LearningPolicy {
 public:
  RouteMaddpgPolicy(const Layout& layout, RouteMaddpgConfig config, std::string name);
  ~RouteMaddpgPolicy() override;

  std::string_view name() const override { return name_; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;
  void observe(const Transition& transition) override;
  void end_run(const WorldView& world) override;

  void set_training(bool training) override { training_ = training; }
  bool training() const override { return training_; }
  double episode_reward() const override { return episode_reward_; }
  double exploration_rate() const override { return training_ ? config_.epsilon : 0.0; }
  std::size_t agent_count() const override { return config_.share_parameters ? 0 : learners_.size(); }
  bool portable() const override { return config_.share_parameters; }
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const RouteMaddpgConfig& config() const { return config_; }
  std::size_t updates() const { return updates_; }
  Eigen::Index observation_dim() const { return dim_; }

 private:
  struct AgentState {
    std::optional<learning::JointExperience::SnapshotId> from;  // the open transition
    std::optional<double> reward;  // observed since the decision
    double decided_s = 0.0;
    double payload_kg = 0.0;
  };
  struct Learner {
    std::unique_ptr<learning::MaddpgLearner> networks;
    std::unique_ptr<learning::JointExperience> experience;
    std::size_t since_update = 0;
  };
  Learner& learner_for(std::size_t agv);
  void ensure_learners(std::size_t agvs);
  // The deciding AGV's column first, then its nearest AGVs' latest observations and actions.
  void local_group(std::size_t agv, Eigen::MatrixXd& observations, Eigen::MatrixXd& actions) const;
  void close(std::size_t agv, bool done);
  void refresh_features(std::size_t agv);

  const Layout* layout_;
  RouteMaddpgConfig config_;
  std::string name_;
  std::mt19937_64 rng_;
  RouteActionSpace actions_;
  LearnerReward reward_;
  Eigen::Index dim_;
  std::vector<Learner> learners_;  // one when shared
  const WorldView* world_ = nullptr;  // valid between start_run and end_run
  Eigen::MatrixXd latest_observation_;  // dim x fleet
  Eigen::MatrixXd latest_action_;       // actions x fleet, one-hot
  std::vector<AgentState> agents_;
  bool training_ = true;
  double episode_reward_ = 0.0;
  std::size_t updates_ = 0;
  learning::JointBatch batch_;
};

}  // namespace agvsim
