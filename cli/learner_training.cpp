#include "learner_training.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/io/task_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace agvsim::cli {

void add_scenario_options(CLI::App& command, ScenarioArguments& args) {
  command.add_option("--layout", args.layout, "Layout folder or MovingAI .map")->capture_default_str();
  command.add_option("--tasks", args.tasks, "tasks.csv")->capture_default_str();
  command.add_option("--energy", args.energy, "Energy model")
      ->check(CLI::IsMember({"paper", "physical"}))
      ->capture_default_str();
  command.add_option("--max-sim-time", args.max_sim_time_s, "Simulated-time limit per episode, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

Scenario load_scenario(const ScenarioArguments& args) {
  Scenario s;
  s.layout = load_layout(args.layout);
  s.tasks = load_tasks(args.tasks, s.layout);
  s.simulation.energy.preset = *parse_energy_preset(args.energy);
  s.simulation.max_sim_time_s = args.max_sim_time_s;
  s.agents = fleet_size_for(s.tasks);
  return s;
}

TrainingEpisodeRow to_training_row(const EpisodeStats& stats) {
  TrainingEpisodeRow row;
  row.episode = stats.episode;
  row.reward = stats.total_reward;
  row.energy_j = stats.total_energy_j;
  row.makespan_s = stats.makespan_s;
  row.tasks_completed = stats.tasks_completed;
  row.conflicts = stats.conflicts;
  row.collisions = stats.collisions;
  row.epsilon = stats.exploration_rate;
  row.status = std::string(to_string(stats.status));
  row.wall_s = stats.wall_s;
  return row;
}

TrainingOutcome train_learner(const Scenario& scenario, const std::string& layout_path,
                              const std::string& tasks_path, LearningPolicy& policy, const LearnerRun& run,
                              ResultStore* store, const InterruptFlag* interrupt,
                              const EpisodeProgressFn& progress) {
  TrainingOutcome outcome;
  if (store != nullptr) {
    TrainingRunInfo info;
    info.policy = run.policy;
    info.seed = run.seed;
    info.episodes = run.episodes;
    info.epsilon = run.options.epsilon;
    info.layout = layout_path;
    info.tasks_file = tasks_path;
    outcome.training_run = store->begin_training_run(info);
  }
  TrainingConfig config;
  config.episodes = run.episodes;
  config.seed = run.seed;
  config.max_sim_time_s = run.max_sim_time_s;
  const auto on_episode = [&](const EpisodeStats& stats) {
    // Written before anything else sees the episode, so Ctrl-C right after keeps it.
    if (store != nullptr) store->write_training_episode(outcome.training_run, to_training_row(stats));
    if (progress) progress(stats);
  };
  const auto should_stop = [interrupt] { return interrupt != nullptr && interrupt->raised(); };
  outcome.episodes = train(scenario.layout, scenario.tasks, scenario.simulation, policy, config, on_episode,
                           should_stop);
  outcome.interrupted = outcome.episodes.size() < run.episodes;
  return outcome;
}

void save_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                const LearningPolicy& policy) {
  std::ostringstream payload;
  policy.save(payload);
  ModelHeader header;
  header.policy = policy_name;
  header.layout_fingerprint = layout_fingerprint(layout);
  header.agents = policy.agent_count();
  write_model_file(path, header, payload.str());
}

void load_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                std::size_t agents, LearningPolicy& policy) {
  const ModelFile model = read_model_file(path);
  check_model_fits(model, path, policy_name, layout, agents);
  std::istringstream payload(model.payload);
  try {
    policy.load(payload);
  } catch (const std::exception& e) {
    throw InputError(path, 0, fmt::format("the {} parameters cannot be read: {}", policy_name, e.what()));
  }
  if (policy.agent_count() != agents) {
    throw InputError(path, 0, fmt::format("the header says {} AGVs but the parameters are for {}", agents,
                                          policy.agent_count()));
  }
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto total = static_cast<long long>(std::llround(seconds));
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

bool learner_available(const std::string& name, const Layout& layout) {
  try {
    (void)make_learning_policy(name, layout, 1);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

}  // namespace agvsim::cli
