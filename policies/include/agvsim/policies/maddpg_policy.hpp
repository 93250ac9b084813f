// `maddpg` and `eps-maddpg`: MADDPG (Lowe et al. 2017) trained inside the
// engine, and the paper's Algorithm 1 on top of it (with probability epsilon
// a uniformly random action, else the actor's action with exploration noise,
// here the Gumbel-softmax sample the reference implementation explores with).
//
// The engine is event-driven, so each AGV decides on its own clock (at
// nodes). The critic's joint observation and joint action are the latest
// observation and action of every AGV at the moment agent i decides
// (joint_experience.hpp). Reward: the paper's Eq. 4 (reward.hpp), with the
// payload the AGV carried when it decided.
//
// Invalid actions (no edge in their sector; halt is always valid) are masked
// (Huang & Ontañón 2022): the observation carries their mask at
// ObservationBuilder::kMaskRow, the constructor points MaddpgConfig::mask_row
// there, so the learner masks the logits when acting, in TD targets and in
// the actor's update; epsilon's random action is uniform over valid ones.
// A run cut short (Transition::truncated) closes the open transition with
// done = false, so the TD target bootstraps from where the AGV stands.
// docs/learning.md describes the observation, the reward terms and the
// training schedule.
#pragma once

#include "agvsim/policies/learning/joint_experience.hpp"
#include "agvsim/policies/learning/maddpg.hpp"
#include "agvsim/policies/learning_policy.hpp"
#include "agvsim/policies/observation.hpp"
#include "agvsim/policies/reward.hpp"

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace agvsim {

struct MaddpgPolicyConfig {
  learning::MaddpgConfig maddpg;
  ObservationConfig observation;
  // Eq. 4 with Table 2's weights, but 0 rather than +50 when nothing was hit:
  // a constant +10 a step would make long episodes worth more than short ones.
  RewardConfig reward = [] {
    RewardConfig r;
    r.no_collision_value = 0.0;
    return r;
  }();
  double epsilon = 0.0;  // 0: plain MADDPG; the paper tries 0.01, 0.05, 0.1
  // Every AGV's transitions share the snapshots: 65,536 leave ~2,000 per AGV
  // for 30 AGVs (above min_transitions), ~330 MB of floats.
  std::size_t snapshot_capacity = 65'536;
  // Update rounds every `update_every` joint steps, a joint step being one
  // transition per AGV (the reference trains every 100 environment steps).
  std::size_t update_every = 100;
  std::size_t min_transitions = 1024;   // an agent learns once it has this many
  std::uint64_t seed = 1;
};

class MaddpgPolicy final : public LearningPolicy {
 public:
  MaddpgPolicy(const Layout& layout, MaddpgPolicyConfig config, std::string name);
  ~MaddpgPolicy() override;

  std::string_view name() const override { return name_; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;
  void observe(const Transition& transition) override;
  void end_run(const WorldView& world) override;

  void set_training(bool training) override { training_ = training; }
  bool training() const override { return training_; }
  double episode_reward() const override { return episode_reward_; }
  double exploration_rate() const override { return training_ ? config_.epsilon : 0.0; }
  std::size_t agent_count() const override { return learner_ ? learner_->agent_count() : 0; }
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  const MaddpgPolicyConfig& config() const { return config_; }
  std::size_t updates() const { return updates_; }
  const learning::MaddpgUpdateStats& last_update() const { return last_update_; }
  // The replay store, null until the first training run (inspection, tests).
  learning::JointExperience* experience() { return experience_.get(); }

 private:
  struct AgentState {
    std::optional<learning::JointExperience::SnapshotId> from;  // the open transition
    std::optional<double> reward;  // observed, waiting for the next snapshot
    double last_speed_mps = 0.0;
    double payload_kg = 0.0;  // carried at the last decision: what the move cost
  };
  void ensure_learner(std::size_t agents);
  void refresh_observation(std::size_t agent);
  void close_transition(std::size_t agent, bool done);
  void train_round();

  const Layout* layout_;
  MaddpgPolicyConfig config_;
  std::string name_;
  std::mt19937_64 rng_;
  ObservationBuilder observations_;
  EnergyModel energy_;
  std::unique_ptr<learning::MaddpgLearner> learner_;
  std::unique_ptr<learning::JointExperience> experience_;
  const WorldView* world_ = nullptr;  // valid between start_run and end_run
  Eigen::MatrixXd joint_observation_;  // observation_dim x N, each AGV's latest
  Eigen::MatrixXd joint_action_;       // 5 x N, each AGV's latest action, one-hot
  std::vector<AgentState> agents_;
  bool training_ = true;
  double episode_reward_ = 0.0;
  std::size_t transitions_since_update_ = 0;
  std::size_t updates_ = 0;
  learning::MaddpgUpdateStats last_update_;
};

}  // namespace agvsim
