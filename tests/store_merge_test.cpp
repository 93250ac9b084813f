// Merging result stores (io/store_merge.hpp): shards whose run ids and
// training run ids overlap land in one output with remapped ids, every child
// row following its run, and nothing copied twice or lost.
#include "agvsim/io/store_merge.hpp"

#include "agvsim/io/result_store.hpp"
#include "io_test_files.hpp"
#include "support/report_store.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;
using test::ScratchFolder;
using testing::hand_run;
using testing::HandRun;
using testing::write_hand_run;
using testing::write_hand_training;

// A shard as one worker writes it: per name, a training run and the
// evaluation run that names it in run_params; `deadlocks` deadlocks each.
void write_shard(const std::string& path, const std::vector<std::string>& names, std::size_t deadlocks) {
  ResultStore store(path);
  for (const std::string& name : names) {
    const std::int64_t training = write_hand_training(store, name, 1, {-1.0, -2.0, -3.0});
    write_hand_run(store, hand_run(name, 1, 100.0, 1, [&](HandRun& r) {
                     r.deadlocks = deadlocks;
                     r.params = {{"tag", name}, {"training_run", std::to_string(training)}};
                   }));
  }
}

TEST(StoreMerge, OverlappingIdsAreRemappedAndEveryChildRowFollowsItsRun) {
  ScratchFolder scratch;
  const std::string a = scratch.path("a.sqlite"), b = scratch.path("b.sqlite"), out = scratch.path("out.sqlite");
  write_shard(a, {"a1", "a2"}, 1);
  write_shard(b, {"b1", "b2", "b3"}, 2);  // run ids 1..3 and training ids 1..3 again

  const MergeCounts first = merge_store(out, a);
  EXPECT_EQ(first.runs, 2U);
  EXPECT_EQ(first.training_runs, 2U);
  const MergeCounts second = merge_store(out, b);
  EXPECT_EQ(second.runs, 3U);
  EXPECT_EQ(second.training_runs, 3U);

  const ResultStore merged(out);
  EXPECT_EQ(merged.query("SELECT run_id, policy FROM runs ORDER BY run_id"),
            (Rows{{"1", "a1"}, {"2", "a2"}, {"3", "b1"}, {"4", "b2"}, {"5", "b3"}}));
  // Child rows keep their run: the tag parameter and the deadlock count.
  EXPECT_EQ(merged.query("SELECT r.policy, p.value, (SELECT count(*) FROM deadlocks d WHERE d.run_id = r.run_id), "
                         "(SELECT count(*) FROM tasks t WHERE t.run_id = r.run_id) "
                         "FROM runs r JOIN run_params p ON p.run_id = r.run_id AND p.key = 'tag' ORDER BY r.run_id"),
            (Rows{{"a1", "a1", "1", "1"},
                  {"a2", "a2", "1", "1"},
                  {"b1", "b1", "2", "1"},
                  {"b2", "b2", "2", "1"},
                  {"b3", "b3", "2", "1"}}));
  // Per run: its tag and training run, and the hand run's scenario setting.
  EXPECT_EQ(merged.query("SELECT count(*) FROM run_params"), (Rows{{"15"}}));
  EXPECT_EQ(merged.query("SELECT count(*) FROM tasks"), (Rows{{"5"}}));
  EXPECT_EQ(merged.query("SELECT count(*) FROM deadlocks"), (Rows{{"8"}}));
  // Training runs are remapped too, with their episodes and the evaluation
  // runs' training_run parameter.
  EXPECT_EQ(merged.query("SELECT id, policy, (SELECT count(*) FROM training_episodes e WHERE e.run = t.id) "
                         "FROM training_runs t ORDER BY id"),
            (Rows{{"1", "a1", "3"}, {"2", "a2", "3"}, {"3", "b1", "3"}, {"4", "b2", "3"}, {"5", "b3", "3"}}));
  EXPECT_EQ(merged.query("SELECT r.policy, t.policy FROM runs r JOIN run_params p ON p.run_id = r.run_id "
                         "AND p.key = 'training_run' JOIN training_runs t ON t.id = CAST(p.value AS INTEGER) "
                         "ORDER BY r.run_id"),
            (Rows{{"a1", "a1"}, {"a2", "a2"}, {"b1", "b1"}, {"b2", "b2"}, {"b3", "b3"}}));
  EXPECT_EQ(merged.query("PRAGMA foreign_key_check"), Rows{});
}

// Greedy evaluations after 0 and 2 episodes (tasks `first`, then `second`),
// the later one kept.
void write_evaluations(const std::string& path, std::int64_t training_run, std::size_t first, std::size_t second) {
  ResultStore store(path);
  for (const auto& [after, tasks] : {std::pair{std::size_t{0}, first}, std::pair{std::size_t{2}, second}}) {
    TrainingEvaluationRow row;
    row.after_episodes = after;
    row.tasks_completed = tasks;
    row.status = "completed";
    row.best = true;
    store.write_training_evaluation(training_run, row);
  }
  store.set_training_best(training_run, 2);
}

