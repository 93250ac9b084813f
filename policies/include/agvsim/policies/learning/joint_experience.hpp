// Experience replay for MADDPG in an event-driven world.
//
// MADDPG's critic (Lowe et al. 2017) scores an agent's action together with
// every agent's observation and action at the same moment. In agvsim the AGVs
// decide asynchronously, each at its own nodes, so a transition of agent i
// runs from one of its decisions to its next, while the others are somewhere
// mid-move. We store a *snapshot* of the joint observation and the joint
// action (each agent's latest) at every decision, and per agent the
// transitions as (from snapshot, to snapshot, reward, done). A snapshot is
// stored once however many transitions refer to it, which keeps the memory at
// N x (observation + action) numbers per decision instead of per agent.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

namespace agvsim::learning {

struct JointExperienceConfig {
  std::size_t agents = 1;
  Eigen::Index observation_dim = 1;
  Eigen::Index action_dim = 1;
  // The oldest snapshots (and the transitions that use them) are dropped beyond this.
  std::size_t snapshot_capacity = 20'000;
};

// A sampled batch for one agent's critic, one column per transition; the
// joint blocks stack agent 0's rows first. Float, as the networks are: a
// sample gathers 2 x N x (observation + action) numbers per column, and the
// critic's products read them again.
struct JointBatch {
  Eigen::MatrixXf observations;       // (N * observation_dim) x batch
  Eigen::MatrixXf actions;            // (N * action_dim) x batch
  Eigen::RowVectorXf rewards;         // 1 x batch
  Eigen::MatrixXf next_observations;  // (N * observation_dim) x batch
  Eigen::MatrixXf next_actions;       // (N * action_dim) x batch: the latest actions at o'
  Eigen::RowVectorXf dones;           // 1 x batch: 1 where the episode ended
};

class JointExperience {
 public:
  using SnapshotId = std::uint64_t;
  explicit JointExperience(const JointExperienceConfig& config);

  // observations: observation_dim x N, actions: action_dim x N (stored as float).
  SnapshotId add_snapshot(const Eigen::MatrixXd& observations, const Eigen::MatrixXd& actions);
  void add_transition(std::size_t agent, SnapshotId from, SnapshotId to, double reward, bool done);
  // Transitions of the agent whose snapshots are still stored.
  std::size_t transition_count(std::size_t agent);
  // batch transitions of the agent, uniformly with replacement; needs transition_count > 0.
  JointBatch sample(std::size_t agent, std::size_t batch, std::mt19937_64& rng);
  // The same draw into `out`, reusing its storage: a 30-agent batch of 1024
  // is about 10 MB, and fresh pages for it cost as much as filling them.
  void sample(std::size_t agent, std::size_t batch, std::mt19937_64& rng, JointBatch& out);

  const JointExperienceConfig& config() const { return config_; }

 private:
  struct Transition {
    SnapshotId from;
    SnapshotId to;
    double reward;
    bool done;
  };
  Eigen::Index slot(SnapshotId id) const {
    return static_cast<Eigen::Index>(id % config_.snapshot_capacity);
  }
  void drop_expired(std::size_t agent);

  JointExperienceConfig config_;
  Eigen::MatrixXf observations_;  // (N * observation_dim) x capacity
  Eigen::MatrixXf actions_;       // (N * action_dim) x capacity
  SnapshotId next_id_ = 0;
  std::vector<std::deque<Transition>> transitions_;
};

}  // namespace agvsim::learning
