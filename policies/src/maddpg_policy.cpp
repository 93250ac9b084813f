#include "agvsim/policies/maddpg_policy.hpp"

#include "agvsim/policies/learning/gumbel_softmax.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace agvsim {

MaddpgPolicy::MaddpgPolicy(const Layout& layout, MaddpgPolicyConfig config, std::string name)
    : layout_(&layout),
      config_(std::move(config)),
      name_(std::move(name)),
      rng_(config_.seed),
      observations_(layout, config_.observation) {
  config_.maddpg.mask_row = ObservationBuilder::kMaskRow;
}

MaddpgPolicy::~MaddpgPolicy() = default;

void MaddpgPolicy::ensure_learner(std::size_t agents) {
  if (learner_ && learner_->agent_count() == agents) return;
  if (learner_) {
    throw std::invalid_argument("this " + name_ + " policy was trained for " +
                                std::to_string(learner_->agent_count()) + " AGVs, not " +
                                std::to_string(agents));
  }
  learner_ = std::make_unique<learning::MaddpgLearner>(agents, observations_.dim(), kActionCount,
                                                       config_.maddpg, rng_);
}

void MaddpgPolicy::start_run(const WorldView& world) {
  world_ = &world;
  energy_ = world.energy();
  const std::size_t n = world.agv_count();
  ensure_learner(n);
  if (training_ && !experience_) {
    experience_ = std::make_unique<learning::JointExperience>(learning::JointExperienceConfig{
        n, observations_.dim(), kActionCount, config_.snapshot_capacity});
  }
  agents_.assign(n, AgentState{});
  joint_observation_.setZero(observations_.dim(), static_cast<Eigen::Index>(n));
  joint_action_.setZero(kActionCount, static_cast<Eigen::Index>(n));
  joint_action_.row(static_cast<Eigen::Index>(Action::halt)).setOnes();
  for (std::size_t j = 0; j < n; ++j) refresh_observation(j);
  episode_reward_ = 0.0;
}

void MaddpgPolicy::refresh_observation(std::size_t agent) {
  observations_.build(*world_, agent, agents_[agent].last_speed_mps,
                      joint_observation_.col(static_cast<Eigen::Index>(agent)));
}

Decision MaddpgPolicy::decide(const DecisionContext& ctx) {
  const auto i = static_cast<Eigen::Index>(ctx.agv);
  refresh_observation(ctx.agv);
  const Eigen::MatrixXf logits = learner_->actor_logits(ctx.agv, joint_observation_.col(i).cast<float>());
  Eigen::Index choice = 0;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (training_ && config_.epsilon > 0.0 && unit(rng_) < config_.epsilon) {
    const auto valid = joint_observation_.col(i).segment(ObservationBuilder::kMaskRow, kActionCount);
    std::array<Eigen::Index, kActionCount> allowed{};
    int count = 0;
    for (Eigen::Index a = 0; a < kActionCount; ++a) {
      if (valid[a] > 0.5) allowed[static_cast<std::size_t>(count++)] = a;
    }
    assert(count > 0);  // halt is always valid
    choice = allowed[static_cast<std::size_t>(std::uniform_int_distribution<int>(0, count - 1)(rng_))];
  } else if (training_) {
    learning::gumbel_softmax(logits, config_.maddpg.gumbel_temperature, rng_).col(0).maxCoeff(&choice);
  } else {
    logits.col(0).maxCoeff(&choice);
  }
  agents_[ctx.agv].payload_kg = ctx.payload_kg;
  joint_action_.col(i).setZero();
  joint_action_(choice, i) = 1.0;
  if (training_) {
    const auto snapshot = experience_->add_snapshot(joint_observation_, joint_action_);
    AgentState& me = agents_[ctx.agv];
    if (me.from && me.reward) {
      experience_->add_transition(ctx.agv, *me.from, snapshot, *me.reward, false);
      ++transitions_since_update_;
    }
    me.from = snapshot;
    me.reward.reset();
    if (transitions_since_update_ >= config_.update_every * agents_.size()) train_round();
  }
  return Decision::act(kAllActions[static_cast<std::size_t>(choice)]);
}

void MaddpgPolicy::observe(const Transition& t) {
  AgentState& me = agents_.at(t.agv);
  me.last_speed_mps = t.speed_mps;
  const NodeIndex goal = t.goal != kNoNode ? t.goal : t.to;
  const RewardContext rc = make_reward_context(*layout_, t, goal, observations_.distances_to(goal),
                                               world_->motion(), energy_, me.payload_kg);
  const double r = compute_reward(config_.reward, t, rc).total;
  episode_reward_ += r;
  me.reward = me.reward.value_or(0.0) + r;
  // Cut short with work left: not terminal, the snapshot now is the next state.
  if (t.episode_done) close_transition(t.agv, !t.truncated);
}

void MaddpgPolicy::close_transition(std::size_t agent, bool done) {
  AgentState& me = agents_[agent];
  if (!training_ || !me.from || !me.reward) return;
  refresh_observation(agent);
  const auto snapshot = experience_->add_snapshot(joint_observation_, joint_action_);
  experience_->add_transition(agent, *me.from, snapshot, *me.reward, done);
  ++transitions_since_update_;
  me.from.reset();
  me.reward.reset();
}

void MaddpgPolicy::train_round() {
  transitions_since_update_ = 0;
  learning::JointBatch batch;
  for (std::size_t j = 0; j < agents_.size(); ++j) {
    if (experience_->transition_count(j) < config_.min_transitions) continue;
    experience_->sample(j, config_.maddpg.batch_size, rng_, batch);
    last_update_ = learner_->update(j, batch, rng_);
    ++updates_;
  }
}

void MaddpgPolicy::end_run(const WorldView& /*world*/) {
  // Every AGV that finished its work closed its transition as terminal when
  // it did; one still open here was cut short between a transition and its
  // next decision (loading, say), so it is not terminal either.
  for (std::size_t j = 0; j < agents_.size(); ++j) close_transition(j, false);
  world_ = nullptr;
}

}  // namespace agvsim
