// Episode loop for learning policies (see training.hpp).
#include "agvsim/policies/training.hpp"

namespace agvsim {
namespace {

std::vector<EpisodeStats> run_episodes(const Layout& layout, const std::vector<Task>& tasks,
                                       const SimulationConfig& simulation,
                                       LearningPolicy& policy, const TrainingConfig& config,
                                       const EpisodeProgressFn& progress) {
  std::vector<EpisodeStats> stats;
  stats.reserve(config.episodes);
  for (std::size_t e = 0; e < config.episodes; ++e) {
    SimulationConfig episode_config = simulation;
    episode_config.max_sim_time_s = config.max_sim_time_s;
    episode_config.seed = config.seed + e;
    Simulation sim(layout, tasks, episode_config, policy);
    const RunResult result = sim.run();
    EpisodeStats s;
    s.episode = e;
    s.total_reward = policy.episode_reward();
    s.tasks_completed = result.tasks_completed;
    s.total_energy_j = result.total_energy_j;
    s.makespan_s = result.makespan_s;
    s.status = result.status;
    for (const AgvRecord& agv : result.agvs) s.decisions += agv.decisions;
    s.exploration_rate = policy.exploration_rate();
    if (progress) progress(s);
    stats.push_back(s);
  }
  return stats;
}

}  // namespace

std::vector<EpisodeStats> train(const Layout& layout, const std::vector<Task>& tasks,
                                const SimulationConfig& simulation, LearningPolicy& policy,
                                const TrainingConfig& config, const EpisodeProgressFn& progress) {
  policy.set_training(true);
  return run_episodes(layout, tasks, simulation, policy, config, progress);
}

std::vector<EpisodeStats> evaluate(const Layout& layout, const std::vector<Task>& tasks,
                                   const SimulationConfig& simulation, LearningPolicy& policy,
                                   const TrainingConfig& config,
                                   const EpisodeProgressFn& progress) {
  const bool was_training = policy.training();
  policy.set_training(false);
  auto stats = run_episodes(layout, tasks, simulation, policy, config, progress);
  policy.set_training(was_training);
  return stats;
}

}  // namespace agvsim
