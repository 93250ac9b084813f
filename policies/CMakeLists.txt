agvsim_library(policies DEPS agvsim::core Eigen3::Eigen fmt::fmt)

# The learners' kernels once per x86-64 level, chosen at run time from the
# CPU (learning/kernels.hpp): a portable build then runs the MADDPG update
# with the machine's vector width, which Eigen fixes at compile time. Only
# with GCC or Clang on x86-64 (__builtin_cpu_supports), and not with
# AGVSIM_NATIVE=ON, whose one variant already targets the machine.
# -ffp-contract=fast lets the v3/v4 units fuse multiply-adds (a strict
# -std=c++20 turns contraction off); hidden visibility keeps a shared build
# from exporting their Eigen copies.
set(agvsim_kernel_sources
  "${CMAKE_CURRENT_SOURCE_DIR}/src/learning_kernels_x86_64.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/src/learning_kernels_x86_64_v3.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/src/learning_kernels_x86_64_v4.cpp")
if(AGVSIM_NATIVE)
  set_source_files_properties(${agvsim_kernel_sources} PROPERTIES COMPILE_DEFINITIONS AGVSIM_KERNELS_NATIVE)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_definitions(agvsim_policies PRIVATE AGVSIM_KERNELS_PER_ISA)
  set_source_files_properties(${agvsim_kernel_sources} PROPERTIES
    COMPILE_OPTIONS "-fvisibility=hidden;-fvisibility-inlines-hidden")
  set_property(SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/src/learning_kernels_x86_64_v3.cpp" APPEND PROPERTY
    COMPILE_OPTIONS -march=x86-64-v3 -ffp-contract=fast)
  set_property(SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/src/learning_kernels_x86_64_v4.cpp" APPEND PROPERTY
    COMPILE_OPTIONS -march=x86-64-v4 -ffp-contract=fast)
endif()
