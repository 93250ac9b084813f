// Fully connected ReLU network with cached forward pass and backpropagation.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017; K. He et al., ICCV 2015 (He init); X. Glorot,
// Y. Bengio, AISTATS 2010 (Xavier init).
#include "agvsim/policies/learning/mlp.hpp"

#include "learning_kernels_eigen.hpp"
#include "model_payload_limits.hpp"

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

template <typename Scalar>
BasicParameterList<Scalar> zero_parameters(const std::vector<Eigen::Index>& dims) {
  using Matrix = typename BasicParameterList<Scalar>::value_type;
  BasicParameterList<Scalar> blocks;
  for (std::size_t l = 0; l + 1 < dims.size(); ++l) {
    blocks.push_back(Matrix::Zero(dims[l + 1], dims[l]));
    blocks.push_back(Matrix::Zero(dims[l + 1], 1));
  }
  return blocks;
}

}  // namespace

template <typename Scalar>
BasicMlp<Scalar>::BasicMlp(std::vector<Eigen::Index> layer_dims)
    : layer_dims_(std::move(layer_dims)), parameters_(zero_parameters<Scalar>(layer_dims_)) {
  assert(layer_dims_.size() >= 2);
  assert(std::all_of(layer_dims_.begin(), layer_dims_.end(), [](Eigen::Index dim) { return dim > 0; }));
}

template <typename Scalar>
BasicMlp<Scalar>::BasicMlp(const MlpConfig& config, std::mt19937_64& rng) : BasicMlp(layer_dims_of(config)) {
  for (std::size_t l = 0; l < layer_count(); ++l) {
    const auto fan_in = static_cast<double>(layer_dims_[l]);
    const auto fan_out = static_cast<double>(layer_dims_[l + 1]);
    Matrix& weights = parameters_[2 * l];
    const bool is_output = l + 1 == layer_count();
    // Draws in double whatever the scalar, so float and double networks of
    // one seed start from the same weights (up to rounding).
    if (is_output) {
      const double limit = std::sqrt(6.0 / (fan_in + fan_out));
      std::uniform_real_distribution<double> draw(-limit, limit);
      weights = weights.unaryExpr([&](Scalar) { return static_cast<Scalar>(draw(rng)); });
    } else {
      std::normal_distribution<double> draw(0.0, std::sqrt(2.0 / fan_in));
      weights = weights.unaryExpr([&](Scalar) { return static_cast<Scalar>(draw(rng)); });
    }
  }
}

template <typename Scalar>
void BasicMlp<Scalar>::run_from_first_preactivation(Matrix z0) {
  assert(z0.rows() == layer_dims_[1]);
  activations_.resize(layer_count() + 1);
  activations_[1] = std::move(z0);
  for (std::size_t l = 1; l < layer_count(); ++l) {
    activations_[l] = activations_[l].cwiseMax(Scalar{0});
    kernels::product(*kernels_, activations_[l + 1], parameters_[2 * l], false, activations_[l], false);
    activations_[l + 1].colwise() += parameters_[2 * l + 1].col(0);
  }
}

template <typename Scalar>
auto BasicMlp<Scalar>::forward(const Matrix& input) -> const Matrix& {
  assert(input.rows() == input_dim());
  Matrix z0;
  kernels::product(*kernels_, z0, parameters_[0], false, input, false);
  z0.colwise() += parameters_[1].col(0);
  run_from_first_preactivation(std::move(z0));
  activations_[0] = input;
  return activations_.back();
}

template <typename Scalar>
auto BasicMlp<Scalar>::forward_from_first_preactivation(Matrix z0) -> const Matrix& {
  run_from_first_preactivation(std::move(z0));
  activations_[0].resize(0, 0);
  return activations_.back();
}

template <typename Scalar>
auto BasicMlp<Scalar>::predict(const Matrix& input) const -> Matrix {
  assert(input.rows() == input_dim());
  Matrix z0;
  kernels::product(*kernels_, z0, parameters_[0], false, input, false);
  z0.colwise() += parameters_[1].col(0);
  return predict_from_first_preactivation(std::move(z0));
}

template <typename Scalar>
auto BasicMlp<Scalar>::predict_from_first_preactivation(Matrix z0) const -> Matrix {
  assert(z0.rows() == layer_dims_[1]);
  Matrix x = std::move(z0);
  for (std::size_t l = 1; l < layer_count(); ++l) {
    x = x.cwiseMax(Scalar{0});
    Matrix z;
    kernels::product(*kernels_, z, parameters_[2 * l], false, x, false);
    z.colwise() += parameters_[2 * l + 1].col(0);
    x = std::move(z);
  }
  return x;
}

template <typename Scalar>
auto BasicMlp<Scalar>::backward(const Matrix& d_output) const -> Gradients {
  Gradients grads;
  grads.parameters = parameter_gradients(d_output);
  grads.input = input_gradient_rows(d_output, 0, input_dim());
  return grads;
}

