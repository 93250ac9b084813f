// Joint experience replay for MADDPG with asynchronous decisions.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017 (uniform replay, sampled with replacement).
#include "agvsim/policies/learning/joint_experience.hpp"

#include <algorithm>
#include <cassert>
#include <numeric>

namespace agvsim::learning {
namespace {

// Writes the index of the 1 of each block of `width` rows of the column (-1
// for an all-zero block) to out; false if some block is neither.
template <typename Column>
bool one_hot_indices(const Column& column, Eigen::Index width, std::int32_t* out) {
  const Eigen::Index blocks = column.size() / width;
  for (Eigen::Index g = 0; g < blocks; ++g) {
    std::int32_t index = -1;
    for (Eigen::Index r = 0; r < width; ++r) {
      const auto value = column(g * width + r);
      if (value == 0) continue;
      if (value != 1 || index >= 0) return false;
      index = static_cast<std::int32_t>(r);
    }
    out[g] = index;
  }
  return true;
}

}  // namespace

JointExperience::JointExperience(const JointExperienceConfig& config)
    : config_(config),
      observations_(static_cast<Eigen::Index>(config.agents) * config.observation_dim,
                    static_cast<Eigen::Index>(config.snapshot_capacity)),
      actions_(static_cast<Eigen::Index>(config.agents) * config.action_dim,
               static_cast<Eigen::Index>(config.snapshot_capacity)),
      transitions_(config.agents),
      slot_use_(config.snapshot_capacity, 0),
      slot_column_(config.snapshot_capacity, 0),
      action_indices_(config.snapshot_capacity * config.agents, -1),
      one_hot_(config.snapshot_capacity, 0) {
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
  const auto s = static_cast<std::size_t>(slot(id));
  one_hot_[s] = one_hot_indices(actions_.col(slot(id)), config_.action_dim,
                                action_indices_.data() + s * config_.agents)
                    ? 1
                    : 0;
  return id;
}

void JointExperience::add_transition(std::size_t agent, SnapshotId from, SnapshotId to,
                                     double reward, bool done, std::optional<double> discount) {
  assert(from <= to && to < next_id_);
  assert(!discount || *discount >= 0.0);
  transitions_.at(agent).push_back({from, to, reward, done, discount.value_or(-1.0)});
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
  constexpr std::uint8_t kSeenAsFrom = 1, kSeenAsTo = 2;
  picked_.resize(batch);
  std::vector<Eigen::Index> slots;  // distinct, in first-use order
  for (Eigen::Index& t : picked_) {
    t = static_cast<Eigen::Index>(pick(rng));
    const Transition& tr = list[static_cast<std::size_t>(t)];
    for (const auto& [id, use] : {std::pair{tr.from, kSeenAsFrom}, std::pair{tr.to, kSeenAsTo}}) {
      const auto s = static_cast<std::size_t>(slot(id));
      if (slot_use_[s] == 0) slots.push_back(static_cast<Eigen::Index>(s));
      slot_use_[s] = static_cast<std::uint8_t>(slot_use_[s] | use);
    }
  }
  // Columns [o only | o and o' | o' only].
  std::vector<Eigen::Index> order;
  order.reserve(slots.size());
  for (const std::uint8_t group : {kSeenAsFrom, std::uint8_t{kSeenAsFrom | kSeenAsTo}, kSeenAsTo}) {
    if (group == kSeenAsTo) out.from_columns = static_cast<Eigen::Index>(order.size());
    if (group == (kSeenAsFrom | kSeenAsTo)) out.first_to_column = static_cast<Eigen::Index>(order.size());
    for (const Eigen::Index s : slots) {
      if (slot_use_[static_cast<std::size_t>(s)] == group) order.push_back(s);
    }
  }
  for (std::size_t c = 0; c < order.size(); ++c) {
    slot_column_[static_cast<std::size_t>(order[c])] = static_cast<Eigen::Index>(c);
  }
  const auto columns = static_cast<Eigen::Index>(order.size());
  // resize() keeps the allocation when the size does not change.
  out.snapshot_observations.resize(observations_.rows(), columns);
  out.snapshot_actions.resize(actions_.rows(), columns);
  bool one_hot = true;
  for (Eigen::Index c = 0; c < columns; ++c) {
    out.snapshot_observations.col(c) = observations_.col(order[static_cast<std::size_t>(c)]);
    out.snapshot_actions.col(c) = actions_.col(order[static_cast<std::size_t>(c)]);
    one_hot = one_hot && one_hot_[static_cast<std::size_t>(order[static_cast<std::size_t>(c)])] != 0;
  }
  const std::size_t n = config_.agents;
  out.snapshot_action_indices.clear();
  if (one_hot) {
    out.snapshot_action_indices.resize(order.size() * n);
    for (std::size_t c = 0; c < order.size(); ++c) {
      const std::int32_t* first = action_indices_.data() + static_cast<std::size_t>(order[c]) * n;
      std::copy(first, first + n, out.snapshot_action_indices.data() + c * n);
    }
  }
  out.from.resize(batch);
  out.to.resize(batch);
  out.rewards.resize(b);
  out.dones.resize(b);
  out.discounts.resize(b);
  for (Eigen::Index c = 0; c < b; ++c) {
    const auto k = static_cast<std::size_t>(c);
    const Transition& t = list[static_cast<std::size_t>(picked_[k])];
    out.from[k] = slot_column_[static_cast<std::size_t>(slot(t.from))];
    out.to[k] = slot_column_[static_cast<std::size_t>(slot(t.to))] - out.first_to_column;
    out.rewards[c] = static_cast<float>(t.reward);
    out.dones[c] = t.done ? 1.0f : 0.0f;
    out.discounts[c] = static_cast<float>(t.discount);
  }
  for (const Eigen::Index s : slots) slot_use_[static_cast<std::size_t>(s)] = 0;
}

Eigen::MatrixXf JointBatch::observations() const {
  return snapshot_observations(Eigen::all, from);
}

Eigen::MatrixXf JointBatch::actions() const { return snapshot_actions(Eigen::all, from); }

Eigen::MatrixXf JointBatch::next_observations() const {
  return snapshot_observations.rightCols(to_columns())(Eigen::all, to);
}

Eigen::MatrixXf JointBatch::next_actions() const {
  return snapshot_actions.rightCols(to_columns())(Eigen::all, to);
}

JointBatch dense_joint_batch(const Eigen::MatrixXf& observations, const Eigen::MatrixXf& actions,
                             const Eigen::RowVectorXf& rewards,
                             const Eigen::MatrixXf& next_observations,
                             const Eigen::MatrixXf& next_actions, const Eigen::RowVectorXf& dones) {
  const Eigen::Index b = rewards.cols();
  assert(observations.cols() == b && actions.cols() == b && next_observations.cols() == b &&
         next_actions.cols() == b && dones.cols() == b);
  JointBatch out;
  out.snapshot_observations.resize(observations.rows(), 2 * b);
  out.snapshot_observations << observations, next_observations;
  out.snapshot_actions.resize(actions.rows(), 2 * b);
  out.snapshot_actions << actions, next_actions;
  out.from_columns = b;
  out.first_to_column = b;
  out.from.resize(static_cast<std::size_t>(b));
  std::iota(out.from.begin(), out.from.end(), Eigen::Index{0});
  out.to = out.from;
  out.rewards = rewards;
  out.dones = dones;
  out.discounts = Eigen::RowVectorXf::Constant(b, -1.0f);
  return out;
}

}  // namespace agvsim::learning
