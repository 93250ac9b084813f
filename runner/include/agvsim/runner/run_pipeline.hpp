// The one way agvsim runs a simulation: prepare(spec) loads the layout and
// tasks, builds the configuration and the policy and describes the run for
// the store; run_training() trains a learner the spec asks to train; execute() runs
// it with the trace checker, holds it against the lower bound and stores it.
// simulate, train, experiment and sweep differ only in how they build the
// RunSpec and what they print.
#pragma once

#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/policy.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/policies/learning_policy.hpp"
#include "agvsim/policies/training.hpp"
#include "agvsim/runner/run_spec.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {

// The loaded inputs of a run, shared by its training episodes and its
// evaluation run.
// A LoRR problem runs as a shift of this many time steps (seconds under
// grid_unit_time_motion) when no length is given: the start kit's default
// simulationTime.
inline constexpr double kLorrDefaultSteps = 5000.0;

struct RunScenario {
  Layout layout;
  std::string layout_path;  // spec.layout, or the map a LoRR problem names
  std::size_t dropped_errands = 0;  // LoRR errands between a task's first and last (lorr_io.hpp)
  std::vector<Task> tasks;
  SimulationConfig config;
  std::string dispatcher;
  std::size_t agents = 0;  // fleet size
};

struct PreparedRun {
  RunSpec spec;
  // On the heap: the policy keeps a reference to the layout, which must not
  // move when the PreparedRun does.
  std::unique_ptr<const RunScenario> scenario;
  std::unique_ptr<RoutingPolicy> policy;
  LearningPolicy* learner = nullptr;  // `policy` when it learns; not owned
  RunInfo info;  // what the store gets beside the result (params, scenario identity)
};

// Loads and checks everything; throws InputError for bad files,
// std::invalid_argument for an unknown policy, dispatcher or energy preset
// or a spec that contradicts itself (a model for a classical policy,
// training episodes with a model, low SoC above target SoC).
PreparedRun prepare(const RunSpec& spec);

// The scenario part of prepare (layout, tasks, configuration), for commands
// that train a learner without an evaluation run (train).
RunScenario load_run_scenario(const RunSpec& spec);

struct TrainingHooks {
  EpisodeProgressFn on_episode;  // after each episode (and after the store has it)
  EvaluationProgressFn on_evaluation;  // after each greedy evaluation
  EpisodeStopFn should_stop;  // polled between episodes (Ctrl-C)
};

struct TrainingOutcome {
  std::vector<EpisodeStats> episodes;
  std::vector<EvaluationStats> evaluations;
  std::optional<std::size_t> best_evaluation;
  bool interrupted = false;
  std::int64_t training_run = 0;  // training_runs.id; 0 without a store
};

// Trains prepared.learner for spec.training.episodes episodes (nothing when
// 0 or not a learner), one training_runs row and a row per episode as it
// goes when `store` is given, finished as completed or interrupted; then
// sets the learner greedy and records the training in prepared.info.params.
TrainingOutcome run_training(PreparedRun& prepared, ResultStore* store, const TrainingHooks& hooks = {});

// Trains `learner` on `scenario` (the part of run_training() that `agvsim train`
// uses on its own); the caller finishes the training run in the store.
TrainingOutcome train_learner(const RunScenario& scenario, const RunSpec& spec, LearningPolicy& learner,
                              ResultStore* store, const TrainingHooks& hooks);

struct ExecutedRun {
  RunResult result;
  LowerBoundComparison bound;  // a run cut short against the work it did
  std::vector<TraceViolation> violations;  // the trace checker's findings (empty: none, or not checked)
  std::size_t checked_events = 0;  // trace events the checker read (0: not checked)
  std::vector<TraceEvent> events;  // the trace, when stored
  std::optional<std::int64_t> run_id;  // set when stored
};

// Runs the prepared policy once (its seed from the spec), checks the trace
// unless spec.check is false, compares the energy with the lower bound and
// writes the run to `store` when given (the trace too with spec.store_trace).
// `observers` see the run as it goes (progress lines, recorders).
ExecutedRun execute(PreparedRun& prepared, ResultStore* store,
                    const std::vector<SimulationObserver*>& observers = {});

// The store's rows of a training episode and a greedy evaluation.
TrainingEpisodeRow to_training_row(const EpisodeStats& stats);
TrainingEvaluationRow to_evaluation_row(const EvaluationStats& evaluation);

// Whether the run did what it was asked: every task done or the shift run
// to its end, and no collision found.
bool finished(const ExecutedRun& run);

}  // namespace agvsim
