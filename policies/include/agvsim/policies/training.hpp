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
// Asked before every episode; true ends the loop early (e.g. after Ctrl-C).
using EpisodeStopFn = std::function<bool()>;

// Runs config.episodes episodes with the policy learning (set_training(true)),
// fewer when should_stop says so; returns the episodes that ran.
std::vector<EpisodeStats> train(const Layout& layout, const std::vector<Task>& tasks,
                                const SimulationConfig& simulation, LearningPolicy& policy,
                                const TrainingConfig& config,
                                const EpisodeProgressFn& progress = {},
                                const EpisodeStopFn& should_stop = {});
// The same, greedy and without learning (set_training(false)); the policy's
// training flag is restored afterwards.
std::vector<EpisodeStats> evaluate(const Layout& layout, const std::vector<Task>& tasks,
                                   const SimulationConfig& simulation, LearningPolicy& policy,
                                   const TrainingConfig& config,
                                   const EpisodeProgressFn& progress = {},
                                   const EpisodeStopFn& should_stop = {});

}  // namespace agvsim
