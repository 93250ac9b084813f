// Mlp: backpropagation against central finite differences, target-network
// soft update, parameter file round-trip, and a small fit with Adam.
#include "agvsim/policies/learning/adam.hpp"
#include "agvsim/policies/learning/mlp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <sstream>

namespace agvsim::learning {
namespace {

// The checks run on the double instantiation, where central differences are
// accurate to ~1e-10; the float one (what MADDPG trains) is the same code,
// compared against it below.
using Mlp = BasicMlp<double>;
using Adam = BasicAdam<double>;
using MlpGradients = BasicMlpGradients<double>;
using ParameterList = BasicParameterList<double>;

Eigen::MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> draw(0.0, 1.0);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return draw(rng); });
}

// Scalar loss sum(weights .* net(input)), so dLoss/dOutput = weights.
double weighted_output(const Mlp& net, const Eigen::MatrixXd& input, const Eigen::MatrixXd& weights) {
  return (net.predict(input).array() * weights.array()).sum();
}

double relative_error(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric) {
  const double scale = std::max({analytic.norm(), numeric.norm(), 1e-12});
  return (analytic - numeric).norm() / scale;
}

constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-4;

struct GradientCase {
  Mlp net;
  Eigen::MatrixXd input;
  Eigen::MatrixXd loss_weights;
};

GradientCase small_random_case() {
  std::mt19937_64 rng(7);
  Mlp net(MlpConfig{.input_dim = 4, .output_dim = 3, .hidden_dims = {6, 5}}, rng);
  // Non-zero biases so the check also covers them beyond their zero start.
  for (std::size_t b = 1; b < net.parameters().size(); b += 2) {
    net.parameters()[b] = 0.1 * random_matrix(net.parameters()[b].rows(), 1, rng);
  }
  Eigen::MatrixXd input = random_matrix(4, 7, rng);
  Eigen::MatrixXd loss_weights = random_matrix(3, 7, rng);
  return {std::move(net), std::move(input), std::move(loss_weights)};
}

TEST(Mlp, ParameterGradientsMatchFiniteDifferences) {
  GradientCase c = small_random_case();
  c.net.forward(c.input);
  const MlpGradients grads = c.net.backward(c.loss_weights);
  ASSERT_EQ(grads.parameters.size(), c.net.parameters().size());
  for (std::size_t b = 0; b < c.net.parameters().size(); ++b) {
    Eigen::MatrixXd& block = c.net.parameters()[b];
    Eigen::MatrixXd numeric(block.rows(), block.cols());
    for (Eigen::Index i = 0; i < block.size(); ++i) {
      const double saved = block(i);
      block(i) = saved + kStep;
      const double up = weighted_output(c.net, c.input, c.loss_weights);
      block(i) = saved - kStep;
      const double down = weighted_output(c.net, c.input, c.loss_weights);
      block(i) = saved;
      numeric(i) = (up - down) / (2.0 * kStep);
    }
    EXPECT_LT(relative_error(grads.parameters[b], numeric), kTolerance) << "block " << b;
  }
}

TEST(Mlp, InputGradientMatchesFiniteDifferences) {
  GradientCase c = small_random_case();
  c.net.forward(c.input);
  const MlpGradients grads = c.net.backward(c.loss_weights);
  ASSERT_EQ(grads.input.rows(), c.input.rows());
  ASSERT_EQ(grads.input.cols(), c.input.cols());
  Eigen::MatrixXd numeric(c.input.rows(), c.input.cols());
  for (Eigen::Index i = 0; i < c.input.size(); ++i) {
    Eigen::MatrixXd shifted = c.input;
    shifted(i) += kStep;
    const double up = weighted_output(c.net, shifted, c.loss_weights);
    shifted(i) -= 2.0 * kStep;
    const double down = weighted_output(c.net, shifted, c.loss_weights);
    numeric(i) = (up - down) / (2.0 * kStep);
  }
  EXPECT_LT(relative_error(grads.input, numeric), kTolerance);
}

