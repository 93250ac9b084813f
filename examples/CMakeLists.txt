# Each examples/*.cpp is a small program using the public API; the test suite runs them.
file(GLOB example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS example_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(example_${name} "${source}")
  target_link_libraries(example_${name} PRIVATE agvsim::policies agvsim::io agvsim::core
                        agvsim::graph fmt::fmt agvsim::warnings)
endforeach()
