# The tests: each tests/*_test.cpp is a program of its own, linked against
# every library; each GoogleTest case becomes its own ctest entry.
include(GoogleTest)
file(GLOB test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
if(NOT AGVSIM_WITH_MPI)  # mpirun sweeps are built only with MPI
  list(FILTER test_sources EXCLUDE REGEX "_mpi_test\\.cpp$")
endif()
# The headers nearly every test parses (GoogleTest, the standard library,
# the layout and with it Boost.Graph) are compiled once into a precompiled
# header that every test program reuses: about a quarter off each test's
# compile (5 test files: 41.8 s without, 30.8 s with).
set(test_pch <gtest/gtest.h> <algorithm> <cmath> <filesystem> <fstream> <optional> <sstream> <string> <vector>
             <agvsim/graph/layout.hpp>)
function(agvsim_add_test_program name)
  add_executable(${name} ${ARGN})
  # GCC 12 misreads std::string's small-buffer copies as out of bounds or
  # overflowing (GCC bug 105329) in a few tests once their strings are inlined
  # from the precompiled header; the libraries keep both warnings.
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-array-bounds -Wno-stringop-overflow>)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE agvsim::runner agvsim::reports agvsim::policies agvsim::io agvsim::core
                        agvsim::graph GTest::gtest_main agvsim::warnings agvsim::options)
  target_compile_definitions(${name} PRIVATE
    AGVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AGVSIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    AGVSIM_CLI_PATH="$<TARGET_FILE:agvsim>"
    AGVSIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(${name} agvsim)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# One program per file: a change to one test relinks only it. (One program
# for the whole suite was tried for CI: 117 fewer links, but under the
# sanitizers each of the 1,163 test processes then started a 285 MB program,
# about 0.5 s more apiece, which cost more than the links saved.)
set(pch_owner "")
foreach(source IN LISTS test_sources)
  get_filename_component(name "${source}" NAME_WE)
  agvsim_add_test_program(${name} "${source}")
  if(pch_owner STREQUAL "")
    target_precompile_headers(${name} PRIVATE ${test_pch})
    set(pch_owner ${name})
  else()
    target_precompile_headers(${name} REUSE_FROM ${pch_owner})
  endif()
endforeach()

# The shipped conflict scenarios (data/scenarios, docs/engine.md "Conflict
# scenarios"): one ctest entry per scenario folder, running every policy its
# expect.csv names through `agvsim check-scenarios`.
file(GLOB scenario_expectations CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/data/scenarios/*/expect.csv")
foreach(expectation IN LISTS scenario_expectations)
  get_filename_component(scenario_dir "${expectation}" DIRECTORY)
  get_filename_component(scenario_name "${scenario_dir}" NAME)
  add_test(NAME check_scenario.${scenario_name}
           COMMAND agvsim check-scenarios "${PROJECT_SOURCE_DIR}/data/scenarios" --scenario ${scenario_name})
  set_tests_properties(check_scenario.${scenario_name} PROPERTIES LABELS scenarios TIMEOUT 600)
endforeach()

# The README's results tables are the main job's report (tests/scripts/readme_results.sh).
add_test(NAME readme_results
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/scripts/readme_results.sh" $<TARGET_FILE:agvsim>
                 "${PROJECT_SOURCE_DIR}/README.md")
# The longest test (about 5 min under the sanitizers, 15 on a busy machine): a high cost makes ctest
# start it first on a fresh build, so the others run beside it.
set_tests_properties(readme_results PROPERTIES LABELS readme TIMEOUT 1800 COST 10000)

# find_package(agvsim) from an installed tree builds the examples (tests/scripts/install_consumer.sh).
add_test(NAME install_consumer
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/scripts/install_consumer.sh" "${PROJECT_BINARY_DIR}"
                 "${PROJECT_SOURCE_DIR}")
set_tests_properties(install_consumer PROPERTIES LABELS install TIMEOUT 900)
