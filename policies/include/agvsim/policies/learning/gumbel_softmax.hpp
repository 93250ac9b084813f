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

// Every function is instantiated for float (training, acting) and double.
template <typename Scalar>
using GumbelMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

// Numerically stable softmax of each column.
template <typename Scalar>
GumbelMatrix<Scalar> softmax_columns(const GumbelMatrix<Scalar>& logits);

// Standard Gumbel noise -log(-log u), u uniform in (0, 1), drawn from rng
// (in double, so both scalars see the same noise for one seed).
template <typename Scalar = double>
GumbelMatrix<Scalar> sample_gumbel(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng);

// softmax((logits + noise) / temperature): the relaxed sample for a given
// noise draw, deterministic so it can be differentiated and tested.
template <typename Scalar>
GumbelMatrix<Scalar> gumbel_softmax_with_noise(const GumbelMatrix<Scalar>& logits,
                                               const GumbelMatrix<Scalar>& noise, double temperature);

// Soft sample with fresh noise from rng (training).
template <typename Scalar>
GumbelMatrix<Scalar> gumbel_softmax(const GumbelMatrix<Scalar>& logits, double temperature,
                                    std::mt19937_64& rng);

// dLoss/dLogits from dLoss/dSample, for sample = gumbel_softmax(...) at
// `temperature`: the vector-Jacobian product of the softmax,
// (1/T) * s .* (d - sum(s .* d)), per column. The straight-through estimator
// feeds the hard sample forward and uses this same gradient of the soft one.
template <typename Scalar>
GumbelMatrix<Scalar> gumbel_softmax_backward(const GumbelMatrix<Scalar>& sample,
                                             const GumbelMatrix<Scalar>& d_sample, double temperature);

// One-hot of each column's largest entry (ties to the lowest index): the
// hard sample of the straight-through estimator, or the executed action
// when applied to logits.
template <typename Scalar>
GumbelMatrix<Scalar> one_hot_argmax(const GumbelMatrix<Scalar>& values);

}  // namespace agvsim::learning
