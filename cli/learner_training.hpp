// What `agvsim train`, `agvsim experiment` and `agvsim simulate --model`
// share: loading the scenario, training a learner with one store row per
// episode, and model files of a LearningPolicy (io/model_file.hpp holds the
// container, the policy writes its own payload).
#pragma once

#include "interrupt_flag.hpp"
#include "shift_options.hpp"

#include "agvsim/core/simulation.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/training.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace agvsim::cli {

struct ScenarioArguments {
  std::string layout = std::string(AGVSIM_DEFAULT_DATA_DIR) + "/paper";
  std::string tasks = std::string(AGVSIM_DEFAULT_DATA_DIR) + "/paper/tasks.csv";
  std::string orders;  // a shift's orders instead of --tasks
  ShiftOptions shift;  // --agvs, --dispatch, batteries, ... as `simulate` spells them
  std::string energy = "paper";
  // Per episode; an untrained learner may wander until this limit.
  double max_sim_time_s = TrainingConfig{}.max_sim_time_s;

  const std::string& tasks_file() const { return orders.empty() ? tasks : orders; }
};
// --layout, --tasks | --orders, the shift options of `simulate`, --energy, --max-sim-time.
void add_scenario_options(CLI::App& command, ScenarioArguments& args);

struct Scenario {
  Layout layout;
  std::vector<Task> tasks;
  SimulationConfig simulation;
  std::string dispatcher = "fixed";
  std::size_t agents = 0;  // fleet size
};
// Throws InputError for bad files.
Scenario load_scenario(const ScenarioArguments& args);
// A tasks.csv, or a MovingAI .scen whose first max_tasks lines (0: all) become tasks.
std::vector<Task> load_task_file(const std::string& path, const Layout& layout, std::size_t max_tasks);

struct LearnerRun {
  std::string policy;  // registry name
  LearnerOptions options;
  std::uint64_t seed = 1;
  std::size_t episodes = 0;
  double max_sim_time_s = TrainingConfig{}.max_sim_time_s;
  // Greedy evaluations, early stopping and curriculum (TrainingConfig).
  std::size_t evaluate_every = 0;
  std::size_t patience = 0;
  std::uint64_t evaluation_seed = 1;
  std::vector<TrainingConfig::Stage> curriculum;
};

struct TrainingOutcome {
  std::vector<EpisodeStats> episodes;
  std::vector<EvaluationStats> evaluations;
  std::optional<std::size_t> best_evaluation;
  bool interrupted = false;
  std::int64_t training_run = 0;  // training_runs.id; 0 without a store
};

// "5:20,10:20,20:40" -> stages of (tasks, episodes); throws std::invalid_argument.
std::vector<TrainingConfig::Stage> parse_curriculum(const std::string& text);
// --actions, --reward, --no-mask, --no-prior, --no-sharing, --evaluate-every,
// --patience, --curriculum.
struct LearnerArguments {
  std::string actions = "route";
  std::string reward = "energy";
  bool mask = true;
  bool prior = true;
  bool sharing = true;
  std::size_t evaluate_every = 0;
  std::size_t patience = 0;
  std::string curriculum;
};
void add_learner_options(CLI::App& command, LearnerArguments& args);
// Fills run's options and schedule from the arguments (std::invalid_argument for a bad curriculum).
void apply_learner_options(const LearnerArguments& args, LearnerRun& run);

// Trains `policy` (fresh from make_learning_policy) for run.episodes episodes,
// writing a training_runs row and one training_episodes row per episode as
// it goes when `store` is given; stops between episodes once `interrupt` is
// raised. The caller finishes the training run (finish_training_run).
TrainingOutcome train_learner(const Scenario& scenario, const std::string& layout_path,
                              const std::string& tasks_path, LearningPolicy& policy, const LearnerRun& run,
                              ResultStore* store, const InterruptFlag* interrupt,
                              const EpisodeProgressFn& progress, const EvaluationProgressFn& on_evaluation = {});

TrainingEpisodeRow to_training_row(const EpisodeStats& stats);

// Writes the policy's parameters with a header for `policy_name`, the layout
// and its agent count. Throws InputError naming the file.
void save_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                const LearningPolicy& policy);
// Reads a model file into `policy` after checking that it fits the policy
// name, layout and fleet. Throws InputError naming the file.
void load_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                std::size_t agents, LearningPolicy& policy);
// A greedy learner from a model file: route-level or paper actions, shared or
// not, as the file says. Throws InputError naming the file.
std::unique_ptr<LearningPolicy> load_learner(const std::string& path, const std::string& policy_name,
                                             const Layout& layout, std::size_t agents, std::uint64_t seed);

// "1h02m", "3m07s", "12s".
std::string format_duration(double seconds);

// Learner names the factory can build in this build ("maddpg" may be missing).
bool learner_available(const std::string& name, const Layout& layout);

}  // namespace agvsim::cli
