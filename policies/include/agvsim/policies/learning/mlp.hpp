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

struct MlpGradients {
  ParameterList parameters;  // same layout as Mlp::parameters()
  Eigen::MatrixXd input;     // dLoss/dInput, input_dim x batch
};

class Mlp {
 public:
  // Draws initial weights from rng: He-normal for ReLU layers, Xavier-uniform
  // for the output layer; biases start at zero.
  Mlp(const MlpConfig& config, std::mt19937_64& rng);

  // Forward pass that caches the activations backward() needs.
  const Eigen::MatrixXd& forward(const Eigen::MatrixXd& input);
  // Forward pass without touching the cache (target networks, execution).
  Eigen::MatrixXd predict(const Eigen::MatrixXd& input) const;
  // Backpropagates dLoss/dOutput (output_dim x batch) through the batch of
  // the last forward() call.
  MlpGradients backward(const Eigen::MatrixXd& d_output) const;
  // Only the parameter gradients (MlpGradients::input left empty): a critic
  // update needs no gradient w.r.t. its joint input, the largest product.
  ParameterList parameter_gradients(const Eigen::MatrixXd& d_output) const;
  // Only dLoss/dInput for input rows [first_row, first_row + rows), without
  // parameter gradients: the MADDPG actor update needs the critic's gradient
  // w.r.t. one agent's action block of the joint input, nothing else.
  Eigen::MatrixXd input_gradient_rows(const Eigen::MatrixXd& d_output, Eigen::Index first_row,
                                      Eigen::Index rows) const;

  // Blocks in order W0, b0, W1, b1, ...; W_l is out x in, b_l is out x 1.
  const ParameterList& parameters() const { return parameters_; }
  ParameterList& parameters() { return parameters_; }
  // Layer widths, input first and output last.
  const std::vector<Eigen::Index>& layer_dims() const { return layer_dims_; }
  Eigen::Index input_dim() const { return layer_dims_.front(); }
  Eigen::Index output_dim() const { return layer_dims_.back(); }
  std::size_t layer_count() const { return layer_dims_.size() - 1; }

  // Text format, exact for doubles: header line, layer widths, then every
  // parameter block row by row.
  void write(std::ostream& out) const;
  // Replaces the parameters by those in the stream; throws MlpFormatError if
  // the header or the layer widths do not match this network.
  void read(std::istream& in);

 private:
  explicit Mlp(std::vector<Eigen::Index> layer_dims);
  friend Mlp read_mlp(std::istream& in);

  std::vector<Eigen::Index> layer_dims_;
  ParameterList parameters_;
  // activations_[0] is the input, activations_[l] the output of layer l
  // (after ReLU for hidden layers); empty until the first forward().
  std::vector<Eigen::MatrixXd> activations_;
};

// Builds a network of the widths stored in the stream; throws MlpFormatError.
Mlp read_mlp(std::istream& in);

// Polyak averaging of target networks: theta' <- tau*theta + (1-tau)*theta'.
// Both networks must have the same layer widths.
void soft_update(Mlp& target, const Mlp& source, double tau);

}  // namespace agvsim::learning
