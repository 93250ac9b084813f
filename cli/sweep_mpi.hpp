// `agvsim sweep` on MPI ranks (mpi/sweep_mpi.cpp, compiled only when CMake
// found MPI; docs/sweeps.md): rank 0 hands out the jobs one at a time as
// ranks become free, runs jobs itself too, receives every completed job's
// shard and merges them at the end exactly as a local sweep does.
#pragma once

#include "sweep_process.hpp"

namespace agvsim::cli {

// Collective: every rank of the MPI job calls it with the same arguments.
// Returns the process's exit code (rank 0's is the sweep's).
int run_mpi_sweep(const SweepArguments& args);

}  // namespace agvsim::cli
