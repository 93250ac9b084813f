// What `agvsim train`, `agvsim experiment` and `agvsim simulate --model`
// share: loading the scenario, training a learner with one store row per
// episode, and model files of a LearningPolicy (io/model_file.hpp holds the
// container, the policy writes its own payload).
#pragma once

#include "interrupt_flag.hpp"

#include "agvsim/core/simulation.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/training.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace agvsim::cli {

struct ScenarioArguments {
  std::string layout = std::string(AGVSIM_DEFAULT_DATA_DIR) + "/paper";
  std::string tasks = std::string(AGVSIM_DEFAULT_DATA_DIR) + "/paper/tasks.csv";
  std::string energy = "paper";
  // Per episode; an untrained learner may wander until this limit.
  double max_sim_time_s = TrainingConfig{}.max_sim_time_s;
};
// --layout, --tasks, --energy, --max-sim-time.
void add_scenario_options(CLI::App& command, ScenarioArguments& args);

struct Scenario {
  Layout layout;
  std::vector<Task> tasks;
  SimulationConfig simulation;
  std::size_t agents = 0;  // fleet size the tasks need
};
// Throws InputError for bad files.
Scenario load_scenario(const ScenarioArguments& args);

struct LearnerRun {
  std::string policy;  // registry name
  LearnerOptions options;
  std::uint64_t seed = 1;
  std::size_t episodes = 0;
  double max_sim_time_s = TrainingConfig{}.max_sim_time_s;
};

struct TrainingOutcome {
  std::vector<EpisodeStats> episodes;
  bool interrupted = false;
  std::int64_t training_run = 0;  // training_runs.id; 0 without a store
};

// Trains `policy` (fresh from make_learning_policy) for run.episodes episodes,
// writing a training_runs row and one training_episodes row per episode as
// it goes when `store` is given; stops between episodes once `interrupt` is
// raised. The caller finishes the training run (finish_training_run).
TrainingOutcome train_learner(const Scenario& scenario, const std::string& layout_path,
                              const std::string& tasks_path, LearningPolicy& policy, const LearnerRun& run,
                              ResultStore* store, const InterruptFlag* interrupt,
                              const EpisodeProgressFn& progress);

TrainingEpisodeRow to_training_row(const EpisodeStats& stats);

// Writes the policy's parameters with a header for `policy_name`, the layout
// and its agent count. Throws InputError naming the file.
void save_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                const LearningPolicy& policy);
// Reads a model file into `policy` after checking that it fits the policy
// name, layout and fleet. Throws InputError naming the file.
void load_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                std::size_t agents, LearningPolicy& policy);

// "1h02m", "3m07s", "12s".
std::string format_duration(double seconds);

// Learner names the factory can build in this build ("maddpg" may be missing).
bool learner_available(const std::string& name, const Layout& layout);

}  // namespace agvsim::cli
