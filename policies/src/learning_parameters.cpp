// Global-norm gradient clipping, as in the MADDPG reference code.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017.
#include "agvsim/policies/learning/parameters.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim::learning {

template <typename Scalar>
double global_norm(const BasicParameterList<Scalar>& blocks) {
  double sum_of_squares = 0.0;
  for (const auto& block : blocks) sum_of_squares += block.template cast<double>().squaredNorm();
  return std::sqrt(sum_of_squares);
}

template <typename Scalar>
double clip_by_global_norm(BasicParameterList<Scalar>& gradients, double max_norm) {
  assert(max_norm > 0.0);
  const double norm = global_norm(gradients);
  if (norm > max_norm) {
    const auto scale = static_cast<Scalar>(max_norm / std::max(norm, max_norm));
    for (auto& block : gradients) block *= scale;
  }
  return norm;
}

template double global_norm(const BasicParameterList<float>&);
template double global_norm(const BasicParameterList<double>&);
template double clip_by_global_norm(BasicParameterList<float>&, double);
template double clip_by_global_norm(BasicParameterList<double>&, double);

}  // namespace agvsim::learning
