// The learners' kernels for x86-64-v4 (AVX-512 F, BW, CD, DQ, VL), compiled
// with -march=x86-64-v4 (policies/CMakeLists.txt) when
// AGVSIM_KERNELS_PER_ISA is set; otherwise empty. Body:
// learning_kernels_isa.hpp.
#if defined(AGVSIM_KERNELS_PER_ISA)
#define AGVSIM_KERNEL_NAMESPACE v4
#define AGVSIM_KERNEL_EIGEN agvsim_eigen_v4
#define AGVSIM_KERNEL_ISA ::agvsim::learning::kernels::Isa::x86_64_v4
#define AGVSIM_KERNEL_NAME "x86-64-v4"
#include "learning_kernels_isa.hpp"
#endif
