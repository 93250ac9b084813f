// The results store's training tables: training_runs and training_episodes
// (schema version 2) and the greedy evaluations during training with the
// learner's kept evaluation, action space and reward (version 4), written
// row by row, and the migrations from versions 1 and 3.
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

// The greedy evaluation after `after` episodes; `best`: the best so far.
TrainingEvaluationRow evaluation(std::size_t after, std::size_t tasks, bool best) {
  TrainingEvaluationRow row;
  row.after_episodes = after;
  row.tasks_completed = tasks;
  row.energy_j = 2000.0 + static_cast<double>(after);
  row.makespan_s = 70.5;
  row.conflicts = 1;
  row.collisions = 2;
  row.reward = -4.5;
  row.status = "sim_time_limit";
  row.wall_s = 0.125;
  row.best = best;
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
    store.write_training_evaluation(run, evaluation(0, 1, true));
  }
  execute_raw(path, "PRAGMA foreign_keys = ON; DELETE FROM training_runs;");
  const ResultStore store(path);
  EXPECT_EQ(store.query("SELECT count(*) FROM training_episodes"), (Rows{{"0"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM training_evaluations"), (Rows{{"0"}}));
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

TEST(TrainingStore, GreedyEvaluationsAreStoredWithTheBestFlagAndTheKeptOneIsRecorded) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  TrainingRunInfo info = qlearning_run();
  info.actions = "route";
  info.reward_kind = "energy";
  const std::int64_t run = store.begin_training_run(info);
  const std::string id = std::to_string(run);
  store.write_training_evaluation(run, evaluation(0, 0, true));
  store.write_training_evaluation(run, evaluation(2, 3, true));
  store.write_training_evaluation(run, evaluation(4, 1, false));
  EXPECT_EQ(store.query("SELECT run, after_episodes, tasks_completed, energy_j, makespan_s, conflicts, collisions, "
                        "reward, status, wall_s, best FROM training_evaluations ORDER BY after_episodes"),
            (Rows{{id, "0", "0", "2000", "70.5", "1", "2", "-4.5", "sim_time_limit", "0.125", "1"},
                  {id, "2", "3", "2002", "70.5", "1", "2", "-4.5", "sim_time_limit", "0.125", "1"},
                  {id, "4", "1", "2004", "70.5", "1", "2", "-4.5", "sim_time_limit", "0.125", "0"}}));
  // Until training ends nothing says which parameters were kept.
  EXPECT_EQ(store.query("SELECT best_after_episodes IS NULL, actions, reward_kind FROM training_runs"),
            (Rows{{"1", "route", "energy"}}));
  store.set_training_best(run, 2);
  store.finish_training_run(run, "completed", "q.model");
  EXPECT_EQ(store.query("SELECT best_after_episodes, status FROM training_runs"), (Rows{{"2", "completed"}}));
}

TEST(TrainingStore, ALearnerWithoutRecordedActionsOrRewardStoresNull) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  store.begin_training_run(qlearning_run());  // actions and reward_kind left empty
  EXPECT_EQ(store.query("SELECT actions IS NULL, reward_kind IS NULL, best_after_episodes IS NULL "
                        "FROM training_runs"),
            (Rows{{"1", "1", "1"}}));
}

TEST(TrainingStore, EvaluationRowsAreCommittedOneByOne) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  ResultStore writer(path);
  const std::int64_t run = writer.begin_training_run(qlearning_run());
  writer.write_training_evaluation(run, evaluation(0, 0, true));
  // An interrupted training keeps every evaluation that finished.
  const ResultStore reader(path);
  EXPECT_EQ(reader.query("SELECT count(*) FROM training_evaluations"), (Rows{{"1"}}));
}

TEST(TrainingStore, RefusesANaNEvaluationAndWritesNothingOfIt) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t run = store.begin_training_run(qlearning_run());
  TrainingEvaluationRow bad = evaluation(0, 0, true);
  bad.energy_j = std::numeric_limits<double>::infinity();
  try {
    store.write_training_evaluation(run, bad);
    FAIL() << "an infinite energy was stored";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("training_evaluations.energy_j: the value is infinite"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(store.query("SELECT count(*) FROM training_evaluations"), (Rows{{"0"}}));
  store.write_training_evaluation(run, evaluation(0, 0, true));  // the statement is usable afterwards
  EXPECT_EQ(store.query("SELECT count(*) FROM training_evaluations"), (Rows{{"1"}}));
}

TEST(TrainingStore, AnEvaluationOfAnUnknownRunOrTwiceAfterTheSameEpisodesIsRefused) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  EXPECT_THROW(store.write_training_evaluation(42, evaluation(0, 0, true)), StoreError);
  const std::int64_t run = store.begin_training_run(qlearning_run());
  store.write_training_evaluation(run, evaluation(5, 1, true));
  EXPECT_THROW(store.write_training_evaluation(run, evaluation(5, 2, true)), StoreError);
  EXPECT_EQ(store.query("SELECT tasks_completed FROM training_evaluations"), (Rows{{"1"}}));
}

TEST(TrainingStore, TheKeptEvaluationMustBeAnEvaluationOfThatRun) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t run = store.begin_training_run(qlearning_run());
  const std::int64_t other = store.begin_training_run(qlearning_run());
  store.write_training_evaluation(run, evaluation(2, 1, true));
  try {
    store.set_training_best(run, 3);
    FAIL() << "kept an evaluation that was never stored";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("training_runs.best_after_episodes: training run " + std::to_string(run) +
                                         " has no evaluation after 3 episodes"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(store.set_training_best(other, 2), StoreError);
  EXPECT_THROW(store.set_training_best(42, 2), StoreError);
  EXPECT_EQ(store.query("SELECT count(*) FROM training_runs WHERE best_after_episodes IS NOT NULL"), (Rows{{"0"}}));
}

TEST(TrainingStore, TheEvaluationCurvesViewNamesTheLearnerAndTheKeptEvaluation) {
  ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  const std::int64_t run = store.begin_training_run(qlearning_run());
  store.write_training_evaluation(run, evaluation(0, 0, true));
  store.write_training_evaluation(run, evaluation(2, 3, true));
  store.write_training_evaluation(run, evaluation(4, 3, false));
  store.set_training_best(run, 2);
  EXPECT_EQ(store.query("SELECT training_run, policy, seed, epsilon, after_episodes, tasks_completed, energy_j, "
                        "best, kept FROM training_evaluation_curves ORDER BY after_episodes"),
            (Rows{{std::to_string(run), "qlearning", "7", "0.05", "0", "0", "2000", "1", "0"},
                  {std::to_string(run), "qlearning", "7", "0.05", "2", "3", "2002", "1", "1"},
                  {std::to_string(run), "qlearning", "7", "0.05", "4", "3", "2004", "0", "0"}}));
}

// A file as version 3 wrote it: one run and one training run with an episode.
void write_version_three_file(const std::string& path) {
  execute_raw(path, test::kStoreSchemaV1);
  execute_raw(path, test::kStoreSchemaV2Additions);
  execute_raw(path, test::kStoreSchemaV3Additions);
  execute_raw(path, "INSERT INTO runs (policy, scenario, seed, layout, tasks_file, energy_preset, agvs, tasks, "
                    "tasks_completed, makespan_s, end_s, total_energy_j, energy_lower_bound_j, conflicts, "
                    "conflicts_vertex, conflicts_head_on, conflicts_following, deadlocks, wait_s, events, status, "
                    "wall_s, dispatcher) VALUES ('qlearning', 'old', 7, 'l', 't', 'paper', 1, 1, 1, 1.0, 1.0, 1.0, "
                    "1.0, 0, 0, 0, 0, 0, 0.0, 1, 'completed', 0.1, 'fixed');"
                    "INSERT INTO run_params (run_id, key, value) VALUES (1, 'training_run', '1');"
                    "INSERT INTO training_runs (policy, seed, episodes, epsilon, layout, tasks_file, model_file, "
                    "status) VALUES ('qlearning', 7, 3, 0.05, 'l', 't', 'q.model', 'completed');"
                    "INSERT INTO training_episodes (run, episode, reward, energy_j, makespan_s, tasks_completed, "
                    "conflicts, collisions, epsilon, status, wall_s) VALUES "
                    "(1, 0, -2.5, 1000.0, 50.5, 2, 3, 4, 0.5, 'completed', 0.25);"
                    "PRAGMA user_version = 3;");
}

TEST(TrainingStore, AVersionThreeFileIsMigratedKeepsItsTrainingAndTakesEvaluations) {
  ScratchFolder scratch;
  const std::string path = scratch.path("results.db");
  write_version_three_file(path);
  ResultStore store(path);
  EXPECT_EQ(store.schema_version(), ResultStore::kSchemaVersion);  // through version 4 to the latest
  EXPECT_EQ(store.query("SELECT policy, scenario FROM runs"), (Rows{{"qlearning", "old"}}));
  EXPECT_EQ(store.query("SELECT id, policy, model_file, status FROM training_runs"),
            (Rows{{"1", "qlearning", "q.model", "completed"}}));
  EXPECT_EQ(store.query("SELECT run, episode, reward, tasks_completed FROM training_episodes"),
            (Rows{{"1", "0", "-2.5", "2"}}));
  // Version 3 recorded none of it: NULL, and no evaluations.
  EXPECT_EQ(store.query("SELECT best_after_episodes IS NULL, actions IS NULL, reward_kind IS NULL "
                        "FROM training_runs"),
            (Rows{{"1", "1", "1"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM training_evaluations"), (Rows{{"0"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM training_evaluation_curves"), (Rows{{"0"}}));

  // The migrated file takes a new training run with evaluations like a new one.
  TrainingRunInfo info = qlearning_run();
  info.actions = "paper";
  info.reward_kind = "paper";
  const std::int64_t run = store.begin_training_run(info);
  EXPECT_EQ(run, 2);
  store.write_training_evaluation(run, evaluation(0, 1, true));
  store.set_training_best(run, 0);
  EXPECT_EQ(store.query("SELECT id, best_after_episodes, actions, reward_kind FROM training_runs ORDER BY id"),
            (Rows{{"1", "", "", ""}, {"2", "0", "paper", "paper"}}));
}

TEST(TrainingStore, AMigratedVersionThreeFileHasTheSchemaOfANewOne) {
  ScratchFolder scratch;
  const std::string old_path = scratch.path("old.db");
  write_version_three_file(old_path);
  const std::string schema_sql =
      "SELECT type, name, tbl_name, sql FROM sqlite_schema WHERE name NOT LIKE 'sqlite_%' ORDER BY name";
  const ResultStore migrated(old_path);
  const ResultStore fresh(scratch.path("new.db"));
  EXPECT_EQ(migrated.query(schema_sql), fresh.query(schema_sql));
}

}  // namespace
}  // namespace agvsim
