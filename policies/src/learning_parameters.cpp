// Global-norm gradient clipping, as in the MADDPG reference code.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017.
#include "agvsim/policies/learning/parameters.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim::learning {

double global_norm(const ParameterList& blocks) {
  double sum_of_squares = 0.0;
  for (const Eigen::MatrixXd& block : blocks) sum_of_squares += block.squaredNorm();
  return std::sqrt(sum_of_squares);
}

double clip_by_global_norm(ParameterList& gradients, double max_norm) {
  assert(max_norm > 0.0);
  const double norm = global_norm(gradients);
  if (norm > max_norm) {
    const double scale = max_norm / std::max(norm, max_norm);
    for (Eigen::MatrixXd& block : gradients) block *= scale;
  }
  return norm;
}

}  // namespace agvsim::learning
