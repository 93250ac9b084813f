// Gumbel-softmax relaxation of categorical actions, so a MADDPG critic's
// gradient can flow into a discrete-action actor.
//
// E. Jang, S. Gu, B. Poole, "Categorical Reparameterization with
// Gumbel-Softmax", ICLR 2017; R. Lowe et al., NeurIPS 2017 (the reference
// code trains on the soft sample softmax((logits + g) / T), g = -log(-log u),
// and acts on its argmax).
//
// Batches have one column per sample: logits are action_count x batch and
// every function works column by column.
#pragma once

#include <Eigen/Core>

#include <random>

namespace agvsim::learning {

// Numerically stable softmax of each column.
Eigen::MatrixXd softmax_columns(const Eigen::MatrixXd& logits);

// Standard Gumbel noise -log(-log u), u uniform in (0, 1), drawn from rng.
Eigen::MatrixXd sample_gumbel(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng);

// softmax((logits + noise) / temperature): the relaxed sample for a given
// noise draw, deterministic so it can be differentiated and tested.
Eigen::MatrixXd gumbel_softmax_with_noise(const Eigen::MatrixXd& logits,
                                          const Eigen::MatrixXd& noise, double temperature);

// Soft sample with fresh noise from rng (training).
Eigen::MatrixXd gumbel_softmax(const Eigen::MatrixXd& logits, double temperature,
                               std::mt19937_64& rng);

// dLoss/dLogits from dLoss/dSample, for sample = gumbel_softmax(...) at
// `temperature`: the vector-Jacobian product of the softmax,
// (1/T) * s .* (d - sum(s .* d)), per column. The straight-through estimator
// feeds the hard sample forward and uses this same gradient of the soft one.
Eigen::MatrixXd gumbel_softmax_backward(const Eigen::MatrixXd& sample,
                                        const Eigen::MatrixXd& d_sample, double temperature);

// One-hot of each column's largest entry (ties to the lowest index): the
// hard sample of the straight-through estimator, or the executed action
// when applied to logits.
Eigen::MatrixXd one_hot_argmax(const Eigen::MatrixXd& values);

}  // namespace agvsim::learning
