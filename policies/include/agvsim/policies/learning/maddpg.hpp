// MADDPG: R. Lowe, Y. Wu, A. Tamar, J. Harb, P. Abbeel, I. Mordatch,
// "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive Environments",
// NeurIPS 2017 — the algorithm the paper adapts (its Eqs. 1–3, Algorithm 1).
//
// Per agent i: an actor mu_i(o_i) -> logits over the 5 actions, a centralised
// critic Q_i(x, a_1..a_N) over the joint observation and joint action, target
// copies of both moved by soft updates (tau), Adam, and gradient clipping by
// global norm, as the reference implementation (openai/maddpg) does.
// Discrete actions go through the Gumbel-softmax relaxation so the critic's
// gradient reaches the actor. With share_parameters the fleet, being
// homogeneous, shares one actor and one critic; the agent's index (one-hot)
// is appended to their inputs so they can still tell agents apart.
#pragma once

#include "agvsim/policies/learning/adam.hpp"
#include "agvsim/policies/learning/joint_experience.hpp"
#include "agvsim/policies/learning/kernels.hpp"
#include "agvsim/policies/learning/mlp.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <random>
#include <vector>

namespace agvsim::learning {

struct MaddpgConfig {
  double actor_learning_rate = 0.01;   // the paper's alpha (Table 2)
  double critic_learning_rate = 0.01;  // the paper's beta (Table 2)
  double discount = 0.95;              // the paper's gamma (Table 2)
  double tau = 0.01;                   // the paper's tau (Table 2)
  std::size_t batch_size = 1024;       // reference default
  std::vector<Eigen::Index> hidden_dims = {64, 64};  // reference default
  double gradient_clip_norm = 0.5;     // reference default
  double gumbel_temperature = 1.0;
  double actor_logit_penalty = 1e-3;   // reference: 1e-3 * mean(logits^2)
  bool share_parameters = false;
  // Where the observation carries, per action, 1 if the action may be taken
  // (masked logits: Huang & Ontañón 2022) and a fixed prior logit added to
  // the actor's (a residual policy over a planner: Silver et al. 2018,
  // "Residual Policy Learning"); -1: not used. Both apply when acting, in
  // the TD target's next action and in the actor's update.
  Eigen::Index mask_row = -1;
  Eigen::Index prior_row = -1;
  // The actor's output layer is scaled by this at initialisation: with a
  // prior, a small value starts the policy at the prior's choices.
  double actor_output_init_scale = 1.0;
  // > 0: the network's logits pass through c * tanh(logits / c) before the
  // prior is added, so the learnt part may re-rank only actions whose prior
  // logits lie within 2c of each other (a trust region around the prior).
  double residual_logit_bound = 0.0;
  // Critic-only updates before the actor starts following the critic (its
  // early gradients are noise; cf. TD3's delayed policy updates, Fujimoto et al. 2018).
  std::size_t actor_delay_updates = 0;
  // The kernel variant every network and optimiser of the learner runs on;
  // none: kernels::selected() (AGVSIM_ISA, else the CPU's widest). The
  // constructor throws std::runtime_error if this build or CPU lacks it.
  std::optional<kernels::Isa> kernel_isa;
};

// Subtracted from the logit of a masked action.
inline constexpr float kMaskedLogitPenalty = 1e4f;

struct MaddpgUpdateStats {
  double critic_loss = 0.0;
  double actor_loss = 0.0;
};

class MaddpgLearner {
 public:
  MaddpgLearner(std::size_t agents, Eigen::Index observation_dim, Eigen::Index action_dim,
                const MaddpgConfig& config, std::mt19937_64& rng);

  std::size_t agent_count() const { return agents_; }
  Eigen::Index observation_dim() const { return observation_dim_; }
  Eigen::Index action_dim() const { return action_dim_; }
  const MaddpgConfig& config() const { return config_; }
  // The kernels the learner computes with (its name says which ISA ran).
  const kernels::Table& kernel_table() const { return *kernels_; }

  // Logits of agent i's actor (online network) for observations (obs_dim x B),
  // masked and shifted by the prior where the config says so.
  Eigen::MatrixXf actor_logits(std::size_t agent, const Eigen::MatrixXf& observations) const;
  // Q_i of the online critic for a joint batch.
  Eigen::RowVectorXf critic_value(std::size_t agent, const Eigen::MatrixXf& joint_observations,
                                  const Eigen::MatrixXf& joint_actions) const;
  // The TD targets y = r + gamma * (1 - done) * Q'_i(x', a'). In the
  // reference a'_j = mu'_j(o'_j) for every j; here the AGVs decide
  // asynchronously, so at agent i's next decision the others are executing
  // their latest actions: a'_j is that stored action for j != i, and a'_i a
  // Gumbel-softmax sample of i's target actor at o'_i (noise from rng).
  Eigen::RowVectorXf td_targets(std::size_t agent, const JointBatch& batch, std::mt19937_64& rng) const;
  // One critic step towards the TD targets and one actor step up the critic's
  // gradient (Eqs. 2 and 3), then soft updates of both targets. Both
  // gradients are taken at the critic's parameters before its step (the
  // reference steps the critic first): the actor's critic pass then differs
  // from the critic's own only in agent i's action rows, so it reuses the
  // first layer's product over the joint input, most of the update's work.
  MaddpgUpdateStats update(std::size_t agent, const JointBatch& batch, std::mt19937_64& rng);

  void write(std::ostream& out) const;
  // Throws MlpFormatError when the stream does not fit these sizes.
  void read(std::istream& in);

 private:
  struct Networks {
    Mlp actor, critic, target_actor, target_critic;
    Adam actor_optimizer, critic_optimizer;
    std::size_t updates = 0;
  };
  void shape_logits(const Eigen::Ref<const Eigen::MatrixXf>& observations, Eigen::MatrixXf& logits) const;
  Networks& nets(std::size_t agent) { return nets_[config_.share_parameters ? 0 : agent]; }
  const Networks& nets(std::size_t agent) const { return nets_[config_.share_parameters ? 0 : agent]; }
  // Appends the agent's one-hot index when parameters are shared.
  Eigen::MatrixXf with_identity(std::size_t agent, const Eigen::MatrixXf& input) const;
  // The critic's first-layer pre-activation W0 [x; a; e_i] + b0, from the
  // column blocks of W0 one by one, never building the joint input; with
  // one_hot (JointBatch::snapshot_action_indices of these columns) the
  // action block is a gather of W0's columns.
  Eigen::MatrixXf critic_first_preactivation(const Mlp& critic, std::size_t agent,
                                             const Eigen::Ref<const Eigen::MatrixXf>& joint_observations,
                                             const Eigen::Ref<const Eigen::MatrixXf>& joint_actions,
                                             const std::int32_t* one_hot) const;
  // dLoss/dW0 and dLoss/db0 of a critic from dLoss/dz0, block by block
  // likewise (the one-hot action block's as a scatter-add).
  void critic_first_layer_gradients(std::size_t agent, const Eigen::MatrixXf& delta,
                                    const Eigen::Ref<const Eigen::MatrixXf>& joint_observations,
                                    const Eigen::Ref<const Eigen::MatrixXf>& joint_actions,
                                    const std::int32_t* one_hot, ParameterList& gradients) const;

  std::size_t agents_;
  Eigen::Index observation_dim_;
  Eigen::Index action_dim_;
  MaddpgConfig config_;
  const kernels::Table* kernels_;
  std::vector<Networks> nets_;
};

}  // namespace agvsim::learning
