// The learners' kernels for the build's own target: x86-64 (SSE2) in a
// default build, the machine's ISA with AGVSIM_NATIVE=ON, and the only
// variant off x86-64. Body and the reason for the renamed Eigen:
// learning_kernels_isa.hpp.
#define AGVSIM_KERNEL_NAMESPACE baseline
#define AGVSIM_KERNEL_EIGEN agvsim_eigen_baseline
#define AGVSIM_KERNEL_ISA ::agvsim::learning::kernels::Isa::x86_64
#if defined(AGVSIM_KERNELS_NATIVE)
#define AGVSIM_KERNEL_NAME "native"
#elif defined(__x86_64__)
#define AGVSIM_KERNEL_NAME "x86-64"
#else
#define AGVSIM_KERNEL_NAME "generic"
#endif
#include "learning_kernels_isa.hpp"
