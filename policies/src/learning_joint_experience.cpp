#include "agvsim/policies/learning/joint_experience.hpp"

#include <cassert>

namespace agvsim::learning {

JointExperience::JointExperience(const JointExperienceConfig& config)
    : config_(config),
      observations_(static_cast<Eigen::Index>(config.agents) * config.observation_dim,
                    static_cast<Eigen::Index>(config.snapshot_capacity)),
      actions_(static_cast<Eigen::Index>(config.agents) * config.action_dim,
               static_cast<Eigen::Index>(config.snapshot_capacity)),
      transitions_(config.agents) {
  assert(config.snapshot_capacity > 0 && config.agents > 0);
}

JointExperience::SnapshotId JointExperience::add_snapshot(const Eigen::MatrixXd& observations,
                                                          const Eigen::MatrixXd& actions) {
  assert(observations.rows() == config_.observation_dim &&
         observations.cols() == static_cast<Eigen::Index>(config_.agents));
  assert(actions.rows() == config_.action_dim && actions.cols() == observations.cols());
  const SnapshotId id = next_id_++;
  // Column-major: reshaping stacks agent 0's observation first.
  observations_.col(slot(id)) = observations.reshaped().cast<float>();
  actions_.col(slot(id)) = actions.reshaped().cast<float>();
  return id;
}

void JointExperience::add_transition(std::size_t agent, SnapshotId from, SnapshotId to,
                                     double reward, bool done) {
  assert(from <= to && to < next_id_);
  transitions_.at(agent).push_back({from, to, reward, done});
}

void JointExperience::drop_expired(std::size_t agent) {
  const SnapshotId oldest = next_id_ > config_.snapshot_capacity ? next_id_ - config_.snapshot_capacity : 0;
  auto& list = transitions_.at(agent);
  while (!list.empty() && list.front().from < oldest) list.pop_front();
}

std::size_t JointExperience::transition_count(std::size_t agent) {
  drop_expired(agent);
  return transitions_.at(agent).size();
}

JointBatch JointExperience::sample(std::size_t agent, std::size_t batch, std::mt19937_64& rng) {
  JointBatch out;
  sample(agent, batch, rng, out);
  return out;
}

void JointExperience::sample(std::size_t agent, std::size_t batch, std::mt19937_64& rng,
                             JointBatch& out) {
  drop_expired(agent);
  const auto& list = transitions_.at(agent);
  assert(!list.empty());
  std::uniform_int_distribution<std::size_t> pick(0, list.size() - 1);
  const auto b = static_cast<Eigen::Index>(batch);
  // resize() keeps the allocation when the size does not change.
  out.observations.resize(observations_.rows(), b);
  out.actions.resize(actions_.rows(), b);
  out.rewards.resize(b);
  out.next_observations.resize(observations_.rows(), b);
  out.next_actions.resize(actions_.rows(), b);
  out.dones.resize(b);
  for (Eigen::Index c = 0; c < b; ++c) {
    const Transition& t = list[pick(rng)];
    out.observations.col(c) = observations_.col(slot(t.from));
    out.actions.col(c) = actions_.col(slot(t.from));
    out.next_observations.col(c) = observations_.col(slot(t.to));
    out.next_actions.col(c) = actions_.col(slot(t.to));
    out.rewards[c] = static_cast<float>(t.reward);
    out.dones[c] = t.done ? 1.0f : 0.0f;
  }
}

}  // namespace agvsim::learning
