#include "agvsim/policies/learning/maddpg.hpp"

#include "agvsim/policies/learning/gumbel_softmax.hpp"
#include "agvsim/policies/learning/parameters.hpp"

#include "learning_kernels_eigen.hpp"

#include <cassert>
#include <stdexcept>
#include <string>

namespace agvsim::learning {
namespace {

const kernels::Table& kernels_of(const MaddpgConfig& config) {
  if (!config.kernel_isa) return kernels::selected();
  if (!kernels::supported(*config.kernel_isa)) {
    throw std::runtime_error(std::string("MADDPG: no ") + kernels::isa_name(*config.kernel_isa) +
                             " kernels in this build or on this CPU");
  }
  return *kernels::built(*config.kernel_isa);
}

}  // namespace

MaddpgLearner::MaddpgLearner(std::size_t agents, Eigen::Index observation_dim,
                             Eigen::Index action_dim, const MaddpgConfig& config,
                             std::mt19937_64& rng)
    : agents_(agents),
      observation_dim_(observation_dim),
      action_dim_(action_dim),
      config_(config),
      kernels_(&kernels_of(config)) {
  const auto n = static_cast<Eigen::Index>(agents);
  const Eigen::Index identity = config.share_parameters ? n : 0;
  const MlpConfig actor{observation_dim + identity, action_dim, config.hidden_dims};
  const MlpConfig critic{n * (observation_dim + action_dim) + identity, 1, config.hidden_dims};
  const std::size_t groups = config.share_parameters ? 1 : agents;
  for (std::size_t g = 0; g < groups; ++g) {
    Mlp a(actor, rng);
    Mlp c(critic, rng);
    a.set_kernels(*kernels_);
    c.set_kernels(*kernels_);
    auto& params = a.parameters();
    for (std::size_t p = params.size() - 2; p < params.size(); ++p) {
      params[p] *= static_cast<float>(config.actor_output_init_scale);
    }
    AdamConfig actor_adam;
    actor_adam.learning_rate = config.actor_learning_rate;
    AdamConfig critic_adam;
    critic_adam.learning_rate = config.critic_learning_rate;
    nets_.push_back(Networks{a, c, a, c, Adam(actor_adam, a.parameters()),
                             Adam(critic_adam, c.parameters()), 0});
    nets_.back().actor_optimizer.set_kernels(*kernels_);
    nets_.back().critic_optimizer.set_kernels(*kernels_);
  }
}

Eigen::MatrixXf MaddpgLearner::with_identity(std::size_t agent, const Eigen::MatrixXf& input) const {
  if (!config_.share_parameters) return input;
  const auto n = static_cast<Eigen::Index>(agents_);
  Eigen::MatrixXf out = Eigen::MatrixXf::Zero(input.rows() + n, input.cols());
  out.topRows(input.rows()) = input;
  out.row(input.rows() + static_cast<Eigen::Index>(agent)).setOnes();
  return out;
}

Eigen::MatrixXf MaddpgLearner::critic_first_preactivation(const Mlp& critic, std::size_t agent,
                                                          const Eigen::Ref<const Eigen::MatrixXf>& x,
                                                          const Eigen::Ref<const Eigen::MatrixXf>& a,
                                                          const std::int32_t* one_hot) const {
  assert(x.rows() == static_cast<Eigen::Index>(agents_) * observation_dim_ && a.cols() == x.cols());
  const Eigen::MatrixXf& w = critic.parameters()[0];
  Eigen::MatrixXf z;
  kernels::product(*kernels_, z, w.leftCols(x.rows()), false, x, false);
  if (one_hot != nullptr) {
    kernels_->add_one_hot_product(kernels::view(w.middleCols(x.rows(), a.rows())), one_hot,
                                  static_cast<Eigen::Index>(agents_), action_dim_, kernels::mutable_view(z));
  } else {
    kernels::product(*kernels_, z, w.middleCols(x.rows(), a.rows()), false, a, false, true);
  }
  Eigen::VectorXf shift = critic.parameters()[1].col(0);
  // The one-hot identity row of a shared critic selects one column of W0.
  if (config_.share_parameters) shift += w.col(x.rows() + a.rows() + static_cast<Eigen::Index>(agent));
  z.colwise() += shift;
  return z;
}

void MaddpgLearner::critic_first_layer_gradients(std::size_t agent, const Eigen::MatrixXf& delta,
                                                 const Eigen::Ref<const Eigen::MatrixXf>& x,
                                                 const Eigen::Ref<const Eigen::MatrixXf>& a,
                                                 const std::int32_t* one_hot, ParameterList& gradients) const {
  const Eigen::Index joint_rows = x.rows() + a.rows();
  const Eigen::Index identity = config_.share_parameters ? static_cast<Eigen::Index>(agents_) : 0;
  Eigen::MatrixXf& dw = gradients[0];
  dw.resize(delta.rows(), joint_rows + identity);
  auto dw_x = dw.leftCols(x.rows());
  kernels_->multiply(kernels::view(delta), false, kernels::view(x), true, kernels::mutable_view(dw_x), false);
  auto dw_a = dw.middleCols(x.rows(), a.rows());
  if (one_hot != nullptr) {
    kernels_->one_hot_outer_product(kernels::view(delta), one_hot, static_cast<Eigen::Index>(agents_),
                                    action_dim_, kernels::mutable_view(dw_a), false);
  } else {
    kernels_->multiply(kernels::view(delta), false, kernels::view(a), true, kernels::mutable_view(dw_a), false);
  }
  gradients[1] = delta.rowwise().sum();
  if (identity > 0) {
    dw.rightCols(identity).setZero();
    dw.col(joint_rows + static_cast<Eigen::Index>(agent)) = gradients[1].col(0);
  }
}

void MaddpgLearner::shape_logits(const Eigen::Ref<const Eigen::MatrixXf>& observations,
                                 Eigen::MatrixXf& logits) const {
  const Eigen::Index k = action_dim_;
  if (config_.residual_logit_bound > 0.0) {
    const auto c = static_cast<float>(config_.residual_logit_bound);
    logits = c * (logits / c).array().tanh();
  }
  if (config_.prior_row >= 0) logits += observations.middleRows(config_.prior_row, k);
  if (config_.mask_row >= 0) {
    // A large finite penalty, not -inf: softmax and its gradient stay finite.
    logits.array() -= kMaskedLogitPenalty * (1.0f - observations.middleRows(config_.mask_row, k).array());
  }
}

Eigen::MatrixXf MaddpgLearner::actor_logits(std::size_t agent,
                                            const Eigen::MatrixXf& observations) const {
  Eigen::MatrixXf logits = nets(agent).actor.predict(with_identity(agent, observations));
  shape_logits(observations, logits);
  return logits;
}

Eigen::RowVectorXf MaddpgLearner::critic_value(std::size_t agent, const Eigen::MatrixXf& x,
                                               const Eigen::MatrixXf& a) const {
  const Mlp& critic = nets(agent).critic;
  return critic.predict_from_first_preactivation(critic_first_preactivation(critic, agent, x, a, nullptr));
}

Eigen::RowVectorXf MaddpgLearner::td_targets(std::size_t agent, const JointBatch& batch,
                                             std::mt19937_64& rng) const {
  const Eigen::Index d = observation_dim_, k = action_dim_;
  const auto n = static_cast<Eigen::Index>(agents_);
  const auto i = static_cast<Eigen::Index>(agent);
  const Networks& net = nets(agent);
  const Eigen::Index to_columns = batch.to_columns();
  const auto next_x = batch.snapshot_observations.rightCols(to_columns);
  const auto next_a = batch.snapshot_actions.rightCols(to_columns);
  const std::int32_t* next_one_hot =
      batch.snapshot_action_indices.empty()
          ? nullptr
          : batch.snapshot_action_indices.data() + batch.first_to_column * static_cast<Eigen::Index>(agents_);
  // The others are mid-move at o' (they decide on their own clocks), so their
  // part of a' is what they are doing then: the stored latest actions. Only
  // agent i decides at o', with its target actor (one forward, not N); its
  // stored action is swapped for the sample in the pre-activation, W0 being
  // linear in the input.
  const Eigen::MatrixXf next_own = next_x.middleRows(i * d, d)(Eigen::all, batch.to);
  Eigen::MatrixXf logits = net.target_actor.predict(with_identity(agent, next_own));
  shape_logits(next_own, logits);
  const Eigen::MatrixXf sample = gumbel_softmax(logits, config_.gumbel_temperature, rng);
  Eigen::MatrixXf z0 =
      critic_first_preactivation(net.target_critic, agent, next_x, next_a, next_one_hot)(Eigen::all, batch.to);
  const Eigen::MatrixXf own_change = sample - next_a.middleRows(i * k, k)(Eigen::all, batch.to);
  kernels::product(*kernels_, z0, net.target_critic.parameters()[0].middleCols(n * d + i * k, k), false,
                   own_change, false, true);
  const Eigen::RowVectorXf next_q = net.target_critic.predict_from_first_preactivation(std::move(z0));
  const auto own = static_cast<float>(config_.discount);
  Eigen::RowVectorXf discount = Eigen::RowVectorXf::Constant(batch.size(), own);
  if (batch.discounts.size() == batch.size()) {
    discount = (batch.discounts.array() < 0.0f).select(discount, batch.discounts);
  }
  return batch.rewards.array() + discount.array() * (1.0f - batch.dones.array()) * next_q.array();
}

MaddpgUpdateStats MaddpgLearner::update(std::size_t agent, const JointBatch& batch,
                                        std::mt19937_64& rng) {
  const Eigen::Index d = observation_dim_, k = action_dim_, b = batch.size();
  const auto n = static_cast<Eigen::Index>(agents_);
  const auto i = static_cast<Eigen::Index>(agent);
  const float inv_b = 1.0f / static_cast<float>(b);
  Networks& net = nets(agent);
  MaddpgUpdateStats stats;

  // Critic: minimise the mean squared TD error (Eq. 2). The first layer
  // runs over the batch's distinct o columns, the samples then pick theirs.
  const Eigen::RowVectorXf y = td_targets(agent, batch, rng);
  const auto x = batch.snapshot_observations.leftCols(batch.from_columns);
  const auto a = batch.snapshot_actions.leftCols(batch.from_columns);
  const std::int32_t* one_hot = batch.snapshot_action_indices.empty() ? nullptr : batch.snapshot_action_indices.data();
  Eigen::MatrixXf z0 = critic_first_preactivation(net.critic, agent, x, a, one_hot)(Eigen::all, batch.from);
  const Eigen::RowVectorXf error = net.critic.forward_from_first_preactivation(z0) - y;
  stats.critic_loss = static_cast<double>(error.squaredNorm() * inv_b);
  ParameterList critic_grads(net.critic.parameters().size());
  const Eigen::MatrixXf critic_delta = net.critic.first_layer_delta(2.0f * inv_b * error, &critic_grads);
  // A column used by several samples gets the sum of their deltas.
  Eigen::MatrixXf column_delta = Eigen::MatrixXf::Zero(critic_delta.rows(), batch.from_columns);
  for (Eigen::Index c = 0; c < b; ++c) {
    column_delta.col(batch.from[static_cast<std::size_t>(c)]) += critic_delta.col(c);
  }
  critic_first_layer_gradients(agent, column_delta, x, a, one_hot, critic_grads);

  // Actor: climb Q_i with agent i's action replaced by its relaxed sample (Eq. 3).
  // The mask and the prior only shift the logits, so the gradient reaches
  // the network's own output unchanged (and ~0 for masked actions).
  const Eigen::MatrixXf own = x.middleRows(i * d, d)(Eigen::all, batch.from);
  const Eigen::MatrixXf logits = net.actor.forward(with_identity(agent, own));
  Eigen::MatrixXf shaped = logits;
  shape_logits(own, shaped);
  const Eigen::MatrixXf noise = sample_gumbel<float>(k, b, rng);
  const Eigen::MatrixXf sample = gumbel_softmax_with_noise(shaped, noise, config_.gumbel_temperature);
  const auto own_weights = net.critic.parameters()[0].middleCols(n * d + i * k, k);
  const Eigen::MatrixXf own_change = sample - a.middleRows(i * k, k)(Eigen::all, batch.from);
  kernels::product(*kernels_, z0, own_weights, false, own_change, false, true);
  const Eigen::RowVectorXf q_actor = net.critic.forward_from_first_preactivation(std::move(z0));
  const float penalty_scale =
      static_cast<float>(config_.actor_logit_penalty) / static_cast<float>(logits.size());
  stats.actor_loss = static_cast<double>(-q_actor.mean() + penalty_scale * logits.squaredNorm());
  const Eigen::MatrixXf actor_delta =
      net.critic.first_layer_delta(Eigen::RowVectorXf::Constant(b, -inv_b), nullptr);
  Eigen::MatrixXf d_sample;
  kernels::product(*kernels_, d_sample, own_weights, true, actor_delta, false);
  Eigen::MatrixXf d_shaped = gumbel_softmax_backward(sample, d_sample, config_.gumbel_temperature);
  if (config_.residual_logit_bound > 0.0) {  // through c * tanh(raw / c)
    const auto c = static_cast<float>(config_.residual_logit_bound);
    d_shaped.array() *= 1.0f - (logits / c).array().tanh().square();
  }
  const Eigen::MatrixXf d_logits = d_shaped + 2.0f * penalty_scale * logits;
  ParameterList actor_grads = net.actor.parameter_gradients(d_logits);

  // Steps only now: both gradients above read the critic's current weights.
  clip_by_global_norm(critic_grads, config_.gradient_clip_norm);
  net.critic_optimizer.step(net.critic.parameters(), critic_grads);
  clip_by_global_norm(actor_grads, config_.gradient_clip_norm);
  // The actor follows the critic only once the critic has seen some data.
  if (++net.updates > config_.actor_delay_updates) net.actor_optimizer.step(net.actor.parameters(), actor_grads);

  soft_update(net.target_critic, net.critic, config_.tau);
  soft_update(net.target_actor, net.actor, config_.tau);
  return stats;
}

}  // namespace agvsim::learning
