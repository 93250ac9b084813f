// A model's trainable parameters (and their gradients) as a list of Eigen
// matrices: the shared currency of Mlp, Adam and clip_by_global_norm, so the
// optimiser never needs to know which network it is training.
//
// R. Lowe et al., "Multi-Agent Actor-Critic for Mixed Cooperative-Competitive
// Environments", NeurIPS 2017 (MADDPG; its reference code clips gradients by
// global norm 0.5 before every Adam step).
#pragma once

#include <Eigen/Core>

#include <vector>

namespace agvsim::learning {

// Parameters or gradients, one matrix per weight or bias block. A gradient
// list always has the same shapes, in the same order, as its parameter list.
// Networks train in float (half the memory traffic and twice the SIMD width
// of double in the critic's large products); the double instantiation keeps
// finite-difference checks of the same code meaningful.
template <typename Scalar>
using BasicParameterList = std::vector<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>;
using ParameterList = BasicParameterList<float>;

// Euclidean norm of all entries of all matrices taken together (summed in
// double whatever the scalar).
template <typename Scalar>
double global_norm(const BasicParameterList<Scalar>& blocks);

// Scales every block by max_norm / max(global_norm, max_norm), as
// tf.clip_by_global_norm does: gradients already within max_norm are left
// untouched, larger ones keep their direction and end with norm max_norm.
// Returns the global norm before clipping (worth logging during training).
template <typename Scalar>
double clip_by_global_norm(BasicParameterList<Scalar>& gradients, double max_norm);

}  // namespace agvsim::learning
