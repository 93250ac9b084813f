// The body of the learners' kernels, compiled once per instruction-set level:
// learning_kernels_x86_64.cpp, _x86_64_v3.cpp and _x86_64_v4.cpp each define
// AGVSIM_KERNEL_NAMESPACE and AGVSIM_KERNEL_ISA and include this file, and
// policies/CMakeLists.txt gives each its -march.
//
// Why Eigen is renamed here (the one-definition trap): every inline function
// and template Eigen instantiates in a translation unit is a weak symbol,
// and the linker keeps ONE copy of each name for the whole program. Were the
// AVX-512 unit to instantiate Eigen::internal::gebp_kernel<float, ...> under
// its usual name, the linker could hand that copy to the baseline code too
// (an illegal instruction on a CPU without AVX-512), or the baseline copy to
// this unit (the speed lost); and Eigen's aligned allocator differs with the
// vector width (plain malloc at 16 bytes, an offset header at 32 and 64), so
// a matrix allocated by one copy and freed by another would corrupt the
// heap. So the unit sees Eigen under a name of its own (a macro renames the
// namespace before Eigen is included: every instantiation is then
// agvsim_eigen_v4::..., found in this unit only), includes no agvsim header
// that includes Eigen (kernels.hpp has none), keeps its code in its own
// namespace, and passes matrices only as raw views, so no Eigen object
// crosses a unit. Checked with `nm -C` on the three objects: their weak
// symbols are all agvsim_eigen_<isa>::... (and the C++ runtime's
// DW.ref.__gxx_personality_v0), their one global the table() below.
#pragma once

#if !defined(AGVSIM_KERNEL_NAMESPACE) || !defined(AGVSIM_KERNEL_EIGEN) || !defined(AGVSIM_KERNEL_ISA) || \
    !defined(AGVSIM_KERNEL_NAME)
#error "define AGVSIM_KERNEL_NAMESPACE, _EIGEN, _ISA and _NAME before including this file"
#endif

#ifdef EIGEN_CORE_H
#error "Eigen was included before the kernel body: it would not be renamed"
#endif
#define Eigen AGVSIM_KERNEL_EIGEN
#include <Eigen/Core>

#include "agvsim/policies/learning/kernels.hpp"

#include <cmath>

namespace agvsim::learning::kernels::AGVSIM_KERNEL_NAMESPACE {
namespace {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;
using ConstMap = Eigen::Map<const Matrix, Eigen::Unaligned, Eigen::OuterStride<>>;
using Map = Eigen::Map<Matrix, Eigen::Unaligned, Eigen::OuterStride<>>;

ConstMap map(ConstView v) { return ConstMap(v.data, v.rows, v.cols, Eigen::OuterStride<>(v.stride)); }
Map map(View v) { return Map(v.data, v.rows, v.cols, Eigen::OuterStride<>(v.stride)); }

template <typename A, typename B>
void assign_product(Map& c, const A& a, const B& b, bool accumulate) {
  if (accumulate) {
    c.noalias() += a * b;
  } else {
    c.noalias() = a * b;
  }
}

void multiply(ConstView a_view, bool transpose_a, ConstView b_view, bool transpose_b, View c_view,
              bool accumulate) {
  const ConstMap a = map(a_view), b = map(b_view);
  Map c = map(c_view);
  if (transpose_a && transpose_b) {
    assign_product(c, a.transpose(), b.transpose(), accumulate);
  } else if (transpose_a) {
    assign_product(c, a.transpose(), b, accumulate);
  } else if (transpose_b) {
    assign_product(c, a, b.transpose(), accumulate);
  } else {
    assign_product(c, a, b, accumulate);
  }
}

void add_one_hot_product(ConstView w_view, const std::int32_t* one_hot, Index blocks, Index width,
                         View out_view) {
  const ConstMap w = map(w_view);
  Map out = map(out_view);
  for (Index c = 0; c < out.cols(); ++c) {
    const std::int32_t* column = one_hot + c * blocks;
    for (Index g = 0; g < blocks; ++g) {
      if (column[g] >= 0) out.col(c) += w.col(g * width + column[g]);
    }
  }
}

void one_hot_outer_product(ConstView delta_view, const std::int32_t* one_hot, Index blocks, Index width,
                           View dw_view, bool accumulate) {
  const ConstMap delta = map(delta_view);
  Map dw = map(dw_view);
  if (!accumulate) dw.setZero();
  for (Index c = 0; c < delta.cols(); ++c) {
    const std::int32_t* column = one_hot + c * blocks;
    for (Index g = 0; g < blocks; ++g) {
      if (column[g] >= 0) dw.col(g * width + column[g]) += delta.col(c);
    }
  }
}

void adam_step(float* theta, float* m, float* v, const float* g, Index n, const AdamStep& s) {
  using Array = Eigen::Array<float, Eigen::Dynamic, 1>;
  Eigen::Map<Array> t(theta, n), first(m, n), second(v, n);
  const Eigen::Map<const Array> grad(g, n);
  first = s.beta1 * first + (1.0f - s.beta1) * grad;
  second = s.beta2 * second + (1.0f - s.beta2) * grad.square();
  t -= s.learning_rate * (first / s.bias_correction1) / ((second / s.bias_correction2).sqrt() + s.epsilon);
}

}  // namespace

// The one name each unit exports (learning_kernels.cpp collects them).
const Table& table() {
  static constexpr Table kTable{AGVSIM_KERNEL_ISA,    AGVSIM_KERNEL_NAME,    &multiply,
                                &add_one_hot_product, &one_hot_outer_product, &adam_step};
  return kTable;
}

}  // namespace agvsim::learning::kernels::AGVSIM_KERNEL_NAMESPACE

#undef Eigen
