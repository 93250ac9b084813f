// Adam optimiser.
//
// D. P. Kingma, J. Ba, "Adam: A Method for Stochastic Optimization", ICLR 2015.
#include "agvsim/policies/learning/adam.hpp"

#include <cassert>
#include <cmath>

namespace agvsim::learning {

Adam::Adam(const AdamConfig& config, const ParameterList& parameters) : config_(config) {
  assert(config.learning_rate > 0.0 && config.epsilon > 0.0);
  assert(config.beta1 >= 0.0 && config.beta1 < 1.0 && config.beta2 >= 0.0 && config.beta2 < 1.0);
  for (const Eigen::MatrixXd& block : parameters) {
    first_moment_.push_back(Eigen::MatrixXd::Zero(block.rows(), block.cols()));
    second_moment_.push_back(Eigen::MatrixXd::Zero(block.rows(), block.cols()));
  }
}

void Adam::step(ParameterList& parameters, const ParameterList& gradients) {
  assert(parameters.size() == first_moment_.size() && gradients.size() == first_moment_.size());
  ++step_count_;
  const auto t = static_cast<double>(step_count_);
  const double bias_correction1 = 1.0 - std::pow(config_.beta1, t);
  const double bias_correction2 = 1.0 - std::pow(config_.beta2, t);
  for (std::size_t b = 0; b < parameters.size(); ++b) {
    const Eigen::MatrixXd& g = gradients[b];
    assert(g.rows() == parameters[b].rows() && g.cols() == parameters[b].cols());
    Eigen::MatrixXd& m = first_moment_[b];
    Eigen::MatrixXd& v = second_moment_[b];
    m = config_.beta1 * m + (1.0 - config_.beta1) * g;
    v = config_.beta2 * v + (1.0 - config_.beta2) * g.cwiseAbs2();
    parameters[b].array() -= config_.learning_rate * (m.array() / bias_correction1) /
                             ((v.array() / bias_correction2).sqrt() + config_.epsilon);
  }
}

}  // namespace agvsim::learning
