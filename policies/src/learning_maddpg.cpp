#include "agvsim/policies/learning/maddpg.hpp"

#include "agvsim/policies/learning/gumbel_softmax.hpp"
#include "agvsim/policies/learning/parameters.hpp"

#include <cassert>
#include <istream>
#include <ostream>
#include <string>

namespace agvsim::learning {
namespace {
constexpr const char* kMaddpgMagic = "agvsim-maddpg";
constexpr int kMaddpgVersion = 1;
}  // namespace

MaddpgLearner::MaddpgLearner(std::size_t agents, Eigen::Index observation_dim,
                             Eigen::Index action_dim, const MaddpgConfig& config,
                             std::mt19937_64& rng)
    : agents_(agents), observation_dim_(observation_dim), action_dim_(action_dim), config_(config) {
  const auto n = static_cast<Eigen::Index>(agents);
  const Eigen::Index identity = config.share_parameters ? n : 0;
  const MlpConfig actor{observation_dim + identity, action_dim, config.hidden_dims};
  const MlpConfig critic{n * (observation_dim + action_dim) + identity, 1, config.hidden_dims};
  const std::size_t groups = config.share_parameters ? 1 : agents;
  for (std::size_t g = 0; g < groups; ++g) {
    Mlp a(actor, rng);
    Mlp c(critic, rng);
    AdamConfig actor_adam;
    actor_adam.learning_rate = config.actor_learning_rate;
    AdamConfig critic_adam;
    critic_adam.learning_rate = config.critic_learning_rate;
    nets_.push_back(Networks{a, c, a, c, Adam(actor_adam, a.parameters()),
                             Adam(critic_adam, c.parameters())});
  }
}

Eigen::MatrixXd MaddpgLearner::with_identity(std::size_t agent, const Eigen::MatrixXd& input) const {
  if (!config_.share_parameters) return input;
  const auto n = static_cast<Eigen::Index>(agents_);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(input.rows() + n, input.cols());
  out.topRows(input.rows()) = input;
  out.row(input.rows() + static_cast<Eigen::Index>(agent)).setOnes();
  return out;
}

Eigen::MatrixXd MaddpgLearner::critic_input(std::size_t agent, const Eigen::MatrixXd& x,
                                            const Eigen::MatrixXd& a) const {
  Eigen::MatrixXd joint(x.rows() + a.rows(), x.cols());
  joint << x, a;
  return with_identity(agent, joint);
}

Eigen::MatrixXd MaddpgLearner::actor_logits(std::size_t agent,
                                            const Eigen::MatrixXd& observations) const {
  return nets(agent).actor.predict(with_identity(agent, observations));
}

Eigen::RowVectorXd MaddpgLearner::critic_value(std::size_t agent, const Eigen::MatrixXd& x,
                                               const Eigen::MatrixXd& a) const {
  return nets(agent).critic.predict(critic_input(agent, x, a));
}

Eigen::RowVectorXd MaddpgLearner::td_targets(std::size_t agent, const JointBatch& batch,
                                             std::mt19937_64& rng) const {
  const Eigen::Index d = observation_dim_, k = action_dim_;
  const auto i = static_cast<Eigen::Index>(agent);
  // The others are mid-move at o' (they decide on their own clocks), so their
  // part of a' is what they are doing then: the stored latest actions. Only
  // agent i decides at o', with its target actor (one forward, not N).
  Eigen::MatrixXd next_actions = batch.next_actions;
  const Eigen::MatrixXd logits =
      nets(agent).target_actor.predict(with_identity(agent, batch.next_observations.middleRows(i * d, d)));
  next_actions.middleRows(i * k, k) = gumbel_softmax(logits, config_.gumbel_temperature, rng);
  const Eigen::RowVectorXd next_q =
      nets(agent).target_critic.predict(critic_input(agent, batch.next_observations, next_actions));
  return batch.rewards.array() +
         config_.discount * (1.0 - batch.dones.array()) * next_q.array();
}

MaddpgUpdateStats MaddpgLearner::update(std::size_t agent, const JointBatch& batch,
                                        std::mt19937_64& rng) {
  const Eigen::Index d = observation_dim_, k = action_dim_, b = batch.rewards.cols();
  const auto n = static_cast<Eigen::Index>(agents_);
  const auto i = static_cast<Eigen::Index>(agent);
  const double inv_b = 1.0 / static_cast<double>(b);
  Networks& net = nets(agent);
  MaddpgUpdateStats stats;

  // Critic: minimise the mean squared TD error (Eq. 2).
  const Eigen::RowVectorXd y = td_targets(agent, batch, rng);
  const Eigen::RowVectorXd q = net.critic.forward(critic_input(agent, batch.observations, batch.actions));
  const Eigen::RowVectorXd error = q - y;
  stats.critic_loss = error.squaredNorm() * inv_b;
  ParameterList critic_grads = net.critic.parameter_gradients(2.0 * inv_b * error);
  clip_by_global_norm(critic_grads, config_.gradient_clip_norm);
  net.critic_optimizer.step(net.critic.parameters(), critic_grads);

  // Actor: climb Q_i with agent i's action replaced by its relaxed sample (Eq. 3).
  const Eigen::MatrixXd logits =
      net.actor.forward(with_identity(agent, batch.observations.middleRows(i * d, d)));
  const Eigen::MatrixXd noise = sample_gumbel(k, b, rng);
  const Eigen::MatrixXd sample = gumbel_softmax_with_noise(logits, noise, config_.gumbel_temperature);
  Eigen::MatrixXd actions = batch.actions;
  actions.middleRows(i * k, k) = sample;
  const Eigen::RowVectorXd q_actor = net.critic.forward(critic_input(agent, batch.observations, actions));
  const double penalty_scale = config_.actor_logit_penalty / static_cast<double>(logits.size());
  stats.actor_loss = -q_actor.mean() + penalty_scale * logits.squaredNorm();
  const Eigen::MatrixXd d_sample =
      net.critic.input_gradient_rows(Eigen::RowVectorXd::Constant(b, -inv_b), n * d + i * k, k);
  const Eigen::MatrixXd d_logits =
      gumbel_softmax_backward(sample, d_sample, config_.gumbel_temperature) + 2.0 * penalty_scale * logits;
  ParameterList actor_grads = net.actor.parameter_gradients(d_logits);
  clip_by_global_norm(actor_grads, config_.gradient_clip_norm);
  net.actor_optimizer.step(net.actor.parameters(), actor_grads);

  soft_update(net.target_critic, net.critic, config_.tau);
  soft_update(net.target_actor, net.actor, config_.tau);
  return stats;
}

void MaddpgLearner::write(std::ostream& out) const {
  out << kMaddpgMagic << ' ' << kMaddpgVersion << ' ' << agents_ << ' ' << observation_dim_ << ' '
      << action_dim_ << ' ' << (config_.share_parameters ? 1 : 0) << '\n';
  for (const Networks& n : nets_) {
    n.actor.write(out);
    n.critic.write(out);
    n.target_actor.write(out);
    n.target_critic.write(out);
  }
}

void MaddpgLearner::read(std::istream& in) {
  std::string magic;
  int version = 0, shared = 0;
  std::size_t agents = 0;
  Eigen::Index obs = 0, act = 0;
  if (!(in >> magic >> version >> agents >> obs >> act >> shared) || magic != kMaddpgMagic) {
    throw MlpFormatError("not a MADDPG model");
  }
  if (version != kMaddpgVersion) {
    throw MlpFormatError("MADDPG model format version " + std::to_string(version) +
                         " (this build reads " + std::to_string(kMaddpgVersion) + ")");
  }
  if (agents != agents_ || obs != observation_dim_ || act != action_dim_ ||
      (shared != 0) != config_.share_parameters) {
    throw MlpFormatError("the MADDPG model is for " + std::to_string(agents) + " agents with " +
                         std::to_string(obs) + " observations" + (shared ? " (shared)" : "") +
                         ", this policy has " + std::to_string(agents_) + " agents with " +
                         std::to_string(observation_dim_));
  }
  for (Networks& n : nets_) {
    n.actor.read(in);
    n.critic.read(in);
    n.target_actor.read(in);
    n.target_critic.read(in);
  }
}

}  // namespace agvsim::learning
