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
// received so far stay in OUT.shards/ for `agvsim merge`.
#include "../sweep_mpi.hpp"

#include "../command.hpp"

#include "agvsim/io/result_store.hpp"
#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace agvsim::cli {
namespace {

// Message tags of the protocol. Every kReady and kResult a worker sends is
// answered by exactly one kJob or kStop.
enum Tag : int {
  kReady = 1,      // worker -> 0: give me a job (its host name, for messages)
  kHeartbeat = 2,  // worker -> 0: still running my job (empty)
  kResult = 3,     // worker -> 0: ResultHeader then the error text
  kShardChunk = 4, // worker -> 0: the shard's bytes, after a kResult
  kJob = 5,        // 0 -> worker: the job's index (int64)
  kStop = 6,       // 0 -> worker: no more jobs (empty)
};

inline constexpr double kHeartbeatPeriodS = 1.0;
// How often an idle loop looks for messages and finished processes: short
// next to any job, long enough to cost no CPU.
inline constexpr auto kPollPeriod = std::chrono::milliseconds(5);
// MPI counts are int; a shard travels in pieces well below that.
inline constexpr std::size_t kChunkBytes = std::size_t{64} << 20;
inline constexpr std::size_t kMaxSweepFileBytes = std::size_t{64} << 20;

struct ResultHeader {
  std::int64_t job = 0;
  std::int64_t completed = 0;  // 1: the shard follows
  double wall_s = 0.0;
  std::int64_t shard_bytes = 0;
};

void check(int code, const char* what) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(fmt::format("MPI {} failed: {}", what, std::string(text, static_cast<std::size_t>(length))));
}

