// `agvsim train`, `agvsim experiment` and `agvsim simulate --model` as a user
// runs them, on a two-AGV layout of the tests' own (tests/data/train/tiny).
#include "support/cli_runner.hpp"

#include "agvsim/io/model_file.hpp"
#include "agvsim/io/result_store.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;

const std::string kCli = AGVSIM_CLI_PATH;
const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";
const std::string kTinyArgs = "--layout '" + kTiny + "' --tasks '" + kTiny + "/tasks.csv'";

using agvsim::testing::CliRun;
using agvsim::testing::read_text;

class AgvsimTrainCli : public agvsim::testing::CliTest {};

TEST_F(AgvsimTrainCli, TrainWritesOneRowPerEpisodeAndAModelThatSimulateLoads) {
  const auto trained = agvsim("train --policy qlearning --episodes 3 " + kTinyArgs + " --db '" + path("r.db") +
                              "' --save '" + path("q.model") + "'");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_NE(trained.out.find("episode     3/3"), std::string::npos) << trained.out;
  EXPECT_NE(trained.out.find("ETA"), std::string::npos) << trained.out;
  {
    const agvsim::ResultStore store(path("r.db"));
    EXPECT_EQ(store.query("SELECT episode FROM training_episodes ORDER BY episode"), (Rows{{"0"}, {"1"}, {"2"}}));
    EXPECT_EQ(store.query("SELECT policy, episodes, status, model_file FROM training_runs"),
              (Rows{{"qlearning", "3", "completed", path("q.model")}}));
  }
  ASSERT_TRUE(fs::exists(path("q.model")));

  const auto simulated = agvsim("simulate --policy qlearning --model '" + path("q.model") + "' " + kTinyArgs +
                                " --max-sim-time 2000 --db '" + path("r.db") + "'");
  // Three episodes teach little: the run may end unfinished (exit 3), but it runs and is checked.
  EXPECT_TRUE(simulated.exit_code == 0 || simulated.exit_code == 3) << simulated.err;
  EXPECT_NE(simulated.out.find("model            " + path("q.model")), std::string::npos) << simulated.out;
  EXPECT_NE(simulated.out.find("tasks done"), std::string::npos);
  EXPECT_NE(simulated.out.find("checker          no collisions"), std::string::npos) << simulated.out;
  const agvsim::ResultStore store(path("r.db"));
  EXPECT_EQ(store.query("SELECT value FROM run_params WHERE key = 'model'"), (Rows{{path("q.model")}}));
}

TEST_F(AgvsimTrainCli, TrainingTwiceWithOneSeedWritesTheSameModel) {
  for (const std::string name : {"a.model", "b.model"}) {
    const auto run = agvsim("train --episodes 20 --seed 4 " + kTinyArgs + " --save '" + path(name) + "'");
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  EXPECT_EQ(read_text(path("a.model")), read_text(path("b.model")));
}

TEST_F(AgvsimTrainCli, SimulateRefusesAModelForAnotherLayoutNamingTheFile) {
  // One table per AGV: the model is for its layout and fleet (a shared one is portable).
  const auto trained = agvsim("train --episodes 1 --no-sharing " + kTinyArgs + " --save '" + path("q.model") + "'");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const auto run = agvsim("simulate --policy qlearning --model '" + path("q.model") + "'");  // the paper layout
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(path("q.model")), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("trained on another layout"), std::string::npos) << run.err;
}

TEST_F(AgvsimTrainCli, SimulateRefusesAModelOfAnotherPolicy) {
  ASSERT_EQ(agvsim("train --episodes 1 " + kTinyArgs + " --save '" + path("q.model") + "'").exit_code, 0);
  const auto wrong = agvsim("simulate --policy shortest --model '" + path("q.model") + "' " + kTinyArgs);
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.err.find("a model file needs a learning policy"), std::string::npos) << wrong.err;
}

TEST_F(AgvsimTrainCli, SimulateRefusesAFileThatIsNotAModel) {
  const auto run = agvsim("simulate --policy qlearning --model '" + kTiny + "/tasks.csv' " + kTinyArgs);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("not an agvsim model file"), std::string::npos) << run.err;
}

TEST_F(AgvsimTrainCli, TrainRefusesAMissingSaveFolderBeforeTraining) {
  const std::string model = path("no-such-folder/q.model");
  const auto run = agvsim("train --episodes 1 " + kTinyArgs + " --save '" + model + "'");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(model), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("does not exist"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("episode"), std::string::npos) << run.out;
}

TEST_F(AgvsimTrainCli, TrainRefusesAPolicyThatDoesNotLearn) {
  const auto run = agvsim("train --policy shortest --episodes 1 " + kTinyArgs);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("does not learn"), std::string::npos) << run.err;
}

