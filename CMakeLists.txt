cmake_minimum_required(VERSION 3.25)
project(agvsim VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Discrete-event simulator of AGV fleets in warehouses")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AGVSIM_NATIVE "Optimise for the building machine (-march=native)" OFF)
# Tests, benchmarks and examples only when agvsim is the project being built,
# not when another project adds it (add_subdirectory, FetchContent).
option(AGVSIM_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(AGVSIM_BUILD_BENCH "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(AGVSIM_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(AGVSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AGVSIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(AgvsimDependencies)
include(AgvsimWarnings)

# Before any add_subdirectory, so that examples/ and data/ may register tests too.
if(AGVSIM_BUILD_TESTS)
  enable_testing()
endif()

# Dependency direction: cli -> runner, reports; runner -> policies, io;
# reports -> io; policies, io -> core -> graph.
add_subdirectory(graph)
add_subdirectory(core)
add_subdirectory(policies)
add_subdirectory(io)
add_subdirectory(runner)
add_subdirectory(reports)
add_subdirectory(cli)
add_subdirectory(data)

# find_package(agvsim) for other programs: the libraries as agvsim::graph,
# agvsim::core, agvsim::policies, agvsim::io, agvsim::runner, agvsim::reports.
include(CMakePackageConfigHelpers)
set(agvsim_cmake_dir "${CMAKE_INSTALL_LIBDIR}/cmake/agvsim")
install(EXPORT agvsimTargets NAMESPACE agvsim:: DESTINATION "${agvsim_cmake_dir}")
configure_package_config_file(cmake/agvsimConfig.cmake.in "${PROJECT_BINARY_DIR}/agvsimConfig.cmake"
                              INSTALL_DESTINATION "${agvsim_cmake_dir}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/agvsimConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/agvsimConfig.cmake" "${PROJECT_BINARY_DIR}/agvsimConfigVersion.cmake"
        DESTINATION "${agvsim_cmake_dir}")

if(AGVSIM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(AGVSIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(AGVSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(AGVSIM_FUZZ)
  add_subdirectory(fuzz)
endif()
