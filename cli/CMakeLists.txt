# The MPI sweep backend lives in cli/mpi/ so that it is compiled only when
# MPI was found (cmake/AgvsimDependencies.cmake); MPI stays a detail of the
# program, never of the libraries.
file(GLOB cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
add_executable(agvsim ${cli_sources})
target_link_libraries(agvsim PRIVATE agvsim::runner agvsim::reports agvsim::policies agvsim::io agvsim::core
                      CLI11::CLI11 fmt::fmt agvsim::warnings agvsim::options)
target_compile_definitions(agvsim PRIVATE AGVSIM_VERSION="${PROJECT_VERSION}"
                           AGVSIM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
if(AGVSIM_WITH_MPI)
  file(GLOB mpi_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp")
  target_sources(agvsim PRIVATE ${mpi_sources})
  target_link_libraries(agvsim PRIVATE MPI::MPI_CXX)
  target_compile_definitions(agvsim PRIVATE AGVSIM_WITH_MPI=1)
endif()
install(TARGETS agvsim)
