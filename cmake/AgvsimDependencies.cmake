# Every dependency comes from a Debian package; a missing one stops the
# configure step with the package that provides it.
function(agvsim_require found_var what package)
  if(NOT ${found_var})
    message(FATAL_ERROR
      "agvsim needs ${what}. Install it with: apt-get install ${package} "
      "(or run: bash .ci/install-deps)")
  endif()
endfunction()

find_package(Boost 1.74 QUIET COMPONENTS graph)
agvsim_require(Boost_FOUND "Boost.Graph" libboost-graph-dev)

find_package(Eigen3 3.4 QUIET NO_MODULE)
agvsim_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)

find_package(SQLite3 QUIET)
agvsim_require(SQLite3_FOUND "SQLite 3" libsqlite3-dev)

find_package(fmt 9 QUIET)
agvsim_require(fmt_FOUND "fmt" libfmt-dev)

find_package(CLI11 2 QUIET)
agvsim_require(CLI11_FOUND "CLI11" libcli11-dev)

# VDA LIF layouts are JSON (io/src/lif_*.cpp).
find_package(nlohmann_json 3 QUIET)
agvsim_require(nlohmann_json_FOUND "nlohmann-json 3" nlohmann-json3-dev)

# openTCS plant models are XML (io/src/opentcs_*.cpp); pugixml keeps each
# element's byte offset, so errors can name the model's line.
find_package(pugixml QUIET)
agvsim_require(pugixml_FOUND "pugixml" libpugixml-dev)

if(AGVSIM_BUILD_TESTS)
  find_package(GTest QUIET)
  agvsim_require(GTest_FOUND "GoogleTest" libgtest-dev)
endif()
if(AGVSIM_BUILD_BENCH)
  find_package(benchmark QUIET)
  agvsim_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev)
endif()

# MPI is optional: it only adds `mpirun -np K agvsim sweep` (docs/sweeps.md).
# AUTO builds it when OpenMPI (libopenmpi-dev) is found, ON requires it.
set(AGVSIM_MPI "AUTO" CACHE STRING "MPI sweeps: AUTO (when MPI is found), ON (required) or OFF")
set_property(CACHE AGVSIM_MPI PROPERTY STRINGS AUTO ON OFF)
set(AGVSIM_WITH_MPI OFF)
if(NOT AGVSIM_MPI STREQUAL "OFF")
  # The C API called from C++ (the project enables no C compiler); the
  # deprecated MPI C++ bindings are left out.
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(AGVSIM_WITH_MPI ON)
    message(STATUS "agvsim: MPI sweeps on (MPI ${MPI_CXX_VERSION}; mpirun: ${MPIEXEC_EXECUTABLE})")
  elseif(AGVSIM_MPI STREQUAL "ON")
    agvsim_require(MPI_CXX_FOUND "MPI (AGVSIM_MPI=ON)" "libopenmpi-dev openmpi-bin")
  else()
    message(STATUS "agvsim: MPI not found, `agvsim sweep` runs on local processes only "
                   "(apt-get install libopenmpi-dev openmpi-bin for mpirun sweeps)")
  endif()
endif()
