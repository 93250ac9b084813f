// Merging result stores: the shards a sweep's workers wrote (or any stores
// of this schema) are copied into one output with their run ids and training
// run ids shifted past the output's, so that nothing collides and every
// child row follows its run. Also the sweep_jobs table a sweep leaves behind.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {

struct MergeCounts {
  std::size_t runs = 0;           // runs rows copied
  std::size_t training_runs = 0;  // training_runs rows copied
  std::size_t sweep_jobs = 0;     // sweep_jobs rows copied (shards of shards)
  // One line per store skipped because a store of the same content was
  // merged into the output before (table merged_stores, docs/sweeps.md).
  std::vector<std::string> skipped;
};

// Copies every row of `shard_path` into `out_path` (created or migrated like
// any ResultStore) in one transaction: run_id += max(run_id) of the output,
// training_runs.id (and training_episodes.run, training_evaluations.run,
// run_params training_run) +=
// max(id) of the output. The shard is only read; one that is missing, not a
// store, or at another schema version throws StoreError, and a failure
// leaves the output as it was before this shard. A shard whose content hash
// is in the output's merged_stores is skipped (listed in `skipped`); one
// that holds a store merged into the output already throws StoreError.
MergeCounts merge_store(const std::string& out_path, const std::string& shard_path);
// The same for several shards in order, the output opened once; shards
// merged before a failing one stay merged. Batches are copied with their
// ids shifted like runs; with `into_batch` every copied run instead joins
// that batch of the output (a sweep's workers write shards without one).
MergeCounts merge_stores(const std::string& out_path, const std::vector<std::string>& shard_paths,
                         std::optional<std::int64_t> into_batch = std::nullopt);

// One job of a sweep as its table sweep_jobs records it (docs/sweeps.md).
struct SweepJobRecord {
  std::string job;     // the sweep file's job column
  std::string status;  // "completed" | "failed"
  std::string error;   // empty when completed
  std::int64_t worker = 0;  // 1-based worker slot that ran it
  double wall_s = 0.0;
};

// Creates sweep_jobs in `out_path` when missing and appends the records in
// one transaction. Throws StoreError.
void write_sweep_jobs(const std::string& out_path, const std::vector<SweepJobRecord>& jobs);

}  // namespace agvsim
