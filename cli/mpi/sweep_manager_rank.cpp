// Rank 0 of an MPI sweep: hands out one job at a time to whichever rank
// asks, runs jobs itself too, takes in the shards, gives up ranks that go
// silent, and ends the sweep as a local one ends (finish_sweep).
#include "mpi_protocol.hpp"

#include <fmt/format.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace agvsim::cli::mpi {
namespace {

struct RankState {
  std::string host = "?";
  std::optional<std::size_t> job;  // running
  SweepClock::time_point last_heard = SweepClock::now();
  bool waiting = false;  // asked for work while none was left: told to wait
  bool stopped = false;  // told the sweep is over
  bool dead = false;     // silent too long while running a job
};

class Manager {
 public:
  Manager(const SweepArguments& args, const std::vector<SweepJob>& jobs, int ranks)
      : args_(args), jobs_(jobs), ranks_(static_cast<std::size_t>(ranks)), records_(jobs.size()),
        progress_(jobs.size()) {}

  bool lost_a_rank() const {
    return std::any_of(ranks_.begin(), ranks_.end(), [](const RankState& r) { return r.dead; });
  }

  int run() {
    std::optional<SweepClock::time_point> work_ended;
    PollBackoff backoff;
    while (true) {
      bool busy = run_own_job();
      busy = receive_messages() || busy;
      notice_dead_ranks();
      tell_waiting_ranks_to_wait();
      if (next_ == jobs_.size() && running_ == 0) {
        if (!work_ended) work_ended = SweepClock::now();
        stop_waiting_ranks();
        // A rank that never asked for work (died at start) is waited for
        // one timeout, then given up.
        if (all_ranks_released() || seconds_since(*work_ended) > args_.rank_timeout_s) break;
      }
      if (busy) {
        backoff.reset();
      } else {
        backoff.wait();
      }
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
    if (rank.dead) {  // given up but only slow: it gets nothing more
      send_stop(to);
      return;
    }
    if (next_ < jobs_.size()) {
      const auto job = static_cast<std::int64_t>(next_);
      check(MPI_Send(&job, 1, MPI_INT64_T, to, kJob, MPI_COMM_WORLD), "MPI_Send");
      rank.job = next_++;
      ++running_;
      return;
    }
    rank.waiting = true;  // kStop once every running job has ended
  }

  // Sends to a rank that may have died since it last spoke ignore errors:
  // its job, if any, is accounted for by give_up.
  void send_stop(int to) {
    const std::int64_t rank_lost = lost_a_rank() ? 1 : 0;
    (void)MPI_Send(&rank_lost, 1, MPI_INT64_T, to, kStop, MPI_COMM_WORLD);
    RankState& rank = ranks_[static_cast<std::size_t>(to)];
    rank.waiting = false;
    rank.stopped = true;
  }

  void stop_waiting_ranks() {
    for (std::size_t r = 1; r < ranks_.size(); ++r) {
      if (ranks_[r].waiting) send_stop(static_cast<int>(r));
    }
  }

  void tell_waiting_ranks_to_wait() {
    if (seconds_since(last_wait_told_) < kHeartbeatPeriodS) return;
    last_wait_told_ = SweepClock::now();
    for (std::size_t r = 1; r < ranks_.size(); ++r) {
      if (ranks_[r].waiting) (void)MPI_Send(nullptr, 0, MPI_BYTE, static_cast<int>(r), kHeartbeat, MPI_COMM_WORLD);
    }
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
  const SweepScratch scratch_ = SweepScratch::fresh_beside(args_.db);
  std::size_t next_ = 0, running_ = 0, done_ = 0, failed_ = 0;
  pid_t own_pid_ = 0;
  std::size_t own_job_ = 0;
  SweepClock::time_point own_started_;
  SweepClock::time_point last_wait_told_ = SweepClock::now();
};

}  // namespace

int run_manager_rank(const SweepArguments& args, const std::vector<SweepJob>& jobs, MpiSession& mpi) {
  Manager manager(args, jobs, mpi.size());
  const int exit_code = manager.run();
  if (manager.lost_a_rank()) mpi.skip_finalize();
  return exit_code;
}

}  // namespace agvsim::cli::mpi
