// The messages between rank 0 and the other ranks of an MPI sweep
// (docs/sweeps.md, "Under MPI"), and the few MPI calls every role needs.
#pragma once

#include "../sweep_process.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace agvsim::cli::mpi {

// Message tags of the protocol. Every kReady and kResult a worker sends is
// answered by exactly one kJob or kStop. kStop comes only when the whole
// sweep is over (until then an idle worker gets heartbeats), so that it can
// say whether a rank was lost: MPI_Finalize waits for every rank, a dead one
// included, so then nobody may call it.
enum Tag : int {
  kReady = 1,      // worker -> 0: give me a job (its host name, for messages)
  kHeartbeat = 2,  // worker -> 0: still running my job; 0 -> worker: still no job for you (empty)
  kResult = 3,     // worker -> 0: ResultHeader then the error text
  kShardChunk = 4, // worker -> 0: the shard's bytes, after a kResult
  kJob = 5,        // 0 -> worker: the job's index (int64)
  kStop = 6,       // 0 -> worker: the sweep is over; int64 1 when a rank was lost (skip MPI_Finalize)
};

inline constexpr double kHeartbeatPeriodS = 1.0;
// The sleep between two looks for messages or a finished job process:
// short right after something happened, so that short jobs are handed out
// and noticed at once, doubling up to kMax while nothing does. A fixed 5 ms
// woke each rank 200 times a second and slowed the jobs beside it by 15 %
// (bench/RESULTS.md, "Sweeps").
class PollBackoff {
 public:
  static constexpr auto kMin = std::chrono::milliseconds(1);
  static constexpr auto kMax = std::chrono::milliseconds(64);
  void reset() { period_ = kMin; }
  void wait() {
    std::this_thread::sleep_for(period_);
    period_ = std::min(period_ * 2, std::chrono::milliseconds(kMax));
  }

 private:
  std::chrono::milliseconds period_ = kMin;
};
// MPI counts are int; a shard travels in pieces well below that.
inline constexpr std::size_t kChunkBytes = std::size_t{64} << 20;

struct ResultHeader {
  std::int64_t job = 0;
  std::int64_t completed = 0;  // 1: the shard follows
  double wall_s = 0.0;
  std::int64_t shard_bytes = 0;
};

inline void check(int code, const char* what) {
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
  ~MpiSession() {
    if (finalize_) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // After a rank died: MPI_Finalize would wait for it for ever, and the
  // results are safe already (mpirun --enable-recovery accepts the exit).
  void skip_finalize() { finalize_ = false; }

 private:
  int rank_ = 0;
  int size_ = 1;
  bool finalize_ = true;
};

inline void send_bytes(const void* data, std::size_t bytes, int to, Tag tag) {
  check(MPI_Send(data, static_cast<int>(bytes), MPI_BYTE, to, tag, MPI_COMM_WORLD), "MPI_Send");
}

// The next message from `from` with `tag`, or nothing after `timeout_s` of
// waiting (the sender died).
inline std::optional<std::string> receive_bytes(int from, Tag tag, double timeout_s) {
  const auto start = SweepClock::now();
  PollBackoff backoff;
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
    backoff.wait();
  }
}

inline std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

// The two roles, each run by run_mpi_sweep once the sweep file is shared;
// each tells `mpi` to skip MPI_Finalize when a rank was lost.
int run_worker_rank(const SweepArguments& args, const std::vector<SweepJob>& jobs, MpiSession& mpi);
int run_manager_rank(const SweepArguments& args, const std::vector<SweepJob>& jobs, MpiSession& mpi);

}  // namespace agvsim::cli::mpi
