// Eigen matrices handed to the learners' kernels (learning/kernels.hpp) as
// views, and the product the networks use: through the chosen kernels for
// float, Eigen's own for double (the gradient checks' precision).
#pragma once

#include "agvsim/policies/learning/kernels.hpp"

#include <Eigen/Core>

#include <type_traits>

namespace agvsim::learning::kernels {

// Any column-major Eigen object with direct access and unit inner stride:
// a matrix, a block of columns, a column.
template <typename Derived>
ConstView view(const Eigen::DenseBase<Derived>& m) {
  static_assert(!Derived::IsRowMajor && Derived::InnerStrideAtCompileTime == 1);
  return {m.derived().data(), m.rows(), m.cols(), m.derived().outerStride()};
}
template <typename Derived>
View mutable_view(Eigen::DenseBase<Derived>& m) {
  static_assert(!Derived::IsRowMajor && Derived::InnerStrideAtCompileTime == 1);
  return {m.derived().data(), m.rows(), m.cols(), m.derived().outerStride()};
}

// out = op(a) op(b) (out resized to fit), or out += op(a) op(b) when
// accumulate. out must not alias a or b.
template <typename Scalar, typename A, typename B>
void product(const Table& k, Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& out, const A& a,
             bool transpose_a, const B& b, bool transpose_b, bool accumulate = false) {
  const Eigen::Index rows = transpose_a ? a.cols() : a.rows();
  const Eigen::Index cols = transpose_b ? b.rows() : b.cols();
  if (!accumulate) out.resize(rows, cols);
  if constexpr (std::is_same_v<Scalar, float>) {
    k.multiply(view(a), transpose_a, view(b), transpose_b, mutable_view(out), accumulate);
  } else {
    static_cast<void>(k);
    const auto assign = [&](const auto& x, const auto& y) {
      if (accumulate) {
        out.noalias() += x * y;
      } else {
        out.noalias() = x * y;
      }
    };
    if (transpose_a && transpose_b) {
      assign(a.transpose(), b.transpose());
    } else if (transpose_a) {
      assign(a.transpose(), b);
    } else if (transpose_b) {
      assign(a, b.transpose());
    } else {
      assign(a, b);
    }
  }
}

}  // namespace agvsim::learning::kernels
