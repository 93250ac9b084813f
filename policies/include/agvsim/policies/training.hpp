// Episodic training of a learning routing policy on the real engine: every
// episode is a fresh agvsim::Simulation on the same layout and tasks, driven
// by the same policy object, so what it learnt carries over (the paper's
// training loop, Algorithm 1, minus the networks).
#pragma once

#include "agvsim/policies/learning_policy.hpp"

#include "agvsim/core/policy.hpp"
#include "agvsim/core/records.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/task.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {


struct TrainingConfig {
  std::size_t episodes = 100;
  double max_sim_time_s = 3600.0;  // per episode; a greedy policy may loop forever
  // Episode e runs with SimulationConfig::seed = seed + e (for resolvers that
  // draw); the policy's own stream is seeded by the policy's config.
  std::uint64_t seed = 1;
  // While training, a gridlock the resolver cannot break does not end the
  // episode: its AGVs decide again after this long (SimulationConfig::
  // unresolvable_deadlock_retry_s), so exploration keeps producing experience.
  // Evaluation keeps the caller's setting (by default the run ends there).
  double training_deadlock_retry_s = 10.0;
  // Dispatcher of every episode (core/dispatch.hpp); empty: the paper's fixed one.
  std::string dispatcher;

  // Greedy evaluations during training: one before the first episode and one
  // every `evaluate_every` training episodes (0: none), on the full scenario
  // with simulation seed `evaluation_seed`.
  std::size_t evaluate_every = 0;
  std::uint64_t evaluation_seed = 1;
  // Early stopping: at the end the policy gets back the parameters of its
  // best greedy evaluation (most tasks done, then completed, then least
  // energy); training stops after `patience` evaluations without a better one (0: never).
  bool keep_best = true;
  std::size_t patience = 0;
  // Curriculum: train on the first `tasks` tasks (and so that many AGVs with
  // the paper's dispatch) for `episodes` episodes, stage after stage; the
  // episodes left after the stages use every task. Empty: every task always.
  struct Stage {
    std::size_t tasks = 0;
    std::size_t episodes = 0;
  };
  std::vector<Stage> curriculum;
};

struct EpisodeStats {
  std::size_t episode = 0;
  double total_reward = 0.0;
  std::size_t tasks_completed = 0;
  double total_energy_j = 0.0;
  double makespan_s = 0.0;
  RunStatus status = RunStatus::completed;
  std::size_t decisions = 0;  // over all AGVs
  double exploration_rate = 0.0;
  std::size_t conflicts = 0;   // RunResult::conflict_count()
  // Moves that would have hit something: refused by the safety layer plus
  // invalid moves (no aisle that way), summed over the fleet.
  std::size_t collisions = 0;
  double wall_s = 0.0;  // wall-clock time of the episode, learning included
};

using EpisodeProgressFn = std::function<void(const EpisodeStats&)>;

// One greedy evaluation during training.
struct EvaluationStats {
  std::size_t after_episodes = 0;  // training episodes run before it
  EpisodeStats stats;
  bool best_so_far = false;
};
using EvaluationProgressFn = std::function<void(const EvaluationStats&)>;

struct TrainingResult {
  std::vector<EpisodeStats> episodes;
  std::vector<EvaluationStats> evaluations;
  std::optional<std::size_t> best_evaluation;  // index into evaluations, restored when keep_best
  bool stopped_early = false;                  // by patience
};

// Better greedy result: more tasks done, then a completed run, then less energy.
bool better_evaluation(const EpisodeStats& a, const EpisodeStats& b);
// Asked before every episode; true ends the loop early (e.g. after Ctrl-C).
using EpisodeStopFn = std::function<bool()>;

// Runs config.episodes episodes with the policy learning (set_training(true)),
// fewer when should_stop says so; returns the episodes that ran.
std::vector<EpisodeStats> train(const Layout& layout, const std::vector<Task>& tasks,
                                const SimulationConfig& simulation, LearningPolicy& policy,
                                const TrainingConfig& config,
                                const EpisodeProgressFn& progress = {},
                                const EpisodeStopFn& should_stop = {});
// train() with greedy evaluations, early stopping and a curriculum
// (TrainingConfig). should_stop ends it between episodes; the best
// parameters are restored then too.
TrainingResult train_with_evaluations(const Layout& layout, const std::vector<Task>& tasks,
                                      const SimulationConfig& simulation, LearningPolicy& policy,
                                      const TrainingConfig& config, const EpisodeProgressFn& progress = {},
                                      const EvaluationProgressFn& on_evaluation = {},
                                      const EpisodeStopFn& should_stop = {});
// The same, greedy and without learning (set_training(false)); the policy's
// training flag is restored afterwards.
std::vector<EpisodeStats> evaluate(const Layout& layout, const std::vector<Task>& tasks,
                                   const SimulationConfig& simulation, LearningPolicy& policy,
                                   const TrainingConfig& config,
                                   const EpisodeProgressFn& progress = {},
                                   const EpisodeStopFn& should_stop = {});

}  // namespace agvsim
