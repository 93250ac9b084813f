// Gumbel-softmax (Jang et al. 2017) as used by MADDPG: valid distributions,
// low-temperature limit, gradient, seeded reproducibility and the Gumbel-max
// property that argmax(logits + g) is distributed as softmax(logits).
#include "agvsim/policies/learning/gumbel_softmax.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace agvsim::learning {
namespace {

Eigen::MatrixXd random_logits(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> draw(0.0, 2.0);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return draw(rng); });
}

TEST(GumbelSoftmax, SamplesArePositiveAndSumToOne) {
  std::mt19937_64 rng(1);
  const Eigen::MatrixXd logits = random_logits(5, 200, rng);
  for (double temperature : {0.1, 1.0, 10.0}) {
    const Eigen::MatrixXd sample = gumbel_softmax(logits, temperature, rng);
    EXPECT_TRUE((sample.array() >= 0.0).all());
    EXPECT_TRUE(sample.colwise().sum().isApprox(Eigen::RowVectorXd::Ones(200), 1e-12));
  }
}

TEST(GumbelSoftmax, SoftmaxIsStableForHugeLogits) {
  Eigen::MatrixXd logits(3, 1);
  logits << 1000.0, 999.0, -1000.0;
  const Eigen::MatrixXd p = softmax_columns(logits);
  EXPECT_TRUE(p.allFinite());
  EXPECT_NEAR(p(0, 0), 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
}

TEST(GumbelSoftmax, LowTemperatureApproachesOneHotOfPerturbedArgmax) {
  std::mt19937_64 rng(2);
  const Eigen::MatrixXd logits = random_logits(5, 100, rng);
  const Eigen::MatrixXd noise = sample_gumbel(5, 100, rng);
  const Eigen::MatrixXd hard = one_hot_argmax<double>(logits + noise);
  const Eigen::MatrixXd cold = gumbel_softmax_with_noise(logits, noise, 1e-3);
  EXPECT_LT((cold - hard).cwiseAbs().maxCoeff(), 1e-3);
  const Eigen::MatrixXd warm = gumbel_softmax_with_noise(logits, noise, 1.0);
  EXPECT_GT((warm - hard).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(GumbelSoftmax, GradientMatchesFiniteDifferences) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd logits = random_logits(4, 6, rng);
  const Eigen::MatrixXd noise = sample_gumbel(4, 6, rng);
  const Eigen::MatrixXd loss_weights = random_logits(4, 6, rng);
  const double temperature = 0.7;
  const auto loss = [&](const Eigen::MatrixXd& l) {
    return (gumbel_softmax_with_noise(l, noise, temperature).array() * loss_weights.array()).sum();
  };
  const Eigen::MatrixXd sample = gumbel_softmax_with_noise(logits, noise, temperature);
  const Eigen::MatrixXd analytic = gumbel_softmax_backward(sample, loss_weights, temperature);

  constexpr double kStep = 1e-6;
  Eigen::MatrixXd numeric(4, 6);
  for (Eigen::Index i = 0; i < logits.size(); ++i) {
    Eigen::MatrixXd shifted = logits;
    shifted(i) += kStep;
    const double up = loss(shifted);
    shifted(i) -= 2.0 * kStep;
    numeric(i) = (up - loss(shifted)) / (2.0 * kStep);
  }
  EXPECT_LT((analytic - numeric).norm() / std::max(analytic.norm(), numeric.norm()), 1e-4);
}

TEST(GumbelSoftmax, SameSeedGivesTheSameSample) {
  std::mt19937_64 rng_a(42);
  std::mt19937_64 rng_b(42);
  std::mt19937_64 rng_c(43);
  const Eigen::MatrixXd logits = Eigen::MatrixXd::Zero(5, 10);
  const Eigen::MatrixXd a = gumbel_softmax(logits, 1.0, rng_a);
  EXPECT_EQ(a, gumbel_softmax(logits, 1.0, rng_b));
  EXPECT_NE(a, gumbel_softmax(logits, 1.0, rng_c));
}

TEST(GumbelSoftmax, ArgmaxFrequenciesMatchSoftmaxOfLogits) {
  Eigen::MatrixXd logits(4, 1);
  logits << 1.0, 0.0, -1.0, 0.5;
  constexpr Eigen::Index kSamples = 40000;
  std::mt19937_64 rng(5);
  const Eigen::MatrixXd replicated = logits.replicate(1, kSamples);
  const Eigen::MatrixXd hard = one_hot_argmax<double>(replicated + sample_gumbel(4, kSamples, rng));
  const Eigen::VectorXd frequencies = hard.rowwise().sum() / static_cast<double>(kSamples);
  const Eigen::VectorXd expected = softmax_columns(logits).col(0);
  // Standard error of each frequency is at most 0.5 / sqrt(40000) = 0.0025.
  EXPECT_LT((frequencies - expected).cwiseAbs().maxCoeff(), 0.01);
}

TEST(GumbelSoftmax, OneHotArgmaxMarksTheLargestEntryOfEachColumn) {
  Eigen::MatrixXd values(3, 2);
  values << 0.1, 5.0,
            0.7, -1.0,
            0.2, 4.0;
  Eigen::MatrixXd expected(3, 2);
  expected << 0, 1,
              1, 0,
              0, 0;
  EXPECT_EQ(one_hot_argmax(values), expected);
}

TEST(GumbelSoftmax, FloatSampleIsTheDoubleSampleForTheSameSeed) {
  std::mt19937_64 rng(9), rng_float(17), rng_double(17);
  const Eigen::MatrixXd logits = random_logits(5, 20, rng);
  const Eigen::MatrixXf single = gumbel_softmax<float>(logits.cast<float>(), 0.5, rng_float);
  const Eigen::MatrixXd twin = gumbel_softmax(logits, 0.5, rng_double);
  EXPECT_TRUE(single.cast<double>().isApprox(twin, 1e-5));
}

}  // namespace
}  // namespace agvsim::learning
