// Fully connected ReLU network with cached forward pass and backpropagation.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017; K. He et al., ICCV 2015 (He init); X. Glorot,
// Y. Bengio, AISTATS 2010 (Xavier init).
#include "agvsim/policies/learning/mlp.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <string>
#include <utility>

namespace agvsim::learning {
namespace {

constexpr const char* kMlpFileMagic = "agvsim-mlp";
constexpr int kMlpFileVersion = 1;

std::vector<Eigen::Index> layer_dims_of(const MlpConfig& config) {
  std::vector<Eigen::Index> dims;
  dims.push_back(config.input_dim);
  dims.insert(dims.end(), config.hidden_dims.begin(), config.hidden_dims.end());
  dims.push_back(config.output_dim);
  return dims;
}

ParameterList zero_parameters(const std::vector<Eigen::Index>& dims) {
  ParameterList blocks;
  for (std::size_t l = 0; l + 1 < dims.size(); ++l) {
    blocks.push_back(Eigen::MatrixXd::Zero(dims[l + 1], dims[l]));
    blocks.push_back(Eigen::MatrixXd::Zero(dims[l + 1], 1));
  }
  return blocks;
}

// Affine map of a batch: W * x + b for every column x.
Eigen::MatrixXd affine(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& bias,
                       const Eigen::MatrixXd& input) {
  Eigen::MatrixXd out = weights * input;
  out.colwise() += bias.col(0);
  return out;
}

}  // namespace

Mlp::Mlp(std::vector<Eigen::Index> layer_dims)
    : layer_dims_(std::move(layer_dims)), parameters_(zero_parameters(layer_dims_)) {
  assert(layer_dims_.size() >= 2);
  assert(std::all_of(layer_dims_.begin(), layer_dims_.end(), [](Eigen::Index dim) { return dim > 0; }));
}

Mlp::Mlp(const MlpConfig& config, std::mt19937_64& rng) : Mlp(layer_dims_of(config)) {
  for (std::size_t l = 0; l < layer_count(); ++l) {
    const auto fan_in = static_cast<double>(layer_dims_[l]);
    const auto fan_out = static_cast<double>(layer_dims_[l + 1]);
    Eigen::MatrixXd& weights = parameters_[2 * l];
    const bool is_output = l + 1 == layer_count();
    if (is_output) {
      const double limit = std::sqrt(6.0 / (fan_in + fan_out));
      std::uniform_real_distribution<double> draw(-limit, limit);
      weights = weights.unaryExpr([&](double) { return draw(rng); });
    } else {
      std::normal_distribution<double> draw(0.0, std::sqrt(2.0 / fan_in));
      weights = weights.unaryExpr([&](double) { return draw(rng); });
    }
  }
}

const Eigen::MatrixXd& Mlp::forward(const Eigen::MatrixXd& input) {
  assert(input.rows() == input_dim());
  activations_.resize(layer_count() + 1);
  activations_[0] = input;
  for (std::size_t l = 0; l < layer_count(); ++l) {
    activations_[l + 1] = affine(parameters_[2 * l], parameters_[2 * l + 1], activations_[l]);
    if (l + 1 < layer_count()) activations_[l + 1] = activations_[l + 1].cwiseMax(0.0);
  }
  return activations_.back();
}

Eigen::MatrixXd Mlp::predict(const Eigen::MatrixXd& input) const {
  assert(input.rows() == input_dim());
  Eigen::MatrixXd x = input;
  for (std::size_t l = 0; l < layer_count(); ++l) {
    x = affine(parameters_[2 * l], parameters_[2 * l + 1], x);
    if (l + 1 < layer_count()) x = x.cwiseMax(0.0);
  }
  return x;
}

MlpGradients Mlp::backward(const Eigen::MatrixXd& d_output) const {
  MlpGradients grads;
  grads.parameters = parameter_gradients(d_output);
  grads.input = input_gradient_rows(d_output, 0, input_dim());
  return grads;
}

ParameterList Mlp::parameter_gradients(const Eigen::MatrixXd& d_output) const {
  assert(activations_.size() == layer_count() + 1 && "backward needs a forward() first");
  assert(d_output.rows() == output_dim() && d_output.cols() == activations_.back().cols());
  ParameterList grads(parameters_.size());
  // delta: dLoss/d(pre-activation) of the current layer.
  Eigen::MatrixXd delta = d_output;
  for (std::size_t l = layer_count(); l-- > 0;) {
    const Eigen::MatrixXd& layer_input = activations_[l];
    grads[2 * l].noalias() = delta * layer_input.transpose();
    grads[2 * l + 1] = delta.rowwise().sum();
    if (l == 0) break;
    // ReLU passes gradient only where its output was positive.
    const Eigen::MatrixXd d_layer_input = parameters_[2 * l].transpose() * delta;
    delta = (layer_input.array() > 0.0).select(d_layer_input, 0.0);
  }
  return grads;
}

Eigen::MatrixXd Mlp::input_gradient_rows(const Eigen::MatrixXd& d_output, Eigen::Index first_row,
                                         Eigen::Index rows) const {
  assert(activations_.size() == layer_count() + 1 && "backward needs a forward() first");
  assert(first_row >= 0 && rows >= 0 && first_row + rows <= input_dim());
  Eigen::MatrixXd delta = d_output;
  for (std::size_t l = layer_count(); l-- > 1;) {
    const Eigen::MatrixXd d_layer_input = parameters_[2 * l].transpose() * delta;
    delta = (activations_[l].array() > 0.0).select(d_layer_input, 0.0);
  }
  return parameters_[0].middleCols(first_row, rows).transpose() * delta;
}

void Mlp::write(std::ostream& out) const {
  out << kMlpFileMagic << ' ' << kMlpFileVersion << '\n' << layer_dims_.size();
  for (Eigen::Index dim : layer_dims_) out << ' ' << dim;
  out << '\n';
  // Shortest round-trip representation, so read() restores every bit.
  for (const Eigen::MatrixXd& block : parameters_) {
    for (Eigen::Index r = 0; r < block.rows(); ++r) {
      for (Eigen::Index c = 0; c < block.cols(); ++c) {
        out << (c == 0 ? "" : " ") << fmt::format("{}", block(r, c));
      }
      out << '\n';
    }
  }
  if (!out) throw MlpFormatError("cannot write MLP parameters");
}

namespace {

std::vector<Eigen::Index> read_header(std::istream& in) {
  std::string magic;
  int version = 0;
  if (!(in >> magic >> version) || magic != kMlpFileMagic) {
    throw MlpFormatError(fmt::format("not an MLP parameter stream (expected '{}')", kMlpFileMagic));
  }
  if (version != kMlpFileVersion) {
    throw MlpFormatError(
        fmt::format("MLP format version {} (this build reads {})", version, kMlpFileVersion));
  }
  std::size_t count = 0;
  if (!(in >> count) || count < 2) throw MlpFormatError("MLP stream: bad layer count");
  std::vector<Eigen::Index> dims(count);
  for (Eigen::Index& dim : dims) {
    if (!(in >> dim) || dim <= 0) throw MlpFormatError("MLP stream: bad layer width");
  }
  return dims;
}

void read_blocks(std::istream& in, ParameterList& blocks) {
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    Eigen::MatrixXd& block = blocks[b];
    for (Eigen::Index r = 0; r < block.rows(); ++r) {
      for (Eigen::Index c = 0; c < block.cols(); ++c) {
        if (!(in >> block(r, c)) || !std::isfinite(block(r, c))) {
          throw MlpFormatError(
              fmt::format("MLP stream: block {} ends early or holds a bad value at ({}, {})", b, r, c));
        }
      }
    }
  }
}

}  // namespace

void Mlp::read(std::istream& in) {
  const std::vector<Eigen::Index> dims = read_header(in);
  if (dims != layer_dims_) {
    throw MlpFormatError(fmt::format("MLP stream has layer widths {} but the network has {}",
                                     fmt::join(dims, "-"), fmt::join(layer_dims_, "-")));
  }
  ParameterList loaded = zero_parameters(dims);
  read_blocks(in, loaded);
  parameters_ = std::move(loaded);
  activations_.clear();
}

Mlp read_mlp(std::istream& in) {
  Mlp net(read_header(in));
  read_blocks(in, net.parameters_);
  return net;
}

void soft_update(Mlp& target, const Mlp& source, double tau) {
  assert(target.layer_dims() == source.layer_dims());
  assert(tau >= 0.0 && tau <= 1.0);
  ParameterList& theta_target = target.parameters();
  const ParameterList& theta = source.parameters();
  for (std::size_t b = 0; b < theta.size(); ++b) {
    theta_target[b] = tau * theta[b] + (1.0 - tau) * theta_target[b];
  }
}

}  // namespace agvsim::learning
