// Adam update rule (Kingma & Ba 2015) and global-norm gradient clipping.
#include "agvsim/policies/learning/adam.hpp"
#include "agvsim/policies/learning/parameters.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace agvsim::learning {
namespace {

// The rule is checked exactly on the double instantiation; MADDPG uses the
// float one, the same code.
using Adam = BasicAdam<double>;
using ParameterList = BasicParameterList<double>;

Eigen::MatrixXd matrix(std::initializer_list<std::initializer_list<double>> rows) {
  return Eigen::MatrixXd{rows};
}

TEST(Adam, FirstStepMovesEachParameterByLearningRateAgainstItsGradientSign) {
  // After one step m_hat = g and v_hat = g^2, so the update is
  // -lr * g / (|g| + eps): almost exactly -lr * sign(g).
  ParameterList params = {matrix({{1.0, -2.0}, {0.5, 3.0}}), matrix({{0.25}})};
  const ParameterList grads = {matrix({{0.3, -4.0}, {2e-3, 0.0}}), matrix({{-1.0}})};
  const AdamConfig config{.learning_rate = 0.1};
  Adam adam(config, params);
  adam.step(params, grads);
  const auto expected = [&](double theta, double g) {
    return theta - 0.1 * g / (std::abs(g) + config.epsilon);
  };
  EXPECT_DOUBLE_EQ(params[0](0, 0), expected(1.0, 0.3));
  EXPECT_DOUBLE_EQ(params[0](0, 1), expected(-2.0, -4.0));
  EXPECT_DOUBLE_EQ(params[0](1, 0), expected(0.5, 2e-3));
  EXPECT_DOUBLE_EQ(params[0](1, 1), 3.0);  // zero gradient, zero step
  EXPECT_DOUBLE_EQ(params[1](0, 0), expected(0.25, -1.0));
  EXPECT_EQ(adam.step_count(), 1);
}

TEST(Adam, SecondStepUsesBiasCorrectedMoments) {
  ParameterList params = {matrix({{0.0}})};
  const AdamConfig config{.learning_rate = 0.01, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8};
  Adam adam(config, params);
  adam.step(params, {matrix({{1.0}})});
  adam.step(params, {matrix({{-2.0}})});
  // Hand computation of Algorithm 1 for g1 = 1, g2 = -2.
  const double m1 = 0.1 * 1.0;
  const double v1 = 0.001 * 1.0;
  const double theta1 = 0.0 - 0.01 * (m1 / 0.1) / (std::sqrt(v1 / 0.001) + 1e-8);
  const double m2 = 0.9 * m1 + 0.1 * -2.0;
  const double v2 = 0.999 * v1 + 0.001 * 4.0;
  const double theta2 = theta1 - 0.01 * (m2 / (1.0 - 0.81)) / (std::sqrt(v2 / (1.0 - 0.998001)) + 1e-8);
  EXPECT_NEAR(params[0](0, 0), theta2, 1e-15);
}

TEST(Adam, MinimisesAQuadratic) {
  // f(x) = 0.5 * (x - c)^T A (x - c) with A diagonal and badly scaled.
  const Eigen::VectorXd curvature = (Eigen::VectorXd(3) << 1.0, 10.0, 100.0).finished();
  const Eigen::VectorXd minimum = (Eigen::VectorXd(3) << 3.0, -1.0, 0.5).finished();
  ParameterList x = {Eigen::MatrixXd::Zero(3, 1)};
  Adam adam(AdamConfig{.learning_rate = 0.05}, x);
  for (int step = 0; step < 3000; ++step) {
    const Eigen::MatrixXd gradient = curvature.cwiseProduct(x[0].col(0) - minimum);
    adam.step(x, {gradient});
  }
  EXPECT_LT((x[0].col(0) - minimum).norm(), 1e-3);
}

TEST(ClipByGlobalNorm, ScalesLargeGradientsToExactlyTheMaximumNorm) {
  ParameterList grads = {matrix({{3.0, 0.0}}), matrix({{0.0}, {4.0}})};  // norm 5
  const ParameterList before = grads;
  const double norm = clip_by_global_norm(grads, 0.5);
  EXPECT_DOUBLE_EQ(norm, 5.0);
  EXPECT_NEAR(global_norm(grads), 0.5, 1e-15);
  // Direction kept: every block scaled by the same factor 0.1.
  EXPECT_TRUE(grads[0].isApprox(0.1 * before[0]));
  EXPECT_TRUE(grads[1].isApprox(0.1 * before[1]));
}

TEST(Adam, FloatStepMatchesTheDoubleStep) {
  BasicParameterList<float> single = {Eigen::MatrixXf{{1.0f, -2.0f}}};
  ParameterList twin = {matrix({{1.0, -2.0}})};
  BasicAdam<float> single_adam(AdamConfig{}, single);
  Adam twin_adam(AdamConfig{}, twin);
  for (int step = 0; step < 3; ++step) {
    single_adam.step(single, {Eigen::MatrixXf{{0.5f, 0.25f * static_cast<float>(step)}}});
    twin_adam.step(twin, {matrix({{0.5, 0.25 * step}})});
  }
  EXPECT_TRUE(single[0].cast<double>().isApprox(twin[0], 1e-6));
  EXPECT_NE(single[0](0, 0), 1.0f);
}

TEST(ClipByGlobalNorm, LeavesSmallGradientsUntouched) {
  ParameterList grads = {matrix({{0.1, -0.2}}), matrix({{0.05}})};
  const ParameterList before = grads;
  const double norm = clip_by_global_norm(grads, 0.5);
  EXPECT_LT(norm, 0.5);
  EXPECT_EQ(grads, before);
}

}  // namespace
}  // namespace agvsim::learning
