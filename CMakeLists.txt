cmake_minimum_required(VERSION 3.25)
project(agvsim VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Discrete-event simulator of AGV fleets in warehouses")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AGVSIM_NATIVE "Optimise for the building machine (-march=native)" OFF)
option(AGVSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(AGVSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(AGVSIM_BUILD_EXAMPLES "Build the example programs" ON)
option(AGVSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AGVSIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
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
