// The learners' kernels for x86-64-v3 (AVX2, FMA), compiled with
// -march=x86-64-v3 (policies/CMakeLists.txt) when AGVSIM_KERNELS_PER_ISA is
// set; otherwise empty. Body: learning_kernels_isa.hpp.
#if defined(AGVSIM_KERNELS_PER_ISA)
#define AGVSIM_KERNEL_NAMESPACE v3
#define AGVSIM_KERNEL_EIGEN agvsim_eigen_v3
#define AGVSIM_KERNEL_ISA ::agvsim::learning::kernels::Isa::x86_64_v3
#define AGVSIM_KERNEL_NAME "x86-64-v3"
#include "learning_kernels_isa.hpp"
#endif