template <typename Scalar>
auto BasicMlp<Scalar>::first_layer_delta(const Matrix& d_output, Parameters* gradients) const -> Matrix {
  assert(activations_.size() == layer_count() + 1 && "backward needs a forward pass first");
  assert(d_output.rows() == output_dim() && d_output.cols() == activations_.back().cols());
  assert(gradients == nullptr || gradients->size() == parameters_.size());
  // delta: dLoss/d(pre-activation) of the current layer.
  Matrix delta = d_output;
  for (std::size_t l = layer_count(); l-- > 1;) {
    const Matrix& layer_input = activations_[l];
    if (gradients != nullptr) {
      kernels::product(*kernels_, (*gradients)[2 * l], delta, false, layer_input, true);
      (*gradients)[2 * l + 1] = delta.rowwise().sum();
    }
    // ReLU passes gradient only where its output was positive.
    Matrix d_layer_input;
    kernels::product(*kernels_, d_layer_input, parameters_[2 * l], true, delta, false);
    delta = (layer_input.array() > Scalar{0}).select(d_layer_input, Scalar{0});
  }
  return delta;
}

template <typename Scalar>
auto BasicMlp<Scalar>::parameter_gradients(const Matrix& d_output) const -> Parameters {
  assert(activations_.size() == layer_count() + 1 && activations_[0].size() > 0 &&
         "parameter gradients need a forward() with the input first");
  Parameters grads(parameters_.size());
  const Matrix delta = first_layer_delta(d_output, &grads);
  kernels::product(*kernels_, grads[0], delta, false, activations_[0], true);
  grads[1] = delta.rowwise().sum();
  return grads;
}

template <typename Scalar>
auto BasicMlp<Scalar>::input_gradient_rows(const Matrix& d_output, Eigen::Index first_row,
                                           Eigen::Index rows) const -> Matrix {
  assert(first_row >= 0 && rows >= 0 && first_row + rows <= input_dim());
  Matrix out;
  kernels::product(*kernels_, out, parameters_[0].middleCols(first_row, rows), true,
                   first_layer_delta(d_output, nullptr), false);
  return out;
}

template <typename Scalar>
void BasicMlp<Scalar>::write(std::ostream& out) const {
  out << kMlpFileMagic << ' ' << kMlpFileVersion << '\n' << layer_dims_.size();
  for (Eigen::Index dim : layer_dims_) out << ' ' << dim;
  out << '\n';
  // Shortest round-trip representation, so read() restores every bit.
  for (const Matrix& block : parameters_) {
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
  try {
    model_payload::check_count(in, count, model_payload::kMaxLayers, model_payload::kMinBytesPerNumber,
                               "MLP stream: layer count");
  } catch (const std::runtime_error& e) {
    throw MlpFormatError(e.what());
  }
  std::vector<Eigen::Index> dims(count);
  for (Eigen::Index& dim : dims) {
    if (!(in >> dim) || dim <= 0) throw MlpFormatError("MLP stream: bad layer width");
    if (static_cast<std::size_t>(dim) > model_payload::kMaxLayerWidth) {
      throw MlpFormatError(fmt::format("MLP stream: layer width {} is more than the limit of {}", dim,
                                       model_payload::kMaxLayerWidth));
    }
  }
  // Every weight and bias is written as text, so a stream too short for
  // them is refused before they are allocated. Widths <= 2^20 and <= 64
  // layers: the sum cannot overflow.
  std::size_t parameters = 0;
  for (std::size_t l = 0; l + 1 < dims.size(); ++l) {
    parameters += static_cast<std::size_t>(dims[l + 1]) * (static_cast<std::size_t>(dims[l]) + 1);
  }
  try {
    model_payload::check_count(in, parameters, std::numeric_limits<std::size_t>::max(),
                               model_payload::kMinBytesPerNumber, "MLP stream: parameters");
  } catch (const std::runtime_error& e) {
    throw MlpFormatError(e.what());
  }
  return dims;
}

template <typename Scalar>
void read_blocks(std::istream& in, BasicParameterList<Scalar>& blocks) {
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    auto& block = blocks[b];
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

template <typename Scalar>
void BasicMlp<Scalar>::read(std::istream& in) {
  const std::vector<Eigen::Index> dims = read_header(in);
  if (dims != layer_dims_) {
    throw MlpFormatError(fmt::format("MLP stream has layer widths {} but the network has {}",
                                     fmt::join(dims, "-"), fmt::join(layer_dims_, "-")));
  }
  Parameters loaded = zero_parameters<Scalar>(dims);
  read_blocks(in, loaded);
  parameters_ = std::move(loaded);
  activations_.clear();
}

template <typename Scalar>
BasicMlp<Scalar> read_mlp(std::istream& in) {
  BasicMlp<Scalar> net(read_header(in));
  read_blocks(in, net.parameters_);
  return net;
}

template <typename Scalar>
void soft_update(BasicMlp<Scalar>& target, const BasicMlp<Scalar>& source, double tau) {
  assert(target.layer_dims() == source.layer_dims());
  assert(tau >= 0.0 && tau <= 1.0);
  auto& theta_target = target.parameters();
  const auto& theta = source.parameters();
  const auto keep = static_cast<Scalar>(1.0 - tau);
  const auto take = static_cast<Scalar>(tau);
  for (std::size_t b = 0; b < theta.size(); ++b) {
    theta_target[b] = take * theta[b] + keep * theta_target[b];
  }
}

template class BasicMlp<float>;
template class BasicMlp<double>;
template BasicMlp<float> read_mlp<float>(std::istream&);
template BasicMlp<double> read_mlp<double>(std::istream&);
template void soft_update(BasicMlp<float>&, const BasicMlp<float>&, double);
template void soft_update(BasicMlp<double>&, const BasicMlp<double>&, double);

}  // namespace agvsim::learning
