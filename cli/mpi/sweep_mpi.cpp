// `mpirun -np K agvsim sweep FILE --db OUT`: a manager/worker sweep over MPI
// ranks (docs/sweeps.md, "Under MPI").
//
// Rank 0 reads the sweep file and broadcasts its text, then hands out one job
// at a time to whichever rank asks: training jobs and short evaluations mix,
// so a static split would leave most ranks idle behind the longest job. Every
// rank, rank 0 included, runs its job in a forked process exactly as a local
// sweep does (sweep_process.hpp), so a crashing job fails alone and a job's
// results depend on its row only. A worker rank sends the finished shard's
// bytes back to rank 0, so no shared file system is needed and a rank that
// dies later loses nothing it completed; rank 0 merges the shards in the
// file's order, which makes OUT identical to a local sweep's.
//
// A rank that dies is noticed by silence: while a job runs its rank sends a
// heartbeat every second, and a rank silent for --rank-timeout seconds is
// taken for dead, its job recorded as failed. OpenMPI ends every rank when one
// dies unless mpirun is given --enable-recovery; without it the shards
// received so far stay in OUT.sqlite.shards/ for `agvsim merge`.
#include "../sweep_mpi.hpp"

#include "../command.hpp"
#include "mpi_protocol.hpp"

#include "agvsim/io/csv.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/text_file.hpp"

#include <cstdint>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim::cli {
namespace {

// Rank 0 reads the sweep file and every rank parses the same text, so the
// file need only be readable where rank 0 runs (the inputs it names must be
// readable on every host). An empty broadcast means rank 0 failed: its
// exception reaches the user with rank 0's exit code, the other ranks just
// stop with 0 (mpirun would otherwise end rank 0 before it says why).
std::optional<std::vector<SweepJob>> share_sweep_file(const mpi::MpiSession& mpi, const SweepArguments& args) {
  std::string text;
  std::vector<SweepJob> jobs;
  std::int64_t length = -1;
  std::exception_ptr failure;
  if (mpi.rank() == 0) {
    try {
      text = read_text_file(args.file, CsvLimits{}.max_bytes);  // read_sweep_file's limit
      jobs = parse_sweep(text, args.file);
      { const ResultStore check_out(args.db); }  // a bad OUT fails before any job
      length = static_cast<std::int64_t>(text.size());
    } catch (...) {
      failure = std::current_exception();
    }
  }
  mpi::check(MPI_Bcast(&length, 1, MPI_INT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (failure) std::rethrow_exception(failure);
  if (length < 0) return std::nullopt;
  text.resize(static_cast<std::size_t>(length));
  mpi::check(MPI_Bcast(text.data(), static_cast<int>(length), MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (mpi.rank() == 0) return jobs;
  return parse_sweep(text, args.file);
}

}  // namespace

int run_mpi_sweep(const SweepArguments& args) {
  mpi::MpiSession mpi;
  if (args.jobs != 0) {
    if (mpi.rank() != 0) return kExitOk;  // rank 0 reports it; a non-zero exit here would end rank 0 first
    throw std::invalid_argument(
        "--jobs is for local sweeps: under mpirun every rank runs one job at a time (choose the ranks with -np)");
  }
  const auto jobs = share_sweep_file(mpi, args);
  if (!jobs) return kExitOk;  // rank 0 failed and reports why (see above)
  if (mpi.rank() != 0) return mpi::run_worker_rank(args, *jobs, mpi);
  return mpi::run_manager_rank(args, *jobs, mpi);
}

}  // namespace agvsim::cli
