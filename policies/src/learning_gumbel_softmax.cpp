// Gumbel-softmax sampling and its gradient.
//
// E. Jang, S. Gu, B. Poole, "Categorical Reparameterization with
// Gumbel-Softmax", ICLR 2017; R. Lowe et al., NeurIPS 2017.
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// (the _mm512_undefined_* idiom) when Eigen vectorises exp and log with
// -march=native (AGVSIM_NATIVE); nothing in this file is uninitialised.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "agvsim/policies/learning/gumbel_softmax.hpp"

#include <cassert>
#include <cmath>
#include <limits>

namespace agvsim::learning {

template <typename Scalar>
GumbelMatrix<Scalar> softmax_columns(const GumbelMatrix<Scalar>& logits) {
  // Subtracting each column's maximum keeps exp() from overflowing.
  const GumbelMatrix<Scalar> shifted = logits.rowwise() - logits.colwise().maxCoeff();
  const GumbelMatrix<Scalar> exps = shifted.array().exp().matrix();
  const Eigen::Matrix<Scalar, 1, Eigen::Dynamic> sums = exps.colwise().sum();
  return exps.array().rowwise() / sums.array();
}

template <typename Scalar>
GumbelMatrix<Scalar> sample_gumbel(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  // u = 0 would give an infinite draw; the smallest normal double keeps
  // -log(-log u) finite (between about -6.6 and 37) with no visible bias.
  std::uniform_real_distribution<double> uniform(std::numeric_limits<double>::min(), 1.0);
  // Draws first, logarithms after: Eigen vectorises the array logarithm.
  const Eigen::ArrayXXd u = Eigen::ArrayXXd::NullaryExpr(rows, cols, [&] { return uniform(rng); });
  return (-(-u.log()).log()).matrix().template cast<Scalar>();
}

template <typename Scalar>
GumbelMatrix<Scalar> gumbel_softmax_with_noise(const GumbelMatrix<Scalar>& logits,
                                               const GumbelMatrix<Scalar>& noise, double temperature) {
  assert(temperature > 0.0);
  assert(logits.rows() == noise.rows() && logits.cols() == noise.cols());
  return softmax_columns<Scalar>((logits + noise) / static_cast<Scalar>(temperature));
}

template <typename Scalar>
GumbelMatrix<Scalar> gumbel_softmax(const GumbelMatrix<Scalar>& logits, double temperature,
                                    std::mt19937_64& rng) {
  return gumbel_softmax_with_noise<Scalar>(
      logits, sample_gumbel<Scalar>(logits.rows(), logits.cols(), rng), temperature);
}

template <typename Scalar>
GumbelMatrix<Scalar> gumbel_softmax_backward(const GumbelMatrix<Scalar>& sample,
                                             const GumbelMatrix<Scalar>& d_sample, double temperature) {
  assert(temperature > 0.0);
  assert(sample.rows() == d_sample.rows() && sample.cols() == d_sample.cols());
  const Eigen::Matrix<Scalar, 1, Eigen::Dynamic> inner = sample.cwiseProduct(d_sample).colwise().sum();
  return (sample.array() * (d_sample.rowwise() - inner).array()).matrix() /
         static_cast<Scalar>(temperature);
}

template <typename Scalar>
GumbelMatrix<Scalar> one_hot_argmax(const GumbelMatrix<Scalar>& values) {
  GumbelMatrix<Scalar> hot = GumbelMatrix<Scalar>::Zero(values.rows(), values.cols());
  for (Eigen::Index c = 0; c < values.cols(); ++c) {
    Eigen::Index best = 0;
    values.col(c).maxCoeff(&best);
    hot(best, c) = Scalar{1};
  }
  return hot;
}

#define AGVSIM_GUMBEL_INSTANTIATE(Scalar)                                                          \
  template GumbelMatrix<Scalar> softmax_columns(const GumbelMatrix<Scalar>&);                      \
  template GumbelMatrix<Scalar> sample_gumbel(Eigen::Index, Eigen::Index, std::mt19937_64&);       \
  template GumbelMatrix<Scalar> gumbel_softmax_with_noise(const GumbelMatrix<Scalar>&,             \
                                                          const GumbelMatrix<Scalar>&, double);    \
  template GumbelMatrix<Scalar> gumbel_softmax(const GumbelMatrix<Scalar>&, double,                \
                                               std::mt19937_64&);                                  \
  template GumbelMatrix<Scalar> gumbel_softmax_backward(const GumbelMatrix<Scalar>&,               \
                                                        const GumbelMatrix<Scalar>&, double);      \
  template GumbelMatrix<Scalar> one_hot_argmax(const GumbelMatrix<Scalar>&);
AGVSIM_GUMBEL_INSTANTIATE(float)
AGVSIM_GUMBEL_INSTANTIATE(double)
#undef AGVSIM_GUMBEL_INSTANTIATE

}  // namespace agvsim::learning
