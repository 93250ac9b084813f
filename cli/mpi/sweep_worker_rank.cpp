// A worker rank of an MPI sweep: asks rank 0 for a job, runs it in a forked
// process (sweep_process.hpp), sends a heartbeat while it runs and the
// shard's bytes when it ends, until rank 0 says stop.
#include "mpi_protocol.hpp"

#include "../command.hpp"

#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

namespace agvsim::cli::mpi {
namespace {

struct ManagerAnswer {
  std::optional<std::int64_t> job;  // none: the sweep is over
  bool rank_lost = false;
};

// Waits for rank 0's answer, giving up when rank 0 is silent too long (it
// sends heartbeats while it has no job to give yet).
ManagerAnswer next_job_from_manager(double timeout_s) {
  auto last_heard = SweepClock::now();
  PollBackoff backoff;
  while (true) {
    int found = 0;
    MPI_Message message;
    MPI_Status status;
    check(MPI_Improbe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &found, &message, &status), "MPI_Improbe");
    if (found != 0) {
      std::int64_t value = -1;
      check(MPI_Mrecv(&value, status.MPI_TAG == kHeartbeat ? 0 : 1, MPI_INT64_T, &message, &status), "MPI_Mrecv");
      if (status.MPI_TAG == kJob) return {value, false};
      if (status.MPI_TAG == kStop) return {std::nullopt, value != 0};
      last_heard = SweepClock::now();
      continue;
    }
    if (seconds_since(last_heard) > timeout_s) throw std::runtime_error("rank 0 stopped answering");
    backoff.wait();
  }
}

}  // namespace

int run_worker_rank(const SweepArguments& args, const std::vector<SweepJob>& jobs, MpiSession& mpi) {
  const int rank = mpi.rank();
  // Node-local scratch: the shard travels to rank 0 as bytes.
  const SweepScratch scratch{std::filesystem::temp_directory_path() /
                             fmt::format("agvsim-sweep-{}-rank{}", ::getpid(), rank)};
  std::filesystem::create_directories(scratch.folder);
  const std::string host = host_name();
  send_bytes(host.data(), host.size(), 0, kReady);
  while (true) {
    const ManagerAnswer answer = next_job_from_manager(args.rank_timeout_s);
    if (!answer.job) {
      if (answer.rank_lost) mpi.skip_finalize();
      break;
    }
    const auto next = answer.job;
    const auto j = static_cast<std::size_t>(*next);
    const auto started = SweepClock::now();
    const pid_t pid = start_job_process(jobs.at(j), scratch.shard(j), scratch.error(j));
    int status = 0;
    auto last_beat = SweepClock::now();
    PollBackoff backoff;
    while (true) {
      const pid_t done = ::waitpid(pid, &status, WNOHANG);
      if (done == pid) break;
      if (done < 0 && errno != EINTR) throw std::runtime_error("lost track of the job process (waitpid failed)");
      if (seconds_since(last_beat) >= kHeartbeatPeriodS) {
        send_bytes(nullptr, 0, 0, kHeartbeat);
        last_beat = SweepClock::now();
      }
      backoff.wait();
    }
    std::string error = job_process_failure(status, scratch.error(j));
    std::string shard;
    if (error.empty()) {
      try {
        shard = read_text_file(scratch.shard(j), std::numeric_limits<std::size_t>::max());  // bytes, not text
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

}  // namespace agvsim::cli::mpi
