// Episode loop for learning policies (see training.hpp).
#include "agvsim/policies/training.hpp"

#include "agvsim/core/dispatch.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>

namespace agvsim {
namespace {

EpisodeStats run_episode(const Layout& layout, const std::vector<Task>& tasks, SimulationConfig episode_config,
                         const std::string& dispatcher, LearningPolicy& policy, std::size_t e) {
  const auto started = std::chrono::steady_clock::now();
  episode_config.tight_lower_bound = false;  // an episode's or evaluation's bound is never read
  Simulation sim(layout, tasks, episode_config, policy, nullptr,
                 dispatcher.empty() ? nullptr : make_dispatcher(dispatcher));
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
  return s;
}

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
    SimulationConfig episode_config = simulation;
    episode_config.max_sim_time_s = config.max_sim_time_s;
    episode_config.seed = config.seed + e;
    if (training) episode_config.unresolvable_deadlock_retry_s = config.training_deadlock_retry_s;
    const EpisodeStats s = run_episode(layout, tasks, episode_config, config.dispatcher, policy, e);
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

bool better_evaluation(const EpisodeStats& a, const EpisodeStats& b) {
  if (a.tasks_completed != b.tasks_completed) return a.tasks_completed > b.tasks_completed;
  const bool a_done = a.status == RunStatus::completed, b_done = b.status == RunStatus::completed;
  if (a_done != b_done) return a_done;
  return a.total_energy_j < b.total_energy_j;
}

TrainingResult train_with_evaluations(const Layout& layout, const std::vector<Task>& tasks,
                                      const SimulationConfig& simulation, LearningPolicy& policy,
                                      const TrainingConfig& config, const EpisodeProgressFn& progress,
                                      const EvaluationProgressFn& on_evaluation, const EpisodeStopFn& should_stop) {
  TrainingResult out;
  std::string best_parameters;
  std::size_t since_best = 0;
  const auto evaluate_now = [&](std::size_t after) {
    SimulationConfig c = simulation;
    c.max_sim_time_s = config.max_sim_time_s;
    c.seed = config.evaluation_seed;
    policy.set_training(false);
    EvaluationStats ev{after, run_episode(layout, tasks, c, config.dispatcher, policy, after), false};
    policy.set_training(true);
    const bool best = !out.best_evaluation || better_evaluation(ev.stats, out.evaluations[*out.best_evaluation].stats);
    ev.best_so_far = best;
    out.evaluations.push_back(ev);
    if (best) {
      out.best_evaluation = out.evaluations.size() - 1;
      since_best = 0;
      if (config.keep_best) {
        std::ostringstream saved;
        policy.save(saved);
        best_parameters = saved.str();
      }
    } else {
      ++since_best;
    }
    if (on_evaluation) on_evaluation(ev);
  };

  // The tasks of episode e: the curriculum's stage, else all of them.
  std::vector<std::vector<Task>> stage_tasks;
  std::vector<std::size_t> stage_end;  // first episode after each stage
  std::size_t end = 0;
  for (const TrainingConfig::Stage& stage : config.curriculum) {
    const std::size_t n = std::min(stage.tasks, tasks.size());
    stage_tasks.emplace_back(tasks.begin(), tasks.begin() + static_cast<std::ptrdiff_t>(n));
    end += stage.episodes;
    stage_end.push_back(end);
  }

  policy.set_training(true);
  if (config.evaluate_every > 0 && (!should_stop || !should_stop())) evaluate_now(0);
  for (std::size_t e = 0; e < config.episodes; ++e) {
    if (should_stop && should_stop()) break;
    const auto stage = std::upper_bound(stage_end.begin(), stage_end.end(), e) - stage_end.begin();
    const bool staged = static_cast<std::size_t>(stage) < stage_tasks.size();
    const std::vector<Task>& episode_tasks = staged ? stage_tasks[static_cast<std::size_t>(stage)] : tasks;
    SimulationConfig c = simulation;
    c.max_sim_time_s = config.max_sim_time_s;
    c.seed = config.seed + e;
    c.unresolvable_deadlock_retry_s = config.training_deadlock_retry_s;
    if (staged && simulation.agv_count == 0) c.agv_count = fleet_size_for(episode_tasks);
    const EpisodeStats s = run_episode(layout, episode_tasks, c, config.dispatcher, policy, e);
    out.episodes.push_back(s);
    if (progress) progress(s);
    const bool last = e + 1 == config.episodes;
    if (config.evaluate_every > 0 && ((e + 1) % config.evaluate_every == 0 || last)) {
      evaluate_now(e + 1);
      if (config.patience > 0 && since_best >= config.patience) {
        out.stopped_early = !last;
        break;
      }
    }
  }
  if (config.keep_best && !best_parameters.empty()) {
    std::istringstream saved(best_parameters);
    policy.load(saved);
  }
  return out;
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
