file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(source IN LISTS bench_sources)
  get_filename_component(name "${source}" NAME_WE)
  add_executable(${name} "${source}")
  target_link_libraries(${name} PRIVATE agvsim::reports agvsim::policies agvsim::io agvsim::core
                        agvsim::graph benchmark::benchmark agvsim::options)
  target_compile_definitions(${name} PRIVATE AGVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# bench/scaling.svg from bench/scaling.csv (bench/run_anchors.sh --scaling).
add_executable(scaling_chart scaling_chart.cpp)
target_link_libraries(scaling_chart PRIVATE agvsim::reports agvsim::options)
