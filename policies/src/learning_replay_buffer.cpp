// Joint experience replay for MADDPG.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017.
#include "agvsim/policies/learning/replay_buffer.hpp"

#include <cassert>

namespace agvsim::learning {

ReplayBuffer::ReplayBuffer(const ReplayBufferConfig& config) : capacity_(config.capacity) {
  assert(capacity_ > 0 && !config.agents.empty());
  const auto columns = static_cast<Eigen::Index>(capacity_);
  for (const AgentSpaceDims& dims : config.agents) {
    assert(dims.observation_dim > 0 && dims.action_dim > 0);
    agents_.push_back(AgentStorage{
        .observations = Eigen::MatrixXd::Zero(dims.observation_dim, columns),
        .actions = Eigen::MatrixXd::Zero(dims.action_dim, columns),
        .rewards = Eigen::RowVectorXd::Zero(columns),
        .next_observations = Eigen::MatrixXd::Zero(dims.observation_dim, columns),
        .dones = Eigen::RowVectorXd::Zero(columns),
    });
  }
}

void ReplayBuffer::add(std::span<const AgentTransition> joint_transition) {
  assert(joint_transition.size() == agents_.size());
  const auto slot = static_cast<Eigen::Index>(next_slot_);
  for (std::size_t a = 0; a < agents_.size(); ++a) {
    AgentStorage& store = agents_[a];
    const AgentTransition& t = joint_transition[a];
    assert(t.observation.size() == store.observations.rows());
    assert(t.next_observation.size() == store.next_observations.rows());
    assert(t.action.size() == store.actions.rows());
    store.observations.col(slot) = t.observation;
    store.actions.col(slot) = t.action;
    store.rewards(slot) = t.reward;
    store.next_observations.col(slot) = t.next_observation;
    store.dones(slot) = t.done ? 1.0 : 0.0;
  }
  next_slot_ = (next_slot_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

TransitionBatch ReplayBuffer::sample(std::size_t batch_size, std::mt19937_64& rng) const {
  assert(size_ > 0 && batch_size > 0);
  TransitionBatch batch;
  std::uniform_int_distribution<Eigen::Index> draw(0, static_cast<Eigen::Index>(size_) - 1);
  batch.indices.resize(batch_size);
  for (Eigen::Index& index : batch.indices) index = draw(rng);
  // Before the first wrap the stored slots are 0..size-1; after it all slots
  // are stored, so the same draw covers both cases.
  for (const AgentStorage& store : agents_) {
    batch.agents.push_back(AgentBatch{
        .observations = store.observations(Eigen::all, batch.indices),
        .actions = store.actions(Eigen::all, batch.indices),
        .rewards = store.rewards(batch.indices),
        .next_observations = store.next_observations(Eigen::all, batch.indices),
        .dones = store.dones(batch.indices),
    });
  }
  return batch;
}

}  // namespace agvsim::learning
