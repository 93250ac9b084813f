// The command-line face of what `agvsim train`, `agvsim experiment` and
// `agvsim simulate` share: the scenario options (layout, tasks or orders,
// shift, energy model, limit) and the learner options, each filling a
// RunSpec (runner/run_spec.hpp) that the run pipeline runs.
#pragma once

#include "shift_options.hpp"

#include "agvsim/graph/layout.hpp"
#include "agvsim/runner/run_spec.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace agvsim::cli {

// The shipped default scenario: the paper's layout and its 30 tasks.
RunSpec default_run_spec();

// --layout, --tasks | --orders | --orders-per-seed, the shift options,
// --energy, --max-sim-time (per episode for training).
void add_scenario_options(CLI::App& command, RunSpec& spec);

// --time-weight, --plan-budget: the planners' options (planner_options.hpp),
// for every command that runs a planner (simulate, experiment); a policy
// that does not read them refuses them when the run is prepared.
void add_planner_options(CLI::App& command, RunSpec& spec);

// After parsing: the default tasks give way to --orders or --orders-per-seed.
void settle_task_source(RunSpec& spec);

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
// Fills the training's options and schedule (std::invalid_argument for a bad curriculum).
void apply_learner_options(const LearnerArguments& args, LearnerTraining& training);

// "1h02m", "3m07s", "12s".
std::string format_duration(double seconds);

// Whether the factory can build the learner in this build.
bool learner_available(const std::string& name, const Layout& layout);

}  // namespace agvsim::cli
