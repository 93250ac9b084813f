// Adam optimiser with per-parameter first and second moment estimates.
//
// D. P. Kingma, J. Ba, "Adam: A Method for Stochastic Optimization", ICLR 2015
// (Algorithm 1, with bias-corrected moments). R. Lowe et al., NeurIPS 2017
// (MADDPG trains actors and critics with Adam, learning rate 1e-2).
#pragma once

#include "agvsim/policies/learning/kernels.hpp"
#include "agvsim/policies/learning/parameters.hpp"

#include <cstdint>

namespace agvsim::learning {

struct AdamConfig {
  double learning_rate = 1e-2;  // MADDPG reference value
  double beta1 = 0.9;           // decay of the first moment (mean)
  double beta2 = 0.999;         // decay of the second moment (uncentred variance)
  double epsilon = 1e-8;        // keeps the step finite where the variance is ~0
};

template <typename Scalar>
class BasicAdam {
 public:
  using Parameters = BasicParameterList<Scalar>;
  using Matrix = typename Parameters::value_type;
  // Moments start at zero, shaped like `parameters`.
  BasicAdam(const AdamConfig& config, const Parameters& parameters);

  // One update theta <- theta - lr * m_hat / (sqrt(v_hat) + eps), gradients
  // being of the loss to minimise, in the layout of `parameters`.
  void step(Parameters& parameters, const Parameters& gradients);

  const AdamConfig& config() const { return config_; }
  std::int64_t step_count() const { return step_count_; }
  // The kernel variant a float step runs on (kernels::selected() unless set).
  void set_kernels(const kernels::Table& table) { kernels_ = &table; }

 private:
  AdamConfig config_;
  Parameters first_moment_;
  Parameters second_moment_;
  std::int64_t step_count_ = 0;
  const kernels::Table* kernels_ = &kernels::selected();
};

using Adam = BasicAdam<float>;

}  // namespace agvsim::learning