TEST(Mlp, ForwardAndPredictAgreeAndShapesFollowConfig) {
  std::mt19937_64 rng(3);
  Mlp net(MlpConfig{.input_dim = 40, .output_dim = 5}, rng);
  EXPECT_EQ(net.layer_dims(), (std::vector<Eigen::Index>{40, 64, 64, 5}));
  ASSERT_EQ(net.parameters().size(), 6u);
  EXPECT_EQ(net.parameters()[2].rows(), 64);
  EXPECT_EQ(net.parameters()[2].cols(), 64);
  const Eigen::MatrixXd input = random_matrix(40, 9, rng);
  const Eigen::MatrixXd out = net.forward(input);
  EXPECT_EQ(out.rows(), 5);
  EXPECT_EQ(out.cols(), 9);
  EXPECT_EQ(out, net.predict(input));
}

TEST(Mlp, SameSeedGivesSameInitialWeights) {
  std::mt19937_64 rng_a(11);
  std::mt19937_64 rng_b(11);
  std::mt19937_64 rng_c(12);
  const MlpConfig config{.input_dim = 3, .output_dim = 2, .hidden_dims = {4}};
  const Mlp a(config, rng_a);
  const Mlp b(config, rng_b);
  const Mlp c(config, rng_c);
  EXPECT_EQ(a.parameters(), b.parameters());
  EXPECT_NE(a.parameters()[0], c.parameters()[0]);
}

TEST(Mlp, CopyIsIndependentOfTheOriginal) {
  std::mt19937_64 rng(4);
  Mlp original(MlpConfig{.input_dim = 3, .output_dim = 2, .hidden_dims = {4}}, rng);
  const Mlp copy = original;
  const Eigen::MatrixXd input = random_matrix(3, 5, rng);
  const Eigen::MatrixXd before = copy.predict(input);
  original.parameters()[0].array() += 1.0;
  EXPECT_EQ(copy.predict(input), before);
  EXPECT_NE(original.predict(input), before);
}

TEST(Mlp, SoftUpdateWithTauOneCopiesAndTauZeroKeeps) {
  std::mt19937_64 rng(5);
  const MlpConfig config{.input_dim = 3, .output_dim = 2, .hidden_dims = {4}};
  const Mlp source(config, rng);
  Mlp target(config, rng);
  const ParameterList before = target.parameters();
  ASSERT_NE(before, source.parameters());

  soft_update(target, source, 0.0);
  EXPECT_EQ(target.parameters(), before);
  soft_update(target, source, 1.0);
  EXPECT_EQ(target.parameters(), source.parameters());
}

TEST(Mlp, SoftUpdateMovesTauOfTheWay) {
  std::mt19937_64 rng(6);
  const MlpConfig config{.input_dim = 2, .output_dim = 1, .hidden_dims = {3}};
  const Mlp source(config, rng);
  Mlp target(config, rng);
  const ParameterList before = target.parameters();
  soft_update(target, source, 0.01);
  for (std::size_t b = 0; b < before.size(); ++b) {
    const Eigen::MatrixXd expected = 0.01 * source.parameters()[b] + 0.99 * before[b];
    EXPECT_TRUE(target.parameters()[b].isApprox(expected, 1e-14)) << "block " << b;
  }
}

TEST(Mlp, WriteThenReadReproducesOutputsExactly) {
  std::mt19937_64 rng(8);
  const MlpConfig config{.input_dim = 5, .output_dim = 2, .hidden_dims = {7, 3}};
  const Mlp original(config, rng);
  std::stringstream file;
  original.write(file);

  Mlp loaded_in_place(config, rng);
  std::stringstream copy(file.str());
  loaded_in_place.read(copy);
  const Mlp built = read_mlp<double>(file);

  const Eigen::MatrixXd input = random_matrix(5, 11, rng);
  EXPECT_EQ(loaded_in_place.predict(input), original.predict(input));
  EXPECT_EQ(built.predict(input), original.predict(input));
  EXPECT_EQ(built.layer_dims(), original.layer_dims());
}

TEST(Mlp, ReadRefusesOtherWidthsTruncatedStreamsAndForeignHeaders) {
  std::mt19937_64 rng(9);
  const Mlp small(MlpConfig{.input_dim = 2, .output_dim = 1, .hidden_dims = {3}}, rng);
  Mlp wider(MlpConfig{.input_dim = 2, .output_dim = 1, .hidden_dims = {4}}, rng);
  std::stringstream file;
  small.write(file);
  std::stringstream for_wider(file.str());
  EXPECT_THROW(wider.read(for_wider), MlpFormatError);

  const std::string text = file.str();
  std::stringstream truncated(text.substr(0, text.size() / 2));
  EXPECT_THROW(read_mlp<double>(truncated), MlpFormatError);

  std::stringstream foreign("not-a-model 1\n2 2 1\n");
  EXPECT_THROW(read_mlp<double>(foreign), MlpFormatError);
  std::stringstream future("agvsim-mlp 99\n2 2 1\n");
  EXPECT_THROW(read_mlp<double>(future), MlpFormatError);
}

