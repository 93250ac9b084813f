// Fixed-capacity experience replay for N agents, sampled jointly: a MADDPG
// critic sees every agent's observation and action of the same time step, so
// one sample draws the same transition index for all agents.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017 (replay buffer of 1e6 transitions, uniform
// sampling with replacement as in the reference code).
//
// Storage and batches follow the Mlp convention: one column per transition.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <random>
#include <span>
#include <vector>

namespace agvsim::learning {

struct AgentSpaceDims {
  Eigen::Index observation_dim = 1;
  Eigen::Index action_dim = 1;  // one-hot or action probabilities
};

struct ReplayBufferConfig {
  std::size_t capacity = 1'000'000;  // MADDPG reference value
  std::vector<AgentSpaceDims> agents;
};

// What one agent saw, did and got in one time step.
struct AgentTransition {
  Eigen::VectorXd observation;
  Eigen::VectorXd action;
  double reward = 0.0;
  Eigen::VectorXd next_observation;
  bool done = false;
};

// One agent's share of a sampled batch, batch_size columns each.
struct AgentBatch {
  Eigen::MatrixXd observations;       // observation_dim x batch
  Eigen::MatrixXd actions;            // action_dim x batch
  Eigen::RowVectorXd rewards;         // 1 x batch
  Eigen::MatrixXd next_observations;  // observation_dim x batch
  Eigen::RowVectorXd dones;           // 1 x batch, 1.0 where the episode ended
};

struct TransitionBatch {
  std::vector<Eigen::Index> indices;  // storage slots drawn, shared by all agents
  std::vector<AgentBatch> agents;
};

class ReplayBuffer {
 public:
  // Allocates all storage up front: capacity columns per agent and field.
  explicit ReplayBuffer(const ReplayBufferConfig& config);

  // Stores one joint transition (one entry per agent, in config order); once
  // full, overwrites the oldest.
  void add(std::span<const AgentTransition> joint_transition);

  // batch_size transitions drawn uniformly, with replacement, from those
  // stored. Needs a non-empty buffer.
  TransitionBatch sample(std::size_t batch_size, std::mt19937_64& rng) const;

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t agent_count() const { return agents_.size(); }
  // Storage slot the next add() writes.
  std::size_t next_slot() const { return next_slot_; }

 private:
  struct AgentStorage {
    Eigen::MatrixXd observations;
    Eigen::MatrixXd actions;
    Eigen::RowVectorXd rewards;
    Eigen::MatrixXd next_observations;
    Eigen::RowVectorXd dones;
  };

  std::size_t capacity_;
  std::vector<AgentStorage> agents_;
  std::size_t size_ = 0;
  std::size_t next_slot_ = 0;
};

}  // namespace agvsim::learning
