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

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <stdexcept>

namespace agvsim::cli {
namespace {

inline constexpr std::size_t kMaxErrorBytes = std::size_t{1} << 20;

// The child's side: run the job, leave the error text in a file, exit. Never
// returns; _exit skips the parent's atexit handlers, stdio buffers and (under
// MPI) the MPI library's finalisation, which belongs to the parent.
[[noreturn]] void run_job_in_child(const SweepJob& job, const std::string& shard, const std::string& error_file,
                                   pid_t parent) {
  // Die with the sweep: an orphan would go on writing a shard nobody merges.
  // The parent may have died before prctl took effect, hence the check after.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) _exit(1);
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

OutputLock::OutputLock(const std::string& db) {
  const std::string lock_path = db + ".lock";
  fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("{}: cannot create the lock file: {}", lock_path, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    std::string holder = read_text_file(lock_path, 4096);
    ::close(fd_);
    if (error != EWOULDBLOCK) {
      throw std::runtime_error(fmt::format("{}: cannot lock it: {}", lock_path, std::strerror(error)));
    }
    if (!holder.empty() && holder.back() == '\n') holder.pop_back();
    throw std::runtime_error(fmt::format("{} is being written by another sweep or merge ({}); wait for it to end "
                                         "or choose another --db",
                                         db, holder.empty() ? "starting" : holder));
  }
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  const std::time_t now = std::time(nullptr);
  char since[32] = "";
  std::strftime(since, sizeof since, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  const std::string text = fmt::format("pid {} on {} since {}\n", ::getpid(), host, since);
  if (::ftruncate(fd_, 0) == 0) (void)!::pwrite(fd_, text.data(), text.size(), 0);
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

SweepScratch SweepScratch::fresh_beside(const std::string& db) {
  auto lock = std::make_shared<const OutputLock>(db);
  const std::filesystem::path out(db);
  const std::filesystem::path beside = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  const std::string prefix = out.filename().string() + ".sweep-";
  // Holding the lock, every other scratch folder of OUT is a stopped sweep's
  // (as is OUT.shards/, where agvsim before issue 18 kept them).
  std::error_code ignored;
  for (const auto& entry : std::filesystem::directory_iterator(beside, ignored)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && (name.rfind(prefix, 0) == 0 || name == out.filename().string() + ".shards")) {
      fmt::print(stderr, "note: {} holds the shards of a sweep into {} that did not finish; they are not merged "
                         "(agvsim merge {} {}/job-*.sqlite merges them, then remove the folder)\n",
                 entry.path().string(), db, db, entry.path().string());
    }
  }
  std::string name_template = (beside / fmt::format("{}{}-XXXXXX", prefix, ::getpid())).string();
  if (::mkdtemp(name_template.data()) == nullptr) {
    throw std::runtime_error(fmt::format("cannot create a scratch folder beside {}: {}", db, std::strerror(errno)));
  }
  SweepScratch scratch{std::filesystem::path(name_template)};
  scratch.lock_ = std::move(lock);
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
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("cannot start a worker process (fork failed)");
  if (pid == 0) run_job_in_child(job, shard, error_file, parent);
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
