// The results store's training tables (schema version 2): training_runs and
// training_episodes, written row by row, and the migration from version 1.
#include "agvsim/io/result_store.hpp"

#include "io_test_files.hpp"
#include "support/old_store_schemas.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;
using test::ScratchFolder;

TrainingRunInfo qlearning_run() {
  TrainingRunInfo info;
  info.policy = "qlearning";
  info.seed = 7;
  info.episodes = 3;
  info.epsilon = 0.05;
  info.layout = "data/paper";
  info.tasks_file = "data/paper/tasks.csv";
  return info;
}

TrainingEpisodeRow episode(std::size_t e, double reward) {
  TrainingEpisodeRow row;
  row.episode = e;
  row.reward = reward;
  row.energy_j = 1000.0 + static_cast<double>(e);
  row.makespan_s = 50.5;
  row.tasks_completed = 2;
  row.conflicts = 3;
  row.collisions = 4;
  row.epsilon = 0.5;
  row.status = "completed";
  row.wall_s = 0.25;
  return row;
}

void execute_raw(const std::string& path, const char* sql) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(raw);
  sqlite3_close(raw);
}

TEST(TrainingStore, WritesARunningRunThenOneRowPerEpisodeThenItsFinalStatus) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t run = store.begin_training_run(qlearning_run());
  EXPECT_EQ(store.query("SELECT policy, seed, episodes, epsilon, layout, tasks_file, model_file, status "
                        "FROM training_runs WHERE id = ?1",
                        {std::to_string(run)}),
            (Rows{{"qlearning", "7", "3", "0.05", "data/paper", "data/paper/tasks.csv", "", "running"}}));
  store.write_training_episode(run, episode(0, -12.5));
  store.write_training_episode(run, episode(1, -3.25));
  store.finish_training_run(run, "interrupted", "q.model");
  EXPECT_EQ(store.query("SELECT run, episode, reward, energy_j, makespan_s, tasks_completed, conflicts, "
                        "collisions, epsilon, status, wall_s FROM training_episodes ORDER BY episode"),
            (Rows{{std::to_string(run), "0", "-12.5", "1000", "50.5", "2", "3", "4", "0.5", "completed", "0.25"},
                  {std::to_string(run), "1", "-3.25", "1001", "50.5", "2", "3", "4", "0.5", "completed", "0.25"}}));
  EXPECT_EQ(store.query("SELECT status, model_file FROM training_runs"), (Rows{{"interrupted", "q.model"}}));
}

TEST(TrainingStore, EpisodeRowsAreCommittedOneByOne) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  ResultStore writer(path);
  const std::int64_t run = writer.begin_training_run(qlearning_run());
  writer.write_training_episode(run, episode(0, -1.0));
  // Another connection sees the row at once: nothing waits for the end of training.
  const ResultStore reader(path);
  EXPECT_EQ(reader.query("SELECT count(*) FROM training_episodes"), (Rows{{"1"}}));
}

TEST(TrainingStore, RefusesANaNRewardAndWritesNothingOfThatEpisode) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t run = store.begin_training_run(qlearning_run());
  try {
    store.write_training_episode(run, episode(0, std::numeric_limits<double>::quiet_NaN()));
    FAIL() << "a NaN reward was stored";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("training_episodes.reward: the value is NaN"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(store.query("SELECT count(*) FROM training_episodes"), (Rows{{"0"}}));
  store.write_training_episode(run, episode(0, -1.0));  // the statement is usable afterwards
  EXPECT_EQ(store.query("SELECT count(*) FROM training_episodes"), (Rows{{"1"}}));
}

TEST(TrainingStore, AnEpisodeOfAnUnknownTrainingRunIsRefused) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  EXPECT_THROW(store.write_training_episode(42, episode(0, -1.0)), StoreError);
  EXPECT_THROW(store.finish_training_run(42, "completed", ""), StoreError);
}

TEST(TrainingStore, AnEpisodeWrittenTwiceIsRefused) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t run = store.begin_training_run(qlearning_run());
  store.write_training_episode(run, episode(0, -1.0));
  EXPECT_THROW(store.write_training_episode(run, episode(0, -2.0)), StoreError);
}

TEST(TrainingStore, DeletingATrainingRunDeletesItsEpisodes) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  {
    ResultStore store(path);
    const std::int64_t run = store.begin_training_run(qlearning_run());
    store.write_training_episode(run, episode(0, -1.0));
  }
  execute_raw(path, "PRAGMA foreign_keys = ON; DELETE FROM training_runs;");
  const ResultStore store(path);
  EXPECT_EQ(store.query("SELECT count(*) FROM training_episodes"), (Rows{{"0"}}));
}

TEST(TrainingStore, AVersionOneFileIsMigratedAndKeepsItsRuns) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  execute_raw(path, test::kStoreSchemaV1);  // what version 1 wrote: no training tables
  execute_raw(path, "INSERT INTO runs (policy, scenario, seed, layout, tasks_file, energy_preset, agvs, tasks, "
                    "tasks_completed, makespan_s, end_s, total_energy_j, energy_lower_bound_j, conflicts, "
                    "conflicts_vertex, conflicts_head_on, conflicts_following, deadlocks, wait_s, events, status, "
                    "wall_s) VALUES ('shortest', 'old', 1, 'l', 't', 'paper', 1, 1, 1, 1.0, 1.0, 1.0, 1.0, 0, 0, "
                    "0, 0, 0, 0.0, 1, 'completed', 0.1);"
                    "PRAGMA user_version = 1;");
  ResultStore store(path);
  EXPECT_EQ(store.schema_version(), ResultStore::kSchemaVersion);
  EXPECT_EQ(store.query("SELECT policy, scenario FROM runs"), (Rows{{"shortest", "old"}}));
  const std::int64_t run = store.begin_training_run(qlearning_run());
  store.write_training_episode(run, episode(0, -1.0));
  EXPECT_EQ(store.query("SELECT count(*) FROM training_episodes"), (Rows{{"1"}}));
}

}  // namespace
}  // namespace agvsim