// MPI_Init/MPI_Finalize around the sweep; errors are returned, not fatal, so
// that they reach the user as messages.
class MpiSession {
 public:
  MpiSession() {
    check(MPI_Init(nullptr, nullptr), "MPI_Init");
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0;
  int size_ = 1;
};

void send_bytes(const void* data, std::size_t bytes, int to, Tag tag) {
  check(MPI_Send(data, static_cast<int>(bytes), MPI_BYTE, to, tag, MPI_COMM_WORLD), "MPI_Send");
}

// The next message from `from` with `tag`, or nothing after `timeout_s` of
// waiting (the sender died).
std::optional<std::string> receive_bytes(int from, Tag tag, double timeout_s) {
  const auto start = SweepClock::now();
  while (true) {
    int found = 0;
    MPI_Message message;
    MPI_Status status;
    check(MPI_Improbe(from, tag, MPI_COMM_WORLD, &found, &message, &status), "MPI_Improbe");
    if (found != 0) {
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      std::string bytes(static_cast<std::size_t>(count), '\0');
      check(MPI_Mrecv(bytes.data(), count, MPI_BYTE, &message, &status), "MPI_Mrecv");
      return bytes;
    }
    if (seconds_since(start) > timeout_s) return std::nullopt;
    std::this_thread::sleep_for(kPollPeriod);
  }
}

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

// Rank 0 reads the sweep file and every rank parses the same text, so the
// file need only be readable where rank 0 runs (the inputs it names must be
// readable on every host). An empty broadcast means rank 0 failed: its
// exception reaches the user with rank 0's exit code, the other ranks just
// stop with 0 (mpirun would otherwise end rank 0 before it says why).
std::optional<std::vector<SweepJob>> share_sweep_file(const MpiSession& mpi, const SweepArguments& args) {
  std::string text;
  std::int64_t length = -1;
  std::exception_ptr failure;
  if (mpi.rank() == 0) {
    try {
      text = read_text_file(args.file, kMaxSweepFileBytes);
      (void)parse_sweep(text, args.file);
      { const ResultStore check_out(args.db); }  // a bad OUT fails before any job
      length = static_cast<std::int64_t>(text.size());
    } catch (...) {
      failure = std::current_exception();
    }
  }
  check(MPI_Bcast(&length, 1, MPI_INT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (failure) std::rethrow_exception(failure);
  if (length < 0) return std::nullopt;
  text.resize(static_cast<std::size_t>(length));
  check(MPI_Bcast(text.data(), static_cast<int>(length), MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return parse_sweep(text, args.file);
}

// ---- worker ranks -------------------------------------------------------

std::string read_binary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read the shard {}", path));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Waits for rank 0's answer, giving up when rank 0 is silent too long.
std::optional<std::int64_t> next_job_from_manager(double timeout_s) {
  const auto start = SweepClock::now();
  while (true) {
    int found = 0;
    MPI_Message message;
    MPI_Status status;
    check(MPI_Improbe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &found, &message, &status), "MPI_Improbe");
    if (found != 0) {
      std::int64_t job = -1;
      check(MPI_Mrecv(&job, status.MPI_TAG == kJob ? 1 : 0, MPI_INT64_T, &message, &status), "MPI_Mrecv");
      if (status.MPI_TAG == kStop) return std::nullopt;
      return job;
    }
    if (seconds_since(start) > timeout_s) throw std::runtime_error("rank 0 stopped answering");
    std::this_thread::sleep_for(kPollPeriod);
  }
}

int run_worker(const SweepArguments& args, const std::vector<SweepJob>& jobs, int rank) {
  // Node-local scratch: the shard travels to rank 0 as bytes.
  const SweepScratch scratch{std::filesystem::temp_directory_path() /
                             fmt::format("agvsim-sweep-{}-rank{}", ::getpid(), rank)};
  std::filesystem::create_directories(scratch.folder);
  const std::string host = host_name();
  send_bytes(host.data(), host.size(), 0, kReady);
  while (const auto next = next_job_from_manager(args.rank_timeout_s)) {
    const auto j = static_cast<std::size_t>(*next);
    const auto started = SweepClock::now();
    const pid_t pid = start_job_process(jobs.at(j), scratch.shard(j), scratch.error(j));
    int status = 0;
    auto last_beat = SweepClock::now();
    while (true) {
      const pid_t done = ::waitpid(pid, &status, WNOHANG);
      if (done == pid) break;
      if (done < 0 && errno != EINTR) throw std::runtime_error("lost track of the job process (waitpid failed)");
      if (seconds_since(last_beat) >= kHeartbeatPeriodS) {
        send_bytes(nullptr, 0, 0, kHeartbeat);
        last_beat = SweepClock::now();
      }
      std::this_thread::sleep_for(kPollPeriod);
    }
    std::string error = job_process_failure(status, scratch.error(j));
    std::string shard;
    if (error.empty()) {
      try {
        shard = read_binary(scratch.shard(j));
      } catch (const std::exception& e) {
        error = e.what();
      }
    }
    const ResultHeader header{*next, error.empty() ? 1 : 0, seconds_since(started),
                              static_cast<std::int64_t>(shard.size())};
    std::string message(sizeof header, '\0');
    std::memcpy(message.data(), &header, sizeof header);
    message += error;
    send_bytes(message.data(), message.size(), 0, kResult);
    for (std::size_t at = 0; at < shard.size(); at += kChunkBytes) {
      send_bytes(shard.data() + at, std::min(kChunkBytes, shard.size() - at), 0, kShardChunk);
    }
    std::filesystem::remove(scratch.shard(j));
    std::filesystem::remove(scratch.error(j));
  }
  std::filesystem::remove_all(scratch.folder);
  return kExitOk;
}

// ---- rank 0 -------------------------------------------------------------

struct RankState {
  std::string host = "?";
  std::optional<std::size_t> job;  // running
  SweepClock::time_point last_heard = SweepClock::now();
  bool stopped = false;  // told there is no more work
  bool dead = false;     // silent too long while running a job
};

class Manager {
 public:
  Manager(const SweepArguments& args, const std::vector<SweepJob>& jobs, int ranks)
      : args_(args), jobs_(jobs), ranks_(static_cast<std::size_t>(ranks)), records_(jobs.size()),
        progress_(jobs.size()) {}

  int run() {
    std::filesystem::remove_all(scratch_.folder);
    std::filesystem::create_directories(scratch_.folder);
    std::optional<SweepClock::time_point> work_ended;
    while (true) {
      bool busy = run_own_job();
      busy = receive_messages() || busy;
      notice_dead_ranks();
      if (next_ == jobs_.size() && running_ == 0) {
        if (!work_ended) work_ended = SweepClock::now();
        // A rank that never asked for work (died at start) is waited for
        // one timeout, then given up.
        if (all_ranks_released() || seconds_since(*work_ended) > args_.rank_timeout_s) break;
      }
      if (!busy) std::this_thread::sleep_for(kPollPeriod);
    }
    return finish_sweep(args_, jobs_, records_, scratch_, false);
  }

 private:
  // Rank 0 runs jobs too: with -np 2 on two cores both cores work.
  bool run_own_job() {
    if (own_pid_ == 0) {
      if (next_ == jobs_.size()) return false;
      own_job_ = next_++;
      own_started_ = SweepClock::now();
      own_pid_ = start_job_process(jobs_[own_job_], scratch_.shard(own_job_), scratch_.error(own_job_));
      ++running_;
      return true;
    }
    int status = 0;
    const pid_t done = ::waitpid(own_pid_, &status, WNOHANG);
    if (done == 0 || (done < 0 && errno == EINTR)) return false;
    if (done < 0) throw std::runtime_error("lost track of the job process (waitpid failed)");
    own_pid_ = 0;
    record(own_job_, job_process_failure(status, scratch_.error(own_job_)), 0, seconds_since(own_started_));
    return true;
  }

  bool receive_messages() {
    bool any = false;
    while (true) {
      int found = 0;
      MPI_Message message;
      MPI_Status status;
      check(MPI_Improbe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &found, &message, &status), "MPI_Improbe");
      if (found == 0) return any;
      any = true;
      const int from = status.MPI_SOURCE;
      RankState& rank = ranks_[static_cast<std::size_t>(from)];
      rank.last_heard = SweepClock::now();
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      std::string bytes(static_cast<std::size_t>(count), '\0');
      check(MPI_Mrecv(bytes.data(), count, MPI_BYTE, &message, &status), "MPI_Mrecv");
      if (status.MPI_TAG == kReady) {
        rank.host = bytes;
        hand_out(from);
      } else if (status.MPI_TAG == kResult) {
        take_result(from, bytes);
        hand_out(from);
      }  // kHeartbeat: last_heard is all it says
    }
  }

  void take_result(int from, const std::string& bytes) {
    ResultHeader header;
    if (bytes.size() < sizeof header) throw std::runtime_error(fmt::format("rank {} sent a short result", from));
    std::memcpy(&header, bytes.data(), sizeof header);
    std::string error = bytes.substr(sizeof header);
    const auto j = static_cast<std::size_t>(header.job);
    RankState& rank = ranks_[static_cast<std::size_t>(from)];
    std::ofstream shard;
    if (header.completed != 0) shard.open(scratch_.shard(j), std::ios::binary | std::ios::trunc);
    for (std::int64_t got = 0; got < header.shard_bytes;) {
      const auto chunk = receive_bytes(from, kShardChunk, args_.rank_timeout_s);
      if (!chunk) {
        give_up(static_cast<std::size_t>(from), "stopped while sending its results");
        return;
      }
      shard.write(chunk->data(), static_cast<std::streamsize>(chunk->size()));
      got += static_cast<std::int64_t>(chunk->size());
    }
    if (header.completed != 0) {
      shard.close();
      if (!shard) error = fmt::format("cannot write the shard {} received from rank {}", scratch_.shard(j), from);
    }
    // A rank already given up for dead has had its job recorded as failed.
    if (rank.dead || rank.job != j) return;
    rank.job.reset();
    record(j, error, from, header.wall_s);
  }

  void hand_out(int to) {
    RankState& rank = ranks_[static_cast<std::size_t>(to)];
    if (next_ < jobs_.size() && !rank.dead) {
      const auto job = static_cast<std::int64_t>(next_);
      check(MPI_Send(&job, 1, MPI_INT64_T, to, kJob, MPI_COMM_WORLD), "MPI_Send");
      rank.job = next_++;
      ++running_;
      return;
    }
    send_bytes(nullptr, 0, to, kStop);
    rank.stopped = true;
  }

  void notice_dead_ranks() {
    for (std::size_t r = 1; r < ranks_.size(); ++r) {
      const RankState& rank = ranks_[r];
      if (!rank.job || rank.dead || seconds_since(rank.last_heard) <= args_.rank_timeout_s) continue;
      give_up(r, fmt::format("stopped answering while running it (silent for more than {} s)", args_.rank_timeout_s));
    }
  }

  // The rank's running job is lost and recorded as failed; the rank gets no
  // more work (if it was only slow, its late messages are answered kStop).
  void give_up(std::size_t r, const std::string& what) {
    RankState& rank = ranks_[r];
    rank.dead = true;
    if (!rank.job) return;
    const std::size_t j = *rank.job;
    rank.job.reset();
    record(j, fmt::format("rank {} on host {} {}: its process or host died? Run the job again", r, rank.host, what),
           static_cast<int>(r), 0.0);
  }

  bool all_ranks_released() const {
    return std::all_of(ranks_.begin() + 1, ranks_.end(),
                       [](const RankState& r) { return r.stopped || r.dead; });
  }

  void record(std::size_t j, const std::string& error, int rank, double wall_s) {
    records_[j] = {jobs_[j].id, error.empty() ? "completed" : "failed", error, rank + 1, wall_s};
    if (!error.empty()) {
      ++failed_;
      fmt::print(stderr, "{}:{}: job {} failed: {}\n", args_.file, jobs_[j].line, jobs_[j].id, error);
    }
    --running_;
    ++done_;
    progress_.print(done_, running_, failed_);
  }

  const SweepArguments& args_;
  const std::vector<SweepJob>& jobs_;
  std::vector<RankState> ranks_;
  std::vector<SweepJobRecord> records_;
  SweepProgress progress_;
  const SweepScratch scratch_{std::filesystem::path(args_.db).concat(".shards")};
  std::size_t next_ = 0, running_ = 0, done_ = 0, failed_ = 0;
  pid_t own_pid_ = 0;
  std::size_t own_job_ = 0;
  SweepClock::time_point own_started_;
};

}  // namespace

int run_mpi_sweep(const SweepArguments& args) {
  const MpiSession mpi;
  if (args.jobs != 0) {
    if (mpi.rank() != 0) return kExitOk;  // rank 0 reports it; a non-zero exit here would end rank 0 first
    throw std::invalid_argument(
        "--jobs is for local sweeps: under mpirun every rank runs one job at a time (choose the ranks with -np)");
  }
  const auto jobs = share_sweep_file(mpi, args);
  if (!jobs) return kExitOk;  // rank 0 failed and reports why (see above)
  if (mpi.rank() != 0) return run_worker(args, *jobs, mpi.rank());
  return Manager(args, *jobs, mpi.size()).run();
}

}  // namespace agvsim::cli