TEST(Mlp, FloatNetworkComputesWhatTheDoubleOneDoesAndSavesExactly) {
  std::mt19937_64 rng_float(21), rng_double(21);
  const MlpConfig config{.input_dim = 6, .output_dim = 3, .hidden_dims = {8, 8}};
  BasicMlp<float> single(config, rng_float);
  const Mlp twin(config, rng_double);
  std::mt19937_64 rng(22);
  const Eigen::MatrixXd input = random_matrix(6, 5, rng);
  const Eigen::MatrixXd d_output = random_matrix(3, 5, rng);
  EXPECT_TRUE(single.predict(input.cast<float>()).cast<double>().isApprox(twin.predict(input), 1e-5));
  single.forward(input.cast<float>());
  Mlp twin_cached = twin;
  twin_cached.forward(input);
  const auto single_grads = single.parameter_gradients(d_output.cast<float>());
  const auto twin_grads = twin_cached.parameter_gradients(d_output);
  for (std::size_t b = 0; b < twin_grads.size(); ++b) {
    EXPECT_TRUE(single_grads[b].cast<double>().isApprox(twin_grads[b], 1e-4)) << "block " << b;
  }
  std::stringstream file;
  single.write(file);
  EXPECT_EQ(read_mlp<float>(file).parameters(), single.parameters());
}

TEST(Mlp, FirstPreactivationPassesAgreeWithTheFullPass) {
  GradientCase c = small_random_case();
  const Eigen::MatrixXd& w0 = c.net.parameters()[0];
  Eigen::MatrixXd z0 = w0 * c.input;
  z0.colwise() += c.net.parameters()[1].col(0);
  const Eigen::MatrixXd full = c.net.forward(c.input);
  const ParameterList full_grads = c.net.parameter_gradients(c.loss_weights);
  const Eigen::MatrixXd full_input_rows = c.net.input_gradient_rows(c.loss_weights, 1, 2);

  EXPECT_TRUE(c.net.predict_from_first_preactivation(z0).isApprox(full, 1e-12));
  EXPECT_TRUE(c.net.forward_from_first_preactivation(z0).isApprox(full, 1e-12));
  ParameterList grads(full_grads.size());
  const Eigen::MatrixXd delta = c.net.first_layer_delta(c.loss_weights, &grads);
  // The caller completes the first layer: dW0 = delta x^T, db0 = row sums.
  EXPECT_TRUE((delta * c.input.transpose()).isApprox(full_grads[0], 1e-12));
  EXPECT_TRUE(delta.rowwise().sum().isApprox(full_grads[1], 1e-12));
  for (std::size_t b = 2; b < grads.size(); ++b) {
    EXPECT_TRUE(grads[b].isApprox(full_grads[b], 1e-12)) << "block " << b;
  }
  EXPECT_TRUE(c.net.input_gradient_rows(c.loss_weights, 1, 2).isApprox(full_input_rows, 1e-12));
}

TEST(Mlp, LearnsXorWithAdam) {
  std::mt19937_64 rng(2024);
  Mlp net(MlpConfig{.input_dim = 2, .output_dim = 1, .hidden_dims = {16}}, rng);
  Adam adam(AdamConfig{.learning_rate = 0.01}, net.parameters());
  Eigen::MatrixXd inputs(2, 4);
  inputs << 0, 0, 1, 1,
            0, 1, 0, 1;
  Eigen::MatrixXd targets(1, 4);
  targets << 0, 1, 1, 0;

  const auto mse = [&] { return (net.predict(inputs) - targets).squaredNorm() / 4.0; };
  const double initial_loss = mse();
  for (int step = 0; step < 2000; ++step) {
    const Eigen::MatrixXd error = net.forward(inputs) - targets;
    adam.step(net.parameters(), net.backward(error * (2.0 / 4.0)).parameters);
  }
  EXPECT_GT(initial_loss, 0.1);
  EXPECT_LT(mse(), 1e-3);
}

}  // namespace
}  // namespace agvsim::learning
