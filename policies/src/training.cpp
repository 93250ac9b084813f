// Episode loop for learning policies (see training.hpp).
#include "agvsim/policies/training.hpp"

#include <chrono>

namespace agvsim {
namespace {

std::vector<EpisodeStats> run_episodes(const Layout& layout, const std::vector<Task>& tasks,
                                       const SimulationConfig& simulation,
                                       LearningPolicy& policy, const TrainingConfig& config,
                                       const EpisodeProgressFn& progress,
                                       const EpisodeStopFn& should_stop) {
  const bool training = policy.training();
  std::vector<EpisodeStats> stats;
  stats.reserve(config.episodes);
  for (std::size_t e = 0; e < config.episodes; ++e) {
    if (should_stop && should_stop()) break;
    const auto started = std::chrono::steady_clock::now();
    SimulationConfig episode_config = simulation;
    episode_config.max_sim_time_s = config.max_sim_time_s;
    episode_config.seed = config.seed + e;
    if (training) episode_config.unresolvable_deadlock_retry_s = config.training_deadlock_retry_s;
    Simulation sim(layout, tasks, episode_config, policy);
    const RunResult result = sim.run();
    EpisodeStats s;
    s.episode = e;
    s.total_reward = policy.episode_reward();
    s.tasks_completed = result.tasks_completed;
    s.total_energy_j = result.total_energy_j;
    s.makespan_s = result.makespan_s;
    s.status = result.status;
    for (const AgvRecord& agv : result.agvs) {
      s.decisions += agv.decisions;
      s.collisions += agv.refused_moves + agv.invalid_moves;
    }
    s.conflicts = result.conflict_count();
    s.exploration_rate = policy.exploration_rate();
    s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (progress) progress(s);
    stats.push_back(s);
  }
  return stats;
}

}  // namespace

std::vector<EpisodeStats> train(const Layout& layout, const std::vector<Task>& tasks,
                                const SimulationConfig& simulation, LearningPolicy& policy,
                                const TrainingConfig& config, const EpisodeProgressFn& progress,
                                const EpisodeStopFn& should_stop) {
  policy.set_training(true);
  return run_episodes(layout, tasks, simulation, policy, config, progress, should_stop);
}

std::vector<EpisodeStats> evaluate(const Layout& layout, const std::vector<Task>& tasks,
                                   const SimulationConfig& simulation, LearningPolicy& policy,
                                   const TrainingConfig& config, const EpisodeProgressFn& progress,
                                   const EpisodeStopFn& should_stop) {
  const bool was_training = policy.training();
  policy.set_training(false);
  auto stats = run_episodes(layout, tasks, simulation, policy, config, progress, should_stop);
  policy.set_training(was_training);
  return stats;
}

}  // namespace agvsim
