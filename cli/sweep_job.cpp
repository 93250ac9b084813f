#include "sweep_job.hpp"

#include "learner_training.hpp"
#include "shift_options.hpp"

#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <fmt/format.h>

#include <memory>
#include <stdexcept>

namespace agvsim::cli {
namespace {

inline constexpr double kJoulesPerKwh = 3.6e6;
// A learner's episode limit when the row gives none: `agvsim experiment`'s,
// so that a wandering untrained learner is cut off early.
inline constexpr double kLearnerMaxSimTimeS = 1200.0;
inline constexpr std::size_t kDefaultEpisodes = 4;

}  // namespace

void run_sweep_job(const SweepJob& job, ResultStore& store) {
  const bool learner = is_learning_policy(job.policy);
  Scenario scenario;
  scenario.layout = load_layout(job.layout);
  const bool shift = !job.orders.empty();
  const std::string& tasks_file = shift ? job.orders : job.tasks;
  scenario.tasks = load_tasks(tasks_file, scenario.layout);

  ShiftOptions options;
  options.dispatch = job.dispatcher;
  if (job.params.agvs) options.agvs = *job.params.agvs;
  if (job.params.hours) options.hours = *job.params.hours;
  if (job.params.mtbf_h) options.mtbf_h = *job.params.mtbf_h;
  if (job.params.battery_kwh) options.battery.capacity_j = *job.params.battery_kwh * kJoulesPerKwh;
  SimulationConfig& config = scenario.simulation;
  apply_shift_options(options, shift, job.layout, scenario.layout, scenario.tasks, config);
  const std::string energy = job.params.energy.value_or("paper");
  config.energy.preset = *parse_energy_preset(energy);
  config.seed = job.seed;
  config.max_sim_time_s = job.params.max_sim_time_s.value_or(learner ? kLearnerMaxSimTimeS : config.max_sim_time_s);
  scenario.agents = config.agv_count != 0 ? config.agv_count : fleet_size_for(scenario.tasks);
  const std::string dispatch = !job.dispatcher.empty() ? job.dispatcher : (shift ? "fifo-nearest" : "fixed");
  (void)make_dispatcher(dispatch);  // an unknown name fails before any training

  RunInfo info;
  info.policy = job.policy;
  info.layout = job.layout;
  info.tasks_file = tasks_file;
  info.seed = job.seed;
  info.energy_preset = energy;
  info.scenario = default_scenario_name(job.layout, tasks_file);
  info.scenario_settings = describe_scenario_settings(config, scenario.agents);
  info.params = {{"sweep_job", job.id}, {"dispatch", dispatch}};
  const auto more = run_limit_params(config);
  info.params.insert(info.params.end(), more.begin(), more.end());

  std::unique_ptr<RoutingPolicy> policy;
  if (learner) {
    LearnerOptions learner_options;
    if (job.params.epsilon) learner_options.epsilon = *job.params.epsilon;
    auto trained = make_learning_policy(job.policy, scenario.layout, job.seed, learner_options);
    const std::size_t episodes = job.episodes.value_or(kDefaultEpisodes);
    LearnerRun run;
    run.policy = job.policy;
    run.options = learner_options;
    run.seed = job.seed;
    run.episodes = episodes;
    run.max_sim_time_s = config.max_sim_time_s;
    const TrainingOutcome outcome =
        train_learner(scenario, job.layout, tasks_file, *trained, run, &store, nullptr, EpisodeProgressFn{});
    store.finish_training_run(outcome.training_run, "completed", "");
    trained->set_training(false);  // greedy evaluation
    info.params.emplace_back("episodes", fmt::format("{}", episodes));
    info.params.emplace_back("epsilon", fmt::format("{}", learner_options.epsilon));
    info.params.emplace_back("training_run", fmt::format("{}", outcome.training_run));
    policy = std::move(trained);
  } else {
    if (job.episodes) throw std::invalid_argument(fmt::format("episodes given for {}, which does not learn", job.policy));
    policy = make_policy(job.policy, scenario.layout, job.seed);
  }
  Simulation sim(scenario.layout, scenario.tasks, config, *policy, nullptr, make_dispatcher(dispatch));
  const RunResult result = sim.run();
  // A run cut short is stored against the work it did (runs.energy_ratio).
  const LowerBoundComparison bound =
      compare_with_lower_bound(scenario.layout, scenario.tasks, result, config.motion, EnergyModel(config.energy));
  if (bound.basis == BoundBasis::work_done) info.work_done_lower_bound_j = bound.bound_j;
  store.write_run(info, result, scenario.layout, scenario.tasks);
}

}  // namespace agvsim::cli
