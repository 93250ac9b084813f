# Each examples/*.cpp is a small program using the public API; the test suite runs them.
file(GLOB example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS example_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(example_${name} "${source}")
  target_link_libraries(example_${name} PRIVATE agvsim::policies agvsim::io agvsim::core
                        agvsim::graph fmt::fmt agvsim::warnings)
  target_compile_definitions(example_${name} PRIVATE AGVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

if(AGVSIM_BUILD_TESTS AND TARGET example_route)
  add_test(NAME example_route COMMAND example_route)
  set_tests_properties(example_route PROPERTIES
    PASS_REGULAR_EXPRESSION "route Door -> A24: [0-9]+ nodes, [0-9.]+ m")
endif()
if(AGVSIM_BUILD_TESTS AND TARGET example_custom_policy)
  add_test(NAME example_custom_policy COMMAND example_custom_policy)
  set_tests_properties(example_custom_policy PROPERTIES
    PASS_REGULAR_EXPRESSION "polite-shortest: 30 of 30 tasks")
endif()