TEST(StoreMerge, GreedyEvaluationsFollowTheirTrainingRunWithItsIdShifted) {
  ScratchFolder scratch;
  const std::string a = scratch.path("a.sqlite"), b = scratch.path("b.sqlite"), out = scratch.path("out.sqlite");
  write_shard(a, {"a1"}, 0);
  write_shard(b, {"b1", "b2"}, 0);  // training ids 1 and 2 again
  write_evaluations(a, 1, 1, 2);
  write_evaluations(b, 2, 5, 6);  // b1 (training run 1 of b) has none
  merge_stores(out, {a, b});

  const ResultStore merged(out);
  // b's training run 2 is the output's 3: 1 (a1) + 2.
  EXPECT_EQ(merged.query("SELECT t.id, t.policy, v.after_episodes, v.tasks_completed, v.best "
                         "FROM training_evaluations v JOIN training_runs t ON t.id = v.run ORDER BY t.id, "
                         "v.after_episodes"),
            (Rows{{"1", "a1", "0", "1", "1"}, {"1", "a1", "2", "2", "1"}, {"3", "b2", "0", "5", "1"},
                  {"3", "b2", "2", "6", "1"}}));
  // best_after_episodes counts episodes, not ids: it is copied as it was.
  EXPECT_EQ(merged.query("SELECT id, best_after_episodes FROM training_runs ORDER BY id"),
            (Rows{{"1", "2"}, {"2", ""}, {"3", "2"}}));
  EXPECT_EQ(merged.query("SELECT training_run, policy, after_episodes, kept FROM training_evaluation_curves "
                         "WHERE kept = 1 ORDER BY training_run"),
            (Rows{{"1", "a1", "2", "1"}, {"3", "b2", "2", "1"}}));
  EXPECT_EQ(merged.query("PRAGMA foreign_key_check"), Rows{});
}

TEST(StoreMerge, MergingOneShardIntoTwoOutputsCopiesItOnceIntoEachAndLeavesItAsItWas) {
  ScratchFolder scratch;
  const std::string shard = scratch.path("shard.sqlite");
  write_shard(shard, {"x", "y"}, 1);
  const std::string one = scratch.path("one.sqlite"), two = scratch.path("two.sqlite");
  write_shard(two, {"already"}, 0);
  merge_store(one, shard);
  merge_store(two, shard);

  EXPECT_EQ(ResultStore(one).query("SELECT run_id, policy FROM runs ORDER BY run_id"),
            (Rows{{"1", "x"}, {"2", "y"}}));
  EXPECT_EQ(ResultStore(two).query("SELECT run_id, policy FROM runs ORDER BY run_id"),
            (Rows{{"1", "already"}, {"2", "x"}, {"3", "y"}}));
  EXPECT_EQ(ResultStore(two).query("SELECT count(*), count(DISTINCT run) FROM training_episodes"),
            (Rows{{"9", "3"}}));
  const ResultStore source(shard);
  EXPECT_EQ(source.query("SELECT run_id, policy FROM runs ORDER BY run_id"), (Rows{{"1", "x"}, {"2", "y"}}));
  EXPECT_EQ(source.query("SELECT count(*) FROM training_runs"), (Rows{{"2"}}));
}

TEST(StoreMerge, AnEmptyShardAddsNothing) {
  ScratchFolder scratch;
  const std::string empty = scratch.path("empty.sqlite"), out = scratch.path("out.sqlite");
  { const ResultStore created(empty); }
  write_shard(out, {"kept"}, 0);
  const MergeCounts counts = merge_store(out, empty);
  EXPECT_EQ(counts.runs, 0U);
  EXPECT_EQ(counts.training_runs, 0U);
  EXPECT_EQ(ResultStore(out).query("SELECT policy FROM runs"), (Rows{{"kept"}}));
}

TEST(StoreMerge, AFileThatIsNotAStoreIsRefusedAndTheOutputKeepsWhatItHad) {
  ScratchFolder scratch;
  const std::string out = scratch.path("out.sqlite");
  write_shard(out, {"kept"}, 0);
  const std::string junk = scratch.write("junk.sqlite", "this is not a database, just text long enough to be read");
  EXPECT_THROW(merge_store(out, junk), StoreError);
  EXPECT_THROW(merge_store(out, scratch.path("missing/shard.sqlite")), StoreError);
  EXPECT_EQ(ResultStore(out).query("SELECT policy FROM runs"), (Rows{{"kept"}}));
}

TEST(StoreMerge, AShardAtAnotherSchemaVersionOrWithAnUnknownTableIsRefused) {
  ScratchFolder scratch;
  const std::string out = scratch.path("out.sqlite");
  write_shard(out, {"kept"}, 0);
  // An empty file is an SQLite database of schema version 0: not a store yet.
  const std::string empty = scratch.write("empty.sqlite", "");
  try {
    merge_store(out, empty);
    ADD_FAILURE() << "merged an empty file";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("schema version 0, not " + std::to_string(ResultStore::kSchemaVersion)),
              std::string::npos)
        << e.what();
  }
  const std::string extra = scratch.path("extra.sqlite");
  write_shard(extra, {"x"}, 0);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(extra.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE notes (text TEXT)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  try {
    merge_store(out, extra);
    ADD_FAILURE() << "merged a shard with an unknown table";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("holds table notes"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ResultStore(out).query("SELECT policy FROM runs"), (Rows{{"kept"}}));
}

TEST(StoreMerge, SweepJobsAreWrittenAndTravelWithAMerge) {
  ScratchFolder scratch;
  const std::string sweep = scratch.path("sweep.sqlite"), out = scratch.path("out.sqlite");
  write_sweep_jobs(sweep, {{"j1", "completed", "", 1, 0.5}, {"j2", "failed", "no such layout", 2, 0.25}});
  EXPECT_EQ(ResultStore(sweep).query("SELECT job, status, error, worker, wall_s FROM sweep_jobs ORDER BY job"),
            (Rows{{"j1", "completed", "", "1", "0.5"}, {"j2", "failed", "no such layout", "2", "0.25"}}));
  EXPECT_EQ(merge_store(out, sweep).sweep_jobs, 2U);
  // The same store again is skipped (merged_stores): its jobs are not copied twice.
  EXPECT_EQ(merge_store(out, sweep).sweep_jobs, 0U);
  EXPECT_EQ(ResultStore(out).query("SELECT count(*) FROM sweep_jobs"), (Rows{{"2"}}));
}

}  // namespace
}  // namespace agvsim
