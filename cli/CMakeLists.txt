file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(agvsim ${cli_sources})
target_link_libraries(agvsim PRIVATE agvsim::reports agvsim::policies agvsim::io agvsim::core
                      CLI11::CLI11 fmt::fmt agvsim::warnings agvsim::options)
target_compile_definitions(agvsim PRIVATE AGVSIM_VERSION="${PROJECT_VERSION}"
                           AGVSIM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
