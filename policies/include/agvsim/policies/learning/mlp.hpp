// Fully connected network (multi-layer perceptron) for MADDPG actors and
// critics: ReLU hidden layers, linear output layer.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017 (two hidden layers of 64 units in the reference
// code); K. He et al., "Delving Deep into Rectifiers", ICCV 2015 (He init for
// ReLU layers); X. Glorot, Y. Bengio, "Understanding the difficulty of training
// deep feedforward neural networks", AISTATS 2010 (Xavier init for the linear
// output layer).
//
// Batch convention: a batch is a matrix with ONE COLUMN PER SAMPLE (Eigen is
// column-major, so each sample is contiguous). Input is input_dim x batch,
// output is output_dim x batch. Gradients passed to and returned by backward
// are of the loss as given: averaging over the batch is the caller's choice.
#pragma once

#include "agvsim/policies/learning/kernels.hpp"
#include "agvsim/policies/learning/parameters.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <iosfwd>
#include <random>
#include <stdexcept>
#include <vector>

namespace agvsim::learning {

struct MlpConfig {
  Eigen::Index input_dim = 1;
  Eigen::Index output_dim = 1;
  // Widths of the ReLU hidden layers, input side first; MADDPG uses 2 x 64.
  std::vector<Eigen::Index> hidden_dims = {64, 64};
};

// Thrown by Mlp::read / read_mlp when a stream is not an Mlp file or does not
// fit the network it is read into.
struct MlpFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename Scalar>
struct BasicMlpGradients {
  BasicParameterList<Scalar> parameters;  // same layout as Mlp::parameters()
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> input;  // dLoss/dInput, input_dim x batch
};

template <typename Scalar>
class BasicMlp;
// Builds a network of the widths stored in the stream; throws MlpFormatError.
template <typename Scalar = float>
BasicMlp<Scalar> read_mlp(std::istream& in);

// Instantiated for float (training and acting) and double (gradient checks).
template <typename Scalar>
class BasicMlp {
 public:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Parameters = BasicParameterList<Scalar>;
  using Gradients = BasicMlpGradients<Scalar>;

  // Draws initial weights from rng: He-normal for ReLU layers, Xavier-uniform
  // for the output layer; biases start at zero.
  BasicMlp(const MlpConfig& config, std::mt19937_64& rng);

  // Forward pass that caches the activations backward() needs.
  const Matrix& forward(const Matrix& input);
  // Forward pass without touching the cache (target networks, execution).
  Matrix predict(const Matrix& input) const;
  // Forward passes from a given first-layer pre-activation z0 = W0 x + b0
  // (layer_dims()[1] x batch), for callers that can form z0 cheaper than
  // W0 * x: a joint input whose blocks live in separate matrices, or an
  // input that differs from an earlier one in a few rows. The cached variant
  // keeps no input, so only first_layer_delta() and input_gradient_rows()
  // may follow it.
  const Matrix& forward_from_first_preactivation(Matrix z0);
  Matrix predict_from_first_preactivation(Matrix z0) const;

  // Backpropagates dLoss/dOutput (output_dim x batch) through the batch of
  // the last forward() call.
  Gradients backward(const Matrix& d_output) const;
  // Only the parameter gradients (Gradients::input left empty): a critic
  // update needs no gradient w.r.t. its joint input, the largest product.
  Parameters parameter_gradients(const Matrix& d_output) const;
  // Only dLoss/dInput for input rows [first_row, first_row + rows), without
  // parameter gradients: the MADDPG actor update needs the critic's gradient
  // w.r.t. one agent's action block of the joint input, nothing else.
  Matrix input_gradient_rows(const Matrix& d_output, Eigen::Index first_row, Eigen::Index rows) const;
  // dLoss/dz0 (z0 the first layer's pre-activation) through the last forward
  // pass; with `gradients` (shaped like parameters()) also the gradients of
  // W1, b1, ... written into it, W0 and b0 left to the caller, who knows how
  // the input is made up: dW0 = delta x^T, db0 = the row sums of delta.
  Matrix first_layer_delta(const Matrix& d_output, Parameters* gradients) const;

  // Blocks in order W0, b0, W1, b1, ...; W_l is out x in, b_l is out x 1.
  const Parameters& parameters() const { return parameters_; }
  Parameters& parameters() { return parameters_; }
  // Layer widths, input first and output last.
  const std::vector<Eigen::Index>& layer_dims() const { return layer_dims_; }
  Eigen::Index input_dim() const { return layer_dims_.front(); }
  Eigen::Index output_dim() const { return layer_dims_.back(); }
  std::size_t layer_count() const { return layer_dims_.size() - 1; }

  // The kernel variant the float products run on (kernels::selected() unless
  // set): a test compares variants, a learner keeps all its networks on one.
  void set_kernels(const kernels::Table& table) { kernels_ = &table; }
  const kernels::Table& kernel_table() const { return *kernels_; }

  // Text format, exact for the scalar type (shortest round-trip digits):
  // header line, layer widths, then every parameter block row by row.
  void write(std::ostream& out) const;
  // Replaces the parameters by those in the stream; throws MlpFormatError if
  // the header or the layer widths do not match this network.
  void read(std::istream& in);

 private:
  explicit BasicMlp(std::vector<Eigen::Index> layer_dims);
  friend BasicMlp read_mlp<Scalar>(std::istream& in);
  // Fills activations_[1..] from the first layer's pre-activation.
  void run_from_first_preactivation(Matrix z0);

  std::vector<Eigen::Index> layer_dims_;
  Parameters parameters_;
  // activations_[0] is the input (empty after forward_from_first_preactivation),
  // activations_[l] the output of layer l (after ReLU for hidden layers);
  // empty until the first forward pass.
  std::vector<Matrix> activations_;
  const kernels::Table* kernels_ = &kernels::selected();
};

using Mlp = BasicMlp<float>;
using MlpGradients = BasicMlpGradients<float>;

// Polyak averaging of target networks: theta' <- tau*theta + (1-tau)*theta'.
// Both networks must have the same layer widths.
template <typename Scalar>
void soft_update(BasicMlp<Scalar>& target, const BasicMlp<Scalar>& source, double tau);

}  // namespace agvsim::learning
