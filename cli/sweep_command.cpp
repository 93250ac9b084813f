// `agvsim sweep FILE --db OUT` runs a sweep file's jobs on local worker
// processes, each job in a fresh fork writing a shard store of its own, and
// merges the shards into OUT in the file's order; `agvsim merge OUT SHARD...`
// merges stores. A fresh process per job keeps a job's result a function of
// its row alone and lets a crashing job fail without taking the sweep down.
#include "command.hpp"
#include "interrupt_flag.hpp"
#include "learner_training.hpp"
#include "sweep_job.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/store_merge.hpp"
#include "agvsim/io/sweep_file.hpp"
#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace agvsim::cli {
namespace {

struct SweepArguments {
  std::string file;
  std::string db;
  std::size_t jobs = 0;  // 0: hardware concurrency
};

struct MergeArguments {
  std::string out;
  std::vector<std::string> shards;
};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct Slot {
  pid_t pid = 0;  // 0: free
  std::size_t job = 0;
  Clock::time_point started;
};

struct SweepPaths {
  std::filesystem::path scratch;  // next to OUT, removed at the end
  std::string shard(std::size_t job) const { return (scratch / fmt::format("job-{}.sqlite", job)).string(); }
  std::string error(std::size_t job) const { return (scratch / fmt::format("job-{}.error", job)).string(); }
};

// The child's side: run the job, leave the error text in a file, exit. Never
// returns; _exit skips the parent's atexit handlers and stdio buffers.
[[noreturn]] void run_job_in_child(const SweepJob& job, const std::string& shard, const std::string& error_file) {
  ::signal(SIGINT, SIG_DFL);  // the parent's handler only tells the parent to stop
  int code = 0;
  std::string error;
  try {
    ResultStore store(shard);
    run_sweep_job(job, store);
  } catch (const InputError& e) {
    for (const auto& d : e.diagnostics()) error += (error.empty() ? "" : "; ") + format_diagnostic(d);
    if (error.empty()) error = e.what();
    code = 1;
  } catch (const std::exception& e) {
    error = e.what();
    code = 1;
  }
  if (code != 0) std::ofstream(error_file) << error;
  std::fflush(stdout);
  std::fflush(stderr);
  _exit(code);
}

std::string child_failure(int status, const std::string& error_file) {
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  std::string error;
  if (std::filesystem::exists(error_file)) error = read_text_file(error_file, std::size_t{1} << 20);
  if (!error.empty()) return error;
  if (WIFSIGNALED(status)) return fmt::format("worker killed by signal {}", WTERMSIG(status));
  return fmt::format("worker exited with code {}", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

class SweepProgress {
 public:
  explicit SweepProgress(std::size_t total) : total_(total), terminal_(::isatty(2) == 1) {}
  void print(std::size_t done, std::size_t running, std::size_t failed) const {
    const double elapsed_s = seconds_since(start_);
    const std::string eta =
        done == 0 ? "?" : format_duration(elapsed_s / static_cast<double>(done) * static_cast<double>(total_ - done));
    const std::string line = fmt::format("sweep: {}/{} done, {} running, {} failed | elapsed {} | ETA {}", done,
                                         total_, running, failed, format_duration(elapsed_s), eta);
    if (terminal_) {
      fmt::print(stderr, "\r\033[K{}", line);
    } else {
      fmt::print(stderr, "{}\n", line);
    }
    if (terminal_ && done == total_) fmt::print(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::size_t total_;
  bool terminal_;
  Clock::time_point start_ = Clock::now();
};

int run_sweep(const SweepArguments& args) {
  const std::vector<SweepJob> jobs = read_sweep_file(args.file);
  { const ResultStore check(args.db); }  // a bad OUT fails before any job; closed before fork
  const std::size_t workers =
      args.jobs != 0 ? args.jobs : std::max<std::size_t>(1, std::thread::hardware_concurrency());
  SweepPaths paths{std::filesystem::path(args.db).concat(".shards")};
  std::filesystem::remove_all(paths.scratch);
  std::filesystem::create_directories(paths.scratch);

  std::vector<SweepJobRecord> records(jobs.size());
  std::vector<Slot> slots(workers);
  SweepProgress progress(jobs.size());
  std::size_t next = 0, running = 0, done = 0, failed = 0;
  // Ctrl-C: running jobs die with their workers (they get SIGINT too), no
  // new one starts, and what completed is still merged.
  const InterruptFlag interrupt;
  while (true) {
    for (std::size_t w = 0; w < slots.size() && next < jobs.size() && !interrupt.raised(); ++w) {
      if (slots[w].pid != 0) continue;
      std::fflush(stdout);
      std::fflush(stderr);
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("cannot start a worker process (fork failed)");
      if (pid == 0) run_job_in_child(jobs[next], paths.shard(next), paths.error(next));
      slots[w] = {pid, next, Clock::now()};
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
      const std::string error = child_failure(status, paths.error(j));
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
  const auto completed = static_cast<std::size_t>(
      std::count_if(records.begin(), records.end(), [](const SweepJobRecord& r) { return r.status == "completed"; }));
  if (interrupt.raised()) fmt::print(stderr, "interrupted: merging the {} jobs that completed\n", completed);

  // In the file's order, so run ids do not depend on which worker finished first.
  const auto merge_start = Clock::now();
  std::vector<std::string> shards;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (records[j].status == "completed") shards.push_back(paths.shard(j));
  }
  const std::size_t runs = merge_stores(args.db, shards).runs;
  write_sweep_jobs(args.db, records);
  std::filesystem::remove_all(paths.scratch);
  fmt::print("{} jobs: {} completed, {} failed; {} runs merged into {} in {:.2f} s\n", jobs.size(), completed,
             failed, runs, args.db, seconds_since(merge_start));
  if (interrupt.raised()) return kExitInterrupted;
  return failed == 0 ? kExitOk : kExitInvalidInput;
}

int run_merge(const MergeArguments& args) {
  const auto start = Clock::now();
  const MergeCounts total = merge_stores(args.out, args.shards);
  fmt::print("merged {} runs and {} training runs from {} stores into {} in {:.3f} s\n", total.runs,
             total.training_runs, args.shards.size(), args.out, seconds_since(start));
  return kExitOk;
}

}  // namespace

void add_sweep_commands(CLI::App& app, CommandActions& actions) {
  auto sweep = std::make_shared<SweepArguments>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run a sweep file's jobs on local worker processes into one store");
  cmd->add_option("file", sweep->file, "Sweep file (docs/sweeps.md)")->required();
  cmd->add_option("--db", sweep->db, "SQLite file the runs and sweep_jobs are merged into")->required();
  cmd->add_option("--jobs", sweep->jobs, "Worker processes (default: hardware concurrency)")
      ->check(CLI::PositiveNumber);
  cmd->footer("Exit codes: 0 every job completed, 1 bad input or a job failed (see sweep_jobs), 2 usage, "
              "130 stopped by Ctrl-C (the jobs that completed are merged).");
  actions.push_back({cmd, [sweep] { return run_sweep(*sweep); }});

  auto merge = std::make_shared<MergeArguments>();
  CLI::App* m = app.add_subcommand("merge", "Merge result stores into one, run ids remapped");
  m->add_option("out", merge->out, "Store to merge into (created when missing)")->required();
  m->add_option("shards", merge->shards, "Stores to merge")->required();
  actions.push_back({m, [merge] { return run_merge(*merge); }});
}

}  // namespace agvsim::cli
