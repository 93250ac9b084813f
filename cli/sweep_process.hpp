// What the two sweep backends share (docs/sweeps.md): a job run in a forked
// process that writes a shard store of its own, the outcome of that process,
// the progress line, and the end of a sweep (shards merged in the file's
// order, sweep_jobs written). The local backend is sweep_command.cpp, the
// MPI one mpi/sweep_mpi.cpp.
#pragma once

#include "agvsim/io/store_merge.hpp"
#include "agvsim/io/sweep_file.hpp"

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace agvsim::cli {

struct SweepArguments {
  std::string file;
  std::string db;
  std::size_t jobs = 0;          // local workers; 0: hardware concurrency
  double rank_timeout_s = 60.0;  // MPI: a rank silent this long while running a job is taken for dead
};

using SweepClock = std::chrono::steady_clock;
double seconds_since(SweepClock::time_point start);

// An exclusive lock on OUT for one sweep or merge: flock on OUT.lock (a
// file of its own, since SQLite's POSIX locks on OUT are released by any
// close in the process). Held until destroyed; the kernel drops it when the
// holder dies, so a killed sweep never leaves OUT locked.
class OutputLock {
 public:
  // Throws std::runtime_error naming the holder (pid, host, start time) when
  // another sweep or merge holds it.
  explicit OutputLock(const std::string& db);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  int fd_ = -1;
};

// Where a sweep keeps a job's shard and error text until the merge.
class SweepScratch {
 public:
  explicit SweepScratch(std::filesystem::path scratch_folder) : folder(std::move(scratch_folder)) {}
  // Locks OUT for the whole sweep (the second sweep into one OUT is refused
  // at its start) and creates a folder of this sweep's own beside it,
  // OUT.sweep-<pid>-<random>/: folders a killed sweep left are never reused
  // nor merged, only named on stderr for `agvsim merge`.
  static SweepScratch fresh_beside(const std::string& db);

  std::filesystem::path folder;
  // Zero-padded so that `agvsim merge OUT FOLDER/job-*.sqlite` takes the
  // shards in the file's order after an aborted sweep.
  std::string shard(std::size_t job) const;
  std::string error(std::size_t job) const;

 private:
  std::shared_ptr<const OutputLock> lock_;  // shared: copies of the scratch keep it
};

// Forks a process that runs `job` into a fresh store at `shard` and, if it
// fails, leaves the error text in `error_file`. Returns the child's pid. The
// child dies with this process (PR_SET_PDEATHSIG): a sweep killed with
// SIGKILL leaves no worker writing shards.
pid_t start_job_process(const SweepJob& job, const std::string& shard, const std::string& error_file);

// Empty when the job's process exited with 0; else why it failed.
std::string job_process_failure(int wait_status, const std::string& error_file);

class SweepProgress {
 public:
  explicit SweepProgress(std::size_t total);
  void print(std::size_t done, std::size_t running, std::size_t failed) const;

 private:
  std::size_t total_;
  bool terminal_;
  SweepClock::time_point start_ = SweepClock::now();
};

// The end of every sweep: the completed shards merged into args.db in the
// file's order (so run ids never depend on who finished first), sweep_jobs
// written, the scratch folder removed, the summary printed. Returns the exit
// code: ok when every job completed.
int finish_sweep(const SweepArguments& args, const std::vector<SweepJob>& jobs,
                 const std::vector<SweepJobRecord>& records, const SweepScratch& scratch, bool interrupted);

// True when this process was started by mpirun/mpiexec (OpenMPI, MPICH or a
// PMIx launcher such as srun), read from the launcher's environment.
bool launched_by_mpi();

}  // namespace agvsim::cli
