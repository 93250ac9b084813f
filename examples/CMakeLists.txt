# Each examples/*.cpp is a small program using the public API; the test suite
# runs them. The folder also builds on its own against an installed agvsim
# (cmake -S examples -B out -DCMAKE_PREFIX_PATH=PREFIX -DAGVSIM_SOURCE_DIR=...):
# that is how the install_consumer test checks find_package(agvsim).
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(agvsim_examples LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(agvsim REQUIRED)
  set(AGVSIM_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/.." CACHE PATH "agvsim's source tree, for its data/ folder")
  set(example_data_dir "${AGVSIM_SOURCE_DIR}")
else()
  set(example_data_dir "${PROJECT_SOURCE_DIR}")
endif()

file(GLOB example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS example_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(example_${name} "${source}")
  target_link_libraries(example_${name} PRIVATE agvsim::policies agvsim::io agvsim::core
                        agvsim::graph fmt::fmt agvsim::warnings)
  target_compile_definitions(example_${name} PRIVATE AGVSIM_SOURCE_DIR="${example_data_dir}")
endforeach()

if(PROJECT_NAME STREQUAL "agvsim" AND AGVSIM_BUILD_TESTS AND TARGET example_route)
  add_test(NAME example_route COMMAND example_route)
  set_tests_properties(example_route PROPERTIES
    PASS_REGULAR_EXPRESSION "route Door -> A24: [0-9]+ nodes, [0-9.]+ m")
endif()
if(PROJECT_NAME STREQUAL "agvsim" AND AGVSIM_BUILD_TESTS AND TARGET example_custom_policy)
  add_test(NAME example_custom_policy COMMAND example_custom_policy)
  set_tests_properties(example_custom_policy PROPERTIES
    PASS_REGULAR_EXPRESSION "polite-shortest: 30 of 30 tasks")
endif()
