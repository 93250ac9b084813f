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
#include <optional>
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

// A sampled batch for one agent's critic. Samples drawn with replacement
// from a store that holds about as many transitions of the agent as a batch
// repeat snapshots, so the batch keeps each distinct snapshot once and says
// per sample which column to read: the critic's first layer, most of the
// work, then runs over distinct columns only (exactly: it is linear). The
// columns are ordered [o only | o and o' | o' only], so the snapshots seen as
// o and those seen as o' are each one contiguous block. Joint blocks stack
// agent 0's rows first; float, as the networks are.
struct JointBatch {
  Eigen::MatrixXf snapshot_observations;  // (N * observation_dim) x distinct snapshots
  Eigen::MatrixXf snapshot_actions;       // (N * action_dim) x distinct snapshots
  Eigen::Index from_columns = 0;          // columns [0, from_columns) are seen as o
  Eigen::Index first_to_column = 0;       // columns [first_to_column, end) are seen as o'
  std::vector<Eigen::Index> from;         // per sample: its o, a among the o columns
  std::vector<Eigen::Index> to;           // per sample: its o', a' among the o' columns
  Eigen::RowVectorXf rewards;             // 1 x batch
  Eigen::RowVectorXf dones;               // 1 x batch: 1 where the episode ended
  // 1 x batch: the discount of each sample's next value (gamma^dt when
  // decisions come at irregular times, a semi-MDP); negative where the
  // learner's own MaddpgConfig::discount applies.
  Eigen::RowVectorXf discounts;
  // Per column, per agent, where the 1 of the agent's action block is (-1:
  // the block is zero), column c's N entries from c * N: the learner then
  // gathers columns of the critic's weights instead of multiplying the
  // one-hot block (1/5 of the work of that block, and its gradient a
  // scatter-add). Empty when some block in the batch is not one-hot.
  std::vector<std::int32_t> snapshot_action_indices;

  Eigen::Index size() const { return rewards.cols(); }
  Eigen::Index to_columns() const { return snapshot_observations.cols() - first_to_column; }
  // One column per sample (tests and inspection; the learner reads the blocks).
  Eigen::MatrixXf observations() const;       // (N * observation_dim) x batch
  Eigen::MatrixXf actions() const;            // (N * action_dim) x batch
  Eigen::MatrixXf next_observations() const;  // (N * observation_dim) x batch
  Eigen::MatrixXf next_actions() const;       // (N * action_dim) x batch: the latest actions at o'
};

// A batch whose samples each have snapshots of their own, from one column
// per sample of o, a, r, o', a', done.
// It carries no action indices (the learner multiplies the action block).
JointBatch dense_joint_batch(const Eigen::MatrixXf& observations, const Eigen::MatrixXf& actions,
                             const Eigen::RowVectorXf& rewards,
                             const Eigen::MatrixXf& next_observations,
                             const Eigen::MatrixXf& next_actions, const Eigen::RowVectorXf& dones);

class JointExperience {
 public:
  using SnapshotId = std::uint64_t;
  explicit JointExperience(const JointExperienceConfig& config);

  // observations: observation_dim x N, actions: action_dim x N (stored as float).
  SnapshotId add_snapshot(const Eigen::MatrixXd& observations, const Eigen::MatrixXd& actions);
  // discount: the next value's discount for this transition (see
  // JointBatch::discounts); none = the learner's per-step discount.
  void add_transition(std::size_t agent, SnapshotId from, SnapshotId to, double reward, bool done,
                      std::optional<double> discount = std::nullopt);
  // Transitions of the agent whose snapshots are still stored.
  std::size_t transition_count(std::size_t agent);
  // batch transitions of the agent, uniformly with replacement; needs transition_count > 0.
  JointBatch sample(std::size_t agent, std::size_t batch, std::mt19937_64& rng);
  // The same draw into `out`, reusing its storage (fresh pages for a
  // 30-agent batch cost about as much as filling them).
  void sample(std::size_t agent, std::size_t batch, std::mt19937_64& rng, JointBatch& out);

  const JointExperienceConfig& config() const { return config_; }

 private:
  struct Transition {
    SnapshotId from;
    SnapshotId to;
    double reward;
    bool done;
    double discount;  // negative: the learner's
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
  // sample()'s scratch, per slot: how the batch uses it, then its column;
  // all zero between calls.
  std::vector<std::uint8_t> slot_use_;
  std::vector<Eigen::Index> slot_column_;
  std::vector<Eigen::Index> picked_;  // sample()'s transition draws
  // Per slot the agents' action indices (JointBatch::snapshot_action_indices)
  // and whether every block of the slot is one-hot or zero.
  std::vector<std::int32_t> action_indices_;
  std::vector<std::uint8_t> one_hot_;
};

}  // namespace agvsim::learning
