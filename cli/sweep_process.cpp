#include "sweep_process.hpp"

#include "command.hpp"
#include "interrupt_flag.hpp"
#include "learner_training.hpp"
#include "sweep_job.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/store_merge.hpp"
#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace agvsim::cli {
namespace {

inline constexpr std::size_t kMaxErrorBytes = std::size_t{1} << 20;

// The child's side: run the job, leave the error text in a file, exit. Never
// returns; _exit skips the parent's atexit handlers, stdio buffers and (under
// MPI) the MPI library's finalisation, which belongs to the parent.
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

}  // namespace

double seconds_since(SweepClock::time_point start) {
  return std::chrono::duration<double>(SweepClock::now() - start).count();
}

SweepScratch SweepScratch::fresh_beside(const std::string& db) {
  SweepScratch scratch{std::filesystem::path(db).concat(".shards")};
  std::filesystem::remove_all(scratch.folder);
  std::filesystem::create_directories(scratch.folder);
  return scratch;
}

std::string SweepScratch::shard(std::size_t job) const {
  return (folder / fmt::format("job-{:06}.sqlite", job)).string();
}
std::string SweepScratch::error(std::size_t job) const {
  return (folder / fmt::format("job-{:06}.error", job)).string();
}

pid_t start_job_process(const SweepJob& job, const std::string& shard, const std::string& error_file) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start a worker process (fork failed)");
  if (pid == 0) run_job_in_child(job, shard, error_file);
  return pid;
}

std::string job_process_failure(int wait_status, const std::string& error_file) {
  if (WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0) return {};
  std::string error;
  if (std::filesystem::exists(error_file)) error = read_text_file(error_file, kMaxErrorBytes);
  if (!error.empty()) return error;
  if (WIFSIGNALED(wait_status)) return fmt::format("worker killed by signal {}", WTERMSIG(wait_status));
  return fmt::format("worker exited with code {}", WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1);
}

SweepProgress::SweepProgress(std::size_t total) : total_(total), terminal_(::isatty(2) == 1) {}

void SweepProgress::print(std::size_t done, std::size_t running, std::size_t failed) const {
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

int finish_sweep(const SweepArguments& args, const std::vector<SweepJob>& jobs,
                 const std::vector<SweepJobRecord>& records, const SweepScratch& scratch, bool interrupted) {
  const auto is = [&records](const char* status) {
    return static_cast<std::size_t>(std::count_if(records.begin(), records.end(),
                                                  [status](const SweepJobRecord& r) { return r.status == status; }));
  };
  const std::size_t completed = is("completed"), failed = is("failed");
  if (interrupted) fmt::print(stderr, "interrupted: merging the {} jobs that completed\n", completed);

  const auto merge_start = SweepClock::now();
  std::vector<std::string> shards;
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    if (records[j].status == "completed") shards.push_back(scratch.shard(j));
  }
  // The sweep's runs form one batch, so a report keeps an interrupted or
  // partly failed sweep apart from complete ones.
  std::int64_t batch = 0;
  {
    ResultStore out(args.db);
    BatchInfo info;
    info.kind = "sweep";
    info.name = args.file;
    info.planned_runs = jobs.size();
    batch = out.begin_batch(info);
  }
  const std::size_t runs = merge_stores(args.db, shards, batch).runs;
  write_sweep_jobs(args.db, records);
  ResultStore(args.db).finish_batch(batch, interrupted ? "interrupted" : failed == 0 ? "completed" : "failed");
  std::filesystem::remove_all(scratch.folder);
  fmt::print("{} jobs: {} completed, {} failed; {} runs merged into {} in {:.2f} s\n", jobs.size(), completed,
             failed, runs, args.db, seconds_since(merge_start));
  if (interrupted) return kExitInterrupted;
  return failed == 0 ? kExitOk : kExitInvalidInput;
}

bool launched_by_mpi() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
  return false;
}

}  // namespace agvsim::cli