// Starts `agvsim <arguments>`, sends SIGINT once `db` holds a few training
// episodes (waiting on that condition, not on a duration) and returns how the
// process ended: its exit code, or -1 when it did not exit by itself.
struct Interrupted {
  bool episodes_written = false;
  int exit_code = -1;
};
Interrupted interrupt_once_training(const std::string& arguments, const std::string& db, const std::string& out) {
  const std::string command = "exec '" + kCli + "' " + arguments + " >'" + out + "' 2>&1";
  std::vector<char*> argv{const_cast<char*>("/bin/sh"), const_cast<char*>("-c"), const_cast<char*>(command.c_str()),
                          nullptr};
  Interrupted result;
  pid_t child = 0;
  if (posix_spawn(&child, "/bin/sh", nullptr, nullptr, argv.data(), environ) != 0) return result;
  for (int attempt = 0; attempt < 600 && !result.episodes_written; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!fs::exists(db)) continue;
    try {
      const agvsim::ResultStore store(db);
      result.episodes_written = store.query("SELECT count(*) >= 5 FROM training_episodes") == Rows{{"1"}};
    } catch (const agvsim::StoreError&) {
      // the child may be creating the schema right now
    }
  }
  ::kill(child, SIGINT);
  int status = 0;
  if (::waitpid(child, &status, 0) == child && WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

TEST_F(AgvsimTrainCli, CtrlCStopsBetweenEpisodesAndKeepsRowsAndModel) {
  const std::string db = path("r.db"), model = path("q.model"), out = path("out.txt");
  const Interrupted run = interrupt_once_training(
      "train --episodes 100000000 " + kTinyArgs + " --db '" + db + "' --save '" + model + "'", db, out);
  ASSERT_TRUE(run.episodes_written) << read_text(out);
  EXPECT_EQ(run.exit_code, 130) << "not a clean stop:\n" << read_text(out);
  const std::string printed = read_text(out);
  EXPECT_NE(printed.find("interrupted after"), std::string::npos) << printed;

  const agvsim::ResultStore store(db);
  EXPECT_EQ(store.query("SELECT status, model_file FROM training_runs"), (Rows{{"interrupted", model}}));
  // Episodes are 0..n-1 with none missing.
  EXPECT_EQ(store.query("SELECT count(*) = max(episode) + 1 FROM training_episodes"), (Rows{{"1"}}));
  EXPECT_TRUE(fs::exists(model));
  const auto simulated = agvsim("simulate --policy qlearning --model '" + model + "' " + kTinyArgs +
                                " --max-sim-time 2000");
  EXPECT_TRUE(simulated.exit_code == 0 || simulated.exit_code == 3) << simulated.err;
}

TEST_F(AgvsimTrainCli, CtrlCStopsAnExperimentAndPrintsWhatFinished) {
  const std::string db = path("r.db"), out = path("out.txt");
  const Interrupted run = interrupt_once_training("experiment --seeds 2 --qlearning-episodes 100000000 "
                                                  "--policies qlearning,shortest --max-sim-time 2000 " +
                                                      kTinyArgs + " --db '" + db + "'",
                                                  db, out);
  ASSERT_TRUE(run.episodes_written) << read_text(out);
  EXPECT_EQ(run.exit_code, 130) << "not a clean stop:\n" << read_text(out);
  const std::string printed = read_text(out);
  EXPECT_NE(printed.find("interrupted: the table covers the runs finished so far"), std::string::npos) << printed;
  EXPECT_NE(printed.find("energy kJ"), std::string::npos) << printed;
  const agvsim::ResultStore store(db);
  EXPECT_EQ(store.query("SELECT policy, status FROM training_runs"), (Rows{{"qlearning", "interrupted"}}));
  // The learner never finished training, so nothing was evaluated.
  EXPECT_EQ(store.query("SELECT count(*) FROM runs"), (Rows{{"0"}}));
}

TEST_F(AgvsimTrainCli, ExperimentPrintsATableWithEveryChosenPolicyAndStoresEveryRun) {
  const auto run = agvsim("experiment --seeds 2 --qlearning-episodes 2 --policies qlearning,shortest --max-sim-time 2000 " +
                          kTinyArgs + " --db '" + path("r.db") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err << run.out;
  EXPECT_NE(run.out.find("energy kJ"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\nqlearning "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\nshortest "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" +- "), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("dstar-lite"), std::string::npos) << run.out;

  const agvsim::ResultStore store(path("r.db"));
  EXPECT_EQ(store.query("SELECT policy, seed FROM runs ORDER BY policy, seed"),
            (Rows{{"qlearning", "1"}, {"qlearning", "2"}, {"shortest", "1"}, {"shortest", "2"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM run_params WHERE key = 'role' AND value = 'evaluation'"),
            (Rows{{"4"}}));
  EXPECT_EQ(store.query("SELECT p.value FROM runs r JOIN run_params p ON p.run_id = r.run_id "
                        "WHERE r.policy = 'qlearning' AND p.key = 'episodes'"),
            (Rows{{"2"}, {"2"}}));
  EXPECT_EQ(store.query("SELECT seed, count(*) FROM training_runs t JOIN training_episodes e ON e.run = t.id "
                        "GROUP BY seed ORDER BY seed"),
            (Rows{{"1", "2"}, {"2", "2"}}));
}

TEST_F(AgvsimTrainCli, ExperimentRefusesAnUnknownPolicy) {
  const auto run = agvsim("experiment --seeds 1 --episodes 1 --policies qlearning,nosuch " + kTinyArgs);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'nosuch'"), std::string::npos) << run.err;
}

// One task on the tiny layout: a fleet of one, where training had two AGVs.
constexpr const char* kOneTask = "id,type,load,unload,release_s,payload_kg,agv\nt1,delivered,Door,Rack,0,50,\n";

TEST_F(AgvsimTrainCli, TrainWithEvaluateEveryStoresEachGreedyEvaluationAndMarksTheBest) {
  const auto trained = agvsim("train --policy qlearning --episodes 3 --evaluate-every 1 " + kTinyArgs + " --db '" +
                              path("r.db") + "' --save '" + path("q.model") + "'");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const agvsim::ResultStore store(path("r.db"));
  // One before the first episode, then one after each.
  EXPECT_EQ(store.query("SELECT after_episodes FROM training_evaluations ORDER BY after_episodes"),
            (Rows{{"0"}, {"1"}, {"2"}, {"3"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM training_evaluations v JOIN training_runs t ON t.id = v.run"),
            (Rows{{"4"}}));
  EXPECT_EQ(store.query("SELECT count(*) FROM training_evaluations WHERE tasks_completed BETWEEN 0 AND 2 "
                        "AND energy_j > 0 AND status <> ''"),
            (Rows{{"4"}}));
  // The first evaluation is the best so far by definition, and the run names
  // the evaluation whose parameters it kept, one marked best.
  EXPECT_EQ(store.query("SELECT best FROM training_evaluations WHERE after_episodes = 0"), (Rows{{"1"}}));
  EXPECT_EQ(store.query("SELECT v.best FROM training_runs t JOIN training_evaluations v "
                        "ON v.run = t.id AND v.after_episodes = t.best_after_episodes"),
            (Rows{{"1"}}));
}

TEST_F(AgvsimTrainCli, ASharedModelIsPortableAndSimulateDrivesAnotherFleetSizeWithIt) {
  const auto trained = agvsim("train --policy qlearning --episodes 3 --evaluate-every 1 " + kTinyArgs + " --db '" +
                              path("r.db") + "' --save '" + path("q.model") + "'");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const agvsim::ModelFile model = agvsim::read_model_file(path("q.model"));
  EXPECT_EQ(model.header.policy, "qlearning");
  EXPECT_EQ(model.header.agents, 0U);
  EXPECT_EQ(model.header.layout_fingerprint, 0U);
  const std::string text = read_text(path("q.model"));
  EXPECT_NE(text.find("\nagents 0\n"), std::string::npos) << text.substr(0, 200);
  EXPECT_NE(text.find("\nlayout_fingerprint 0000000000000000\n"), std::string::npos) << text.substr(0, 200);

  const std::string one = write("one.csv", kOneTask);
  const auto simulated = agvsim("simulate --policy qlearning --model '" + path("q.model") + "' --layout '" + kTiny +
                                "' --tasks '" + one + "' --max-sim-time 2000");
  EXPECT_EQ(simulated.exit_code, 0) << simulated.err << simulated.out;
  EXPECT_NE(simulated.out.find("model            " + path("q.model")), std::string::npos) << simulated.out;
  EXPECT_NE(simulated.out.find("tasks done       1 / 1"), std::string::npos) << simulated.out;
  EXPECT_NE(simulated.out.find("checker          no collisions"), std::string::npos) << simulated.out;
}

TEST_F(AgvsimTrainCli, APerAgvModelNamesItsFleetAndSimulateRefusesAnotherFleetSize) {
  const auto trained = agvsim("train --policy qlearning --episodes 1 --no-sharing " + kTinyArgs + " --save '" +
                              path("q.model") + "'");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const agvsim::ModelFile model = agvsim::read_model_file(path("q.model"));
  EXPECT_EQ(model.header.agents, 2U);
  EXPECT_NE(model.header.layout_fingerprint, 0U);
  const std::string one = write("one.csv", kOneTask);
  const auto run = agvsim("simulate --policy qlearning --model '" + path("q.model") + "' --layout '" + kTiny +
                          "' --tasks '" + one + "' --max-sim-time 2000");
  EXPECT_EQ(run.exit_code, 1) << run.out;
  EXPECT_NE(run.err.find(path("q.model")), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("trained for 2 AGVs"), std::string::npos) << run.err;
  // The fleet it was trained for runs.
  const auto same = agvsim("simulate --policy qlearning --model '" + path("q.model") + "' " + kTinyArgs +
                           " --max-sim-time 2000");
  EXPECT_TRUE(same.exit_code == 0 || same.exit_code == 3) << same.err;
}

}  // namespace
