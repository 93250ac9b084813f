// Adam optimiser.
//
// D. P. Kingma, J. Ba, "Adam: A Method for Stochastic Optimization", ICLR 2015.
#include "agvsim/policies/learning/adam.hpp"

#include <cassert>
#include <cmath>
#include <type_traits>

namespace agvsim::learning {

template <typename Scalar>
BasicAdam<Scalar>::BasicAdam(const AdamConfig& config, const Parameters& parameters) : config_(config) {
  assert(config.learning_rate > 0.0 && config.epsilon > 0.0);
  assert(config.beta1 >= 0.0 && config.beta1 < 1.0 && config.beta2 >= 0.0 && config.beta2 < 1.0);
  for (const auto& block : parameters) {
    first_moment_.push_back(Matrix::Zero(block.rows(), block.cols()));
    second_moment_.push_back(Matrix::Zero(block.rows(), block.cols()));
  }
}

template <typename Scalar>
void BasicAdam<Scalar>::step(Parameters& parameters, const Parameters& gradients) {
  assert(parameters.size() == first_moment_.size() && gradients.size() == first_moment_.size());
  ++step_count_;
  const auto t = static_cast<double>(step_count_);
  const auto bias_correction1 = static_cast<Scalar>(1.0 - std::pow(config_.beta1, t));
  const auto bias_correction2 = static_cast<Scalar>(1.0 - std::pow(config_.beta2, t));
  const auto beta1 = static_cast<Scalar>(config_.beta1);
  const auto beta2 = static_cast<Scalar>(config_.beta2);
  const auto learning_rate = static_cast<Scalar>(config_.learning_rate);
  const auto epsilon = static_cast<Scalar>(config_.epsilon);
  for (std::size_t b = 0; b < parameters.size(); ++b) {
    const auto& g = gradients[b];
    assert(g.rows() == parameters[b].rows() && g.cols() == parameters[b].cols());
    auto& m = first_moment_[b];
    auto& v = second_moment_[b];
    if constexpr (std::is_same_v<Scalar, float>) {
      kernels_->adam_step(parameters[b].data(), m.data(), v.data(), g.data(), g.size(),
                          kernels::AdamStep{beta1, beta2, learning_rate, epsilon, bias_correction1,
                                            bias_correction2});
    } else {
      m = beta1 * m + (Scalar{1} - beta1) * g;
      v = beta2 * v + (Scalar{1} - beta2) * g.cwiseAbs2();
      parameters[b].array() -= learning_rate * (m.array() / bias_correction1) /
                               ((v.array() / bias_correction2).sqrt() + epsilon);
    }
  }
}

template class BasicAdam<float>;
template class BasicAdam<double>;

}  // namespace agvsim::learning
