// `agvsim sweep FILE --db OUT` runs a sweep file's jobs on local worker
// processes (or, started by mpirun, on MPI ranks: mpi/sweep_mpi.cpp), each
// job in a fresh fork writing a shard store of its own, and merges the shards
// into OUT in the file's order; `agvsim merge OUT SHARD...` merges stores. A
// fresh process per job keeps a job's result a function of its row alone and
// lets a crashing job fail without taking the sweep down.
#include "command.hpp"
#include "interrupt_flag.hpp"
#include "sweep_mpi.hpp"
#include "sweep_process.hpp"

#include "agvsim/io/result_store.hpp"
#include "agvsim/io/store_merge.hpp"
#include "agvsim/io/sweep_file.hpp"

#include <fmt/format.h>

#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace agvsim::cli {
namespace {

struct MergeArguments {
  std::string out;
  std::vector<std::string> shards;
};

struct Slot {
  pid_t pid = 0;  // 0: free
  std::size_t job = 0;
  SweepClock::time_point started;
};

int run_local_sweep(const SweepArguments& args) {
  const std::vector<SweepJob> jobs = read_sweep_file(args.file);
  { const ResultStore check(args.db); }  // a bad OUT fails before any job; closed before fork
  const std::size_t workers =
      args.jobs != 0 ? args.jobs : std::max<std::size_t>(1, std::thread::hardware_concurrency());
  const SweepScratch scratch = SweepScratch::fresh_beside(args.db);

  std::vector<SweepJobRecord> records(jobs.size());
  std::vector<Slot> slots(workers);
  const SweepProgress progress(jobs.size());
  std::size_t next = 0, running = 0, done = 0, failed = 0;
  // Ctrl-C: running jobs die with their workers (they get SIGINT too), no
  // new one starts, and what completed is still merged.
  const InterruptFlag interrupt;
  while (true) {
    for (std::size_t w = 0; w < slots.size() && next < jobs.size() && !interrupt.raised(); ++w) {
      if (slots[w].pid != 0) continue;
      slots[w] = {start_job_process(jobs[next], scratch.shard(next), scratch.error(next)), next, SweepClock::now()};
      ++next;
      ++running;
    }
    if (running == 0) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) throw std::runtime_error("lost track of the worker processes (waitpid failed)");
    for (std::size_t w = 0; w < slots.size(); ++w) {
      if (slots[w].pid != pid) continue;
      const std::size_t j = slots[w].job;
      const std::string error = job_process_failure(status, scratch.error(j));
      const char* outcome = error.empty() ? "completed" : interrupt.raised() ? "interrupted" : "failed";
      records[j] = {jobs[j].id, outcome, error, static_cast<std::int64_t>(w + 1), seconds_since(slots[w].started)};
      if (!error.empty() && !interrupt.raised()) {
        ++failed;
        fmt::print(stderr, "{}:{}: job {} failed: {}\n", args.file, jobs[j].line, jobs[j].id, error);
      }
      slots[w].pid = 0;
      --running;
      ++done;
    }
    progress.print(done, running, failed);
  }
  for (std::size_t j = next; j < jobs.size(); ++j) records[j] = {jobs[j].id, "not run", "sweep interrupted", 0, 0.0};
  return finish_sweep(args, jobs, records, scratch, interrupt.raised());
}

int run_sweep(const SweepArguments& args) {
  if (launched_by_mpi()) {
#ifdef AGVSIM_WITH_MPI
    return run_mpi_sweep(args);
#else
    throw std::invalid_argument(
        "agvsim was started by mpirun but built without MPI, so every rank would run the whole sweep: "
        "install libopenmpi-dev and rebuild (cmake reports \"MPI sweeps on\"), or run agvsim sweep without mpirun");
#endif
  }
  return run_local_sweep(args);
}

int run_merge(const MergeArguments& args) {
  const OutputLock lock(args.out);  // not while a sweep or another merge writes OUT
  const auto start = SweepClock::now();
  const MergeCounts total = merge_stores(args.out, args.shards);
  for (const std::string& line : total.skipped) fmt::print(stderr, "{}\n", line);
  fmt::print("merged {} runs and {} training runs from {} stores into {} in {:.3f} s\n", total.runs,
             total.training_runs, args.shards.size(), args.out, seconds_since(start));
  return kExitOk;
}

}  // namespace

void add_sweep_commands(CLI::App& app, CommandActions& actions) {
  auto sweep = std::make_shared<SweepArguments>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run a sweep file's jobs on local worker processes (or MPI ranks under mpirun) into one store");
  cmd->add_option("file", sweep->file, "Sweep file (docs/sweeps.md)")->required();
  cmd->add_option("--db", sweep->db, "SQLite file the runs and sweep_jobs are merged into")->required();
  cmd->add_option("--jobs", sweep->jobs, "Local worker processes (default: hardware concurrency; not under mpirun)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rank-timeout", sweep->rank_timeout_s,
                  "Under mpirun: seconds a rank running a job may stay silent before it is taken for dead "
                  "and its job recorded as failed")
      ->default_val(sweep->rank_timeout_s)
      ->check(CLI::PositiveNumber);
  cmd->footer("Under MPI: mpirun --enable-recovery -np K agvsim sweep FILE --db OUT (docs/sweeps.md).\n"
              "Exit codes: 0 every job completed, 1 bad input or a job failed (see sweep_jobs), 2 usage, "
              "130 stopped by Ctrl-C (the jobs that completed are merged).");
  actions.push_back({cmd, [sweep] { return run_sweep(*sweep); }});

  auto merge = std::make_shared<MergeArguments>();
  CLI::App* m = app.add_subcommand("merge", "Merge result stores into one, run ids remapped");
  m->add_option("out", merge->out, "Store to merge into (created when missing)")->required();
  m->add_option("shards", merge->shards, "Stores to merge")->required();
  actions.push_back({m, [merge] { return run_merge(*merge); }});
}

}  // namespace agvsim::cli
