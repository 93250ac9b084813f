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
  auto* tasks = command.add_option("--tasks", args.tasks, "tasks.csv")->capture_default_str();
  command.add_option("--orders", args.orders, "A shift's orders instead of --tasks (see `simulate --orders`)")
      ->excludes(tasks);
  add_shift_options(command, args.shift);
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
  const bool shift = !args.orders.empty();
  s.tasks = load_task_file(args.tasks_file(), s.layout, args.shift.agvs);
  apply_shift_options(args.shift, shift, args.layout, s.layout, s.tasks, s.simulation);
  s.dispatcher = !args.shift.dispatch.empty() ? args.shift.dispatch : (shift ? "fifo-nearest" : "fixed");
  s.simulation.energy.preset = *parse_energy_preset(args.energy);
  s.simulation.max_sim_time_s = args.max_sim_time_s;
  s.agents = s.simulation.agv_count != 0 ? s.simulation.agv_count : fleet_size_for(s.tasks);
  return s;
}

std::vector<Task> load_task_file(const std::string& path, const Layout& layout, std::size_t max_tasks) {
  if (path.ends_with(".scen")) return load_movingai_scen(path, layout, max_tasks);
  return load_tasks(path, layout);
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
                              const EpisodeProgressFn& progress, const EvaluationProgressFn& shown) {
  TrainingOutcome outcome;
  if (store != nullptr) {
    TrainingRunInfo info;
    info.policy = run.policy;
    info.seed = run.seed;
    info.episodes = run.episodes;
    info.epsilon = run.options.epsilon;
    info.layout = layout_path;
    info.tasks_file = tasks_path;
    info.actions = std::string(to_string(run.options.actions));
    info.reward_kind = std::string(to_string(run.options.reward));
    outcome.training_run = store->begin_training_run(info);
  }
  TrainingConfig config;
  config.episodes = run.episodes;
  config.seed = run.seed;
  config.max_sim_time_s = run.max_sim_time_s;
  config.dispatcher = scenario.dispatcher;
  config.evaluate_every = run.evaluate_every;
  config.patience = run.patience;
  config.evaluation_seed = run.evaluation_seed;
  config.curriculum = run.curriculum;
  const auto on_episode = [&](const EpisodeStats& stats) {
    // Written before anything else sees the episode, so Ctrl-C right after keeps it.
    if (store != nullptr) store->write_training_episode(outcome.training_run, to_training_row(stats));
    if (progress) progress(stats);
  };
  const auto on_evaluation = [&](const EvaluationStats& e) {
    if (shown) shown(e);
    if (store == nullptr) return;
    TrainingEvaluationRow row;
    row.after_episodes = e.after_episodes;
    row.tasks_completed = e.stats.tasks_completed;
    row.energy_j = e.stats.total_energy_j;
    row.makespan_s = e.stats.makespan_s;
    row.conflicts = e.stats.conflicts;
    row.collisions = e.stats.collisions;
    row.reward = e.stats.total_reward;
    row.status = std::string(to_string(e.stats.status));
    row.wall_s = e.stats.wall_s;
    row.best = e.best_so_far;
    store->write_training_evaluation(outcome.training_run, row);
  };
  const auto should_stop = [interrupt] { return interrupt != nullptr && interrupt->raised(); };
  TrainingResult result = train_with_evaluations(scenario.layout, scenario.tasks, scenario.simulation, policy, config,
                                                 on_episode, on_evaluation, should_stop);
  outcome.episodes = std::move(result.episodes);
  outcome.evaluations = std::move(result.evaluations);
  outcome.best_evaluation = result.best_evaluation;
  outcome.interrupted = !result.stopped_early && outcome.episodes.size() < run.episodes;
  if (store != nullptr && outcome.best_evaluation) {
    store->set_training_best(outcome.training_run, outcome.evaluations[*outcome.best_evaluation].after_episodes);
  }
  return outcome;
}

void save_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                const LearningPolicy& policy) {
  std::ostringstream payload;
  policy.save(payload);
  ModelHeader header;
  header.policy = policy_name;
  header.layout_fingerprint = policy.portable() ? 0 : layout_fingerprint(layout);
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
  if (!policy.portable() && policy.agent_count() != agents) {
    throw InputError(path, 0, fmt::format("the header says {} AGVs but the parameters are for {}", agents,
                                          policy.agent_count()));
  }
}

std::unique_ptr<LearningPolicy> load_learner(const std::string& path, const std::string& policy_name,
                                             const Layout& layout, std::size_t agents, std::uint64_t seed) {
  const ModelFile model = read_model_file(path);
  // The payload's first words say which kind of learner wrote it.
  std::istringstream head(model.payload);
  std::string magic;
  int version = 0, shared = 0;
  head >> magic >> version >> shared;
  LearnerOptions options;
  const bool route = magic.rfind("agvsim-route-", 0) == 0;
  options.actions = route ? LearnerActions::route : LearnerActions::paper;
  if (route) options.share_parameters = shared != 0;
  auto policy = make_learning_policy(policy_name, layout, seed, options);
  load_model(path, policy_name, layout, agents, *policy);
  policy->set_training(false);
  return policy;
}

std::vector<TrainingConfig::Stage> parse_curriculum(const std::string& text) {
  std::vector<TrainingConfig::Stage> stages;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    TrainingConfig::Stage stage;
    char colon = 0;
    std::istringstream one(item);
    if (!(one >> stage.tasks >> colon >> stage.episodes) || colon != ':' || stage.tasks == 0 || !(one >> std::ws).eof()) {
      throw std::invalid_argument(fmt::format("--curriculum: '{}' is not TASKS:EPISODES (e.g. 5:20,10:20)", item));
    }
    stages.push_back(stage);
  }
  return stages;
}

void add_learner_options(CLI::App& command, LearnerArguments& args) {
  command.add_option("--actions", args.actions, "Learner actions: route (route-level, masked) or paper (five motions)")
      ->check(CLI::IsMember({"route", "paper"}))
      ->capture_default_str();
  command.add_option("--reward", args.reward, "Route-level reward: energy (joules, semi-MDP) or paper (Eq. 4)")
      ->check(CLI::IsMember({"energy", "paper"}))
      ->capture_default_str();
  command.add_flag("!--no-mask", args.mask, "Ablation: do not mask impossible or refused actions");
  command.add_flag("!--no-prior", args.prior, "Ablation: no planner prior under the learnt values");
  command.add_flag("!--no-sharing", args.sharing, "Ablation: one table / network per AGV instead of one for the fleet");
  command.add_option("--evaluate-every", args.evaluate_every,
                     "Greedy evaluation every N training episodes (and before the first); the best one's "
                     "parameters are kept (0: none)")
      ->capture_default_str();
  command.add_option("--patience", args.patience, "Stop after N greedy evaluations without improvement (0: never)")
      ->capture_default_str();
  command.add_option("--curriculum", args.curriculum,
                     "Stages TASKS:EPISODES,... on the first TASKS tasks (e.g. 5:10,10:10,20:10), then all tasks");
}

void apply_learner_options(const LearnerArguments& args, LearnerRun& run) {
  run.options.actions = *parse_learner_actions(args.actions);
  run.options.reward = *parse_reward_kind(args.reward);
  run.options.mask_actions = args.mask;
  run.options.use_prior = args.prior;
  if (!args.sharing) run.options.share_parameters = false;
  run.evaluate_every = args.evaluate_every;
  run.patience = args.patience;
  run.curriculum = parse_curriculum(args.curriculum);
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
