// Gumbel-softmax sampling and its gradient.
//
// E. Jang, S. Gu, B. Poole, "Categorical Reparameterization with
// Gumbel-Softmax", ICLR 2017; R. Lowe et al., NeurIPS 2017.
#include "agvsim/policies/learning/gumbel_softmax.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace agvsim::learning {

Eigen::MatrixXd softmax_columns(const Eigen::MatrixXd& logits) {
  // Subtracting each column's maximum keeps exp() from overflowing.
  Eigen::MatrixXd shifted = logits.rowwise() - logits.colwise().maxCoeff();
  Eigen::MatrixXd exps = shifted.array().exp().matrix();
  const Eigen::RowVectorXd sums = exps.colwise().sum();
  return exps.array().rowwise() / sums.array();
}

Eigen::MatrixXd sample_gumbel(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  // u = 0 would give an infinite draw; the smallest normal double keeps
  // -log(-log u) finite (between about -6.6 and 37) with no visible bias.
  std::uniform_real_distribution<double> uniform(std::numeric_limits<double>::min(), 1.0);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return -std::log(-std::log(uniform(rng))); });
}

Eigen::MatrixXd gumbel_softmax_with_noise(const Eigen::MatrixXd& logits,
                                          const Eigen::MatrixXd& noise, double temperature) {
  assert(temperature > 0.0);
  assert(logits.rows() == noise.rows() && logits.cols() == noise.cols());
  return softmax_columns((logits + noise) / temperature);
}

Eigen::MatrixXd gumbel_softmax(const Eigen::MatrixXd& logits, double temperature,
                               std::mt19937_64& rng) {
  return gumbel_softmax_with_noise(logits, sample_gumbel(logits.rows(), logits.cols(), rng),
                                   temperature);
}

Eigen::MatrixXd gumbel_softmax_backward(const Eigen::MatrixXd& sample,
                                        const Eigen::MatrixXd& d_sample, double temperature) {
  assert(temperature > 0.0);
  assert(sample.rows() == d_sample.rows() && sample.cols() == d_sample.cols());
  const Eigen::RowVectorXd inner = sample.cwiseProduct(d_sample).colwise().sum();
  return (sample.array() * (d_sample.rowwise() - inner).array()).matrix() / temperature;
}

Eigen::MatrixXd one_hot_argmax(const Eigen::MatrixXd& values) {
  Eigen::MatrixXd hot = Eigen::MatrixXd::Zero(values.rows(), values.cols());
  for (Eigen::Index c = 0; c < values.cols(); ++c) {
    Eigen::Index best = 0;
    values.col(c).maxCoeff(&best);
    hot(best, c) = 1.0;
  }
  return hot;
}

}  // namespace agvsim::learning
