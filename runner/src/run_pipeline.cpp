#include "agvsim/runner/run_pipeline.hpp"

#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/order_stream.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/lorr_io.hpp"
#include "agvsim/io/zones_io.hpp"
#include "agvsim/policies/learning/kernels.hpp"
#include "agvsim/runner/model_files.hpp"
#include "agvsim/runner/shift_settings.hpp"

#include <fmt/format.h>

#include <optional>
#include <stdexcept>
#include <utility>

namespace agvsim {
namespace {

// The generator's settings without the seed: what the seeds of one
// generated shift have in common (scenario_fingerprint's tasks_generator).
std::string generator_description(const OrdersPerSeed& orders) {
  const OrderStreamConfig defaults;
  return fmt::format("orders rate_per_hour={} hours={} mix={}:{}:{} profile={} amplitude={} due_after_s={}",
                     orders.rate_per_hour, orders.hours, defaults.mix[0], defaults.mix[1], defaults.mix[2],
                     to_string(defaults.profile), defaults.profile_amplitude,
                     defaults.due_after_s ? fmt::format("{}", *defaults.due_after_s) : std::string("none"));
}

std::vector<Task> load_or_generate_tasks(const RunSpec& spec, const Layout& layout) {
  if (spec.orders_per_seed) {
    OrderStreamConfig stream;
    stream.rate_per_hour = spec.orders_per_seed->rate_per_hour;
    stream.hours = spec.orders_per_seed->hours;
    stream.seed = spec.seed;
    return generate_orders(layout, stream);
  }
  return load_task_file(spec.orders.empty() ? spec.tasks : spec.orders, layout, spec.shift.agvs);
}

std::string tasks_source(const RunSpec& spec) {
  if (spec.orders_per_seed) {
    return fmt::format("orders-per-seed:{}:{}", spec.orders_per_seed->rate_per_hour, spec.orders_per_seed->hours);
  }
  return spec.orders.empty() ? spec.tasks : spec.orders;
}

void check_spec(const RunSpec& spec) {
  const PolicyInfo* policy = find_policy(spec.policy);
  if (policy == nullptr) {
    throw std::invalid_argument(fmt::format("unknown policy '{}' (known: {})", spec.policy, policy_names_text()));
  }
  if (!spec.model.empty() && !policy->learns) {
    throw std::invalid_argument(
        fmt::format("a model file needs a learning policy, not '{}'", spec.policy));
  }
  if (!spec.model.empty() && spec.training.episodes > 0) {
    throw std::invalid_argument("a model file is evaluated as it is: give either the model or training episodes");
  }
  if (!policy->learns && spec.training.episodes > 0) {
    throw std::invalid_argument(fmt::format("training episodes given for {}, which does not learn", spec.policy));
  }
  check_planner_options(spec.policy, spec.planner);
  if (!parse_energy_preset(spec.energy)) {
    throw std::invalid_argument(fmt::format("unknown energy model '{}' (known: paper, physical)", spec.energy));
  }
  if (!spec.motion.empty() && spec.motion != "paper" && spec.motion != "grid") {
    throw std::invalid_argument(fmt::format("unknown motion preset '{}' (known: paper, grid)", spec.motion));
  }
  if (spec.shift.battery.low_soc >= spec.shift.battery.target_soc) {
    throw std::invalid_argument(fmt::format("low SoC {} must be below target SoC {}: a charge would never end above it",
                                            spec.shift.battery.low_soc, spec.shift.battery.target_soc));
  }
  const int sources = int{!spec.tasks.empty()} + int{!spec.orders.empty()} + int{spec.orders_per_seed.has_value()};
  if (sources != 1) {
    throw std::invalid_argument("give exactly one of tasks, orders and orders per seed");
  }
  if (spec.orders_per_seed && !(spec.orders_per_seed->rate_per_hour > 0.0 && spec.orders_per_seed->hours > 0.0)) {
    throw std::invalid_argument("orders per seed: the rate and the hours must be positive");
  }
}

// Every run_params row the pipeline writes, in one place, so that a sweep
// row and the simulate command of the same settings store the same rows.
KeyValues describe_run(const RunSpec& spec, const RunScenario& scenario) {
  KeyValues params{{"energy", spec.energy}, {"dispatch", scenario.dispatcher}};
  for (auto& p : run_limit_params(scenario.config)) params.push_back(std::move(p));
  params.emplace_back("seed_changes", seed_changes(spec));
  if (spec.orders_per_seed) params.emplace_back("orders_per_seed", tasks_source(spec));
  if (!spec.model.empty()) params.emplace_back("model", spec.model);
  if (is_learning_policy(spec.policy)) {
    const LearnerOptions& o = spec.training.options;
    params.emplace_back("episodes", fmt::format("{}", spec.training.episodes));
    params.emplace_back("epsilon", fmt::format("{}", o.epsilon));
    params.emplace_back("actions", std::string(to_string(o.actions)));
    params.emplace_back("reward", std::string(to_string(o.reward)));
  }
  if (spec.policy.find("maddpg") != std::string::npos) {
    // The kernels differ per x86-64 level in speed and in the last bits of
    // their sums, so which one trained or ran a network is part of the run.
    params.emplace_back("kernel_isa", learning::kernels::selected().name);
  }
  for (auto& p : planner_option_params(spec.policy, spec.planner)) params.push_back(std::move(p));
  if (is_lorr_problem_path(spec.orders) || is_lorr_problem_path(spec.tasks)) {
    params.emplace_back("lorr_dropped_errands", fmt::format("{}", scenario.dropped_errands));
  }
  for (const auto& label : spec.labels) params.push_back(label);
  return params;
}

// The LoRR problem the spec's orders (or tasks) name, or empty.
std::string lorr_problem_path(const RunSpec& spec) {
  if (is_lorr_problem_path(spec.orders)) return spec.orders;
  return is_lorr_problem_path(spec.tasks) ? spec.tasks : std::string();
}

// A MovingAI agent starts at its start cell. On a map without park spots the
// engine does so anyway (home_nodes_for); with parks from a sidecar kinds
// file it would start the fleet there, so the start cells are given.
void start_at_scen_cells(const RunSpec& spec, const RunScenario& s, SimulationConfig& config) {
  const std::string& file = spec.orders.empty() ? spec.tasks : spec.orders;
  if (!file.ends_with(".scen") || s.layout.nodes_of_kind(NodeKind::park).empty()) return;
  const std::size_t fleet = config.agv_count != 0 ? config.agv_count : fleet_size_for(s.tasks);
  config.start_nodes.clear();
  for (std::size_t i = 0; i < fleet && i < s.tasks.size(); ++i) config.start_nodes.push_back(s.tasks[i].load_nodes.front());
}

// Whether the run drives with grid_unit_time_motion: --motion grid, or a
// LoRR problem unless --motion paper says otherwise.
bool grid_motion(const RunSpec& spec) {
  return spec.motion.empty() ? !lorr_problem_path(spec).empty() : spec.motion == "grid";
}

// A LoRR instance: its team at its agent cells, and
// (as a shift) LoRR's simulationTime in time steps, 5000 as the start kit's
// default, unless --hours or --max-sim-time say otherwise.
void apply_lorr_problem(const LorrProblem& problem, const RunSpec& spec, SimulationConfig& config) {
  config.agv_count = problem.team_size;
  config.start_nodes = problem.starts;
  if (is_shift(spec) && spec.shift.hours <= 0.0) config.shift_s = spec.max_sim_time_s.value_or(kLorrDefaultSteps);
}

// 64-bit FNV-1a of the start nodes: they are part of the scenario (the
// fingerprint covers layout and tasks, not where the fleet starts).
std::string start_nodes_digest(const std::vector<NodeIndex>& nodes) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const NodeIndex n : nodes) {
    hash ^= n;
    hash *= 1099511628211ULL;
  }
  return fmt::format("{} nodes fnv1a {:016x}", nodes.size(), hash);
}

// The same for the traffic zones: ids, rules and members change the runs.
std::string zones_digest(const std::vector<TrafficZone>& zones) {
  std::uint64_t hash = 14695981039346656037ULL;
  const auto mix = [&hash](std::uint64_t value) {
    hash ^= value;
    hash *= 1099511628211ULL;
  };
  for (const TrafficZone& zone : zones) {
    for (const char c : zone.id) mix(static_cast<unsigned char>(c));
    mix(static_cast<std::uint64_t>(zone.rule));
    for (const NodeIndex n : zone.nodes) mix(n);
    mix(kNoNode);
    for (const AisleIndex a : zone.aisles) mix(a);
    mix(kNoAisle);
  }
  return fmt::format("{} zones fnv1a {:016x}", zones.size(), hash);
}

}  // namespace

RunScenario load_run_scenario(const RunSpec& spec) {
  check_spec(spec);
  RunScenario s;
  std::optional<LorrProblem> lorr;
  if (const std::string problem = lorr_problem_path(spec); !problem.empty()) {
    lorr = load_lorr_problem(problem, spec.shift.agvs);
    s.layout = std::move(lorr->layout);
    s.tasks = std::move(lorr->tasks);
    s.layout_path = lorr->map_file;
    s.dropped_errands = lorr->dropped_errands;
  } else {
    s.layout = load_layout_with_zones(spec.layout, s.config.zones);
    s.tasks = load_or_generate_tasks(spec, s.layout);
    s.layout_path = spec.layout;
  }
  const bool shift = is_shift(spec);
  ShiftSpec shift_settings = spec.shift;
  // A generated shift lasts what it was generated for, not its last release
  // rounded up to the hour (the rule for an orders file).
  if (spec.orders_per_seed && shift_settings.hours <= 0.0) shift_settings.hours = spec.orders_per_seed->hours;
  apply_shift_spec(shift_settings, shift, s.layout_path, s.layout, s.tasks, s.config);
  if (lorr) {
    apply_lorr_problem(*lorr, spec, s.config);
  } else {
    start_at_scen_cells(spec, s, s.config);
  }
  if (grid_motion(spec)) s.config.motion = grid_unit_time_motion();
  s.dispatcher = !spec.shift.dispatch.empty() ? spec.shift.dispatch : (shift ? "fifo-nearest" : "fixed");
  (void)make_dispatcher(s.dispatcher);  // an unknown name fails before any training
  s.config.energy.preset = *parse_energy_preset(spec.energy);
  s.config.seed = spec.seed;
  s.config.max_sim_time_s = default_max_sim_time_s(spec);
  s.config.max_wall_time_s = spec.max_wall_time_s;
  s.agents = s.config.agv_count != 0 ? s.config.agv_count : fleet_size_for(s.tasks);
  return s;
}

PreparedRun prepare(const RunSpec& spec) {
  PreparedRun p;
  p.spec = spec;
  p.scenario = std::make_unique<const RunScenario>(load_run_scenario(spec));
  const RunScenario& s = *p.scenario;
  if (!spec.model.empty()) {
    auto learner = load_learner(spec.model, spec.policy, s.layout, s.agents, spec.seed);
    p.learner = learner.get();
    p.policy = std::move(learner);
  } else if (is_learning_policy(spec.policy)) {
    auto learner = make_learning_policy(spec.policy, s.layout, spec.seed, spec.training.options);
    learner->set_training(false);  // greedy until run_training trains it
    p.learner = learner.get();
    p.policy = std::move(learner);
  } else {
    p.policy =
        make_policy(spec.policy, s.layout, spec.seed, with_planner_options(spec.training.options, spec.planner));
  }
  RunInfo& info = p.info;
  info.policy = spec.policy;
  info.layout = s.layout_path;
  info.tasks_file = tasks_source(spec);
  info.seed = spec.seed;
  info.energy_preset = spec.energy;
  // A generated shift's source is no file name: its "0.25" is not an extension.
  const std::string default_name = spec.orders_per_seed
                                       ? default_scenario_name(s.layout_path, "") + "/" + info.tasks_file
                                       : default_scenario_name(s.layout_path, info.tasks_file);
  info.scenario = spec.scenario.empty() ? default_name : spec.scenario;
  info.scenario_settings = describe_scenario_settings(s.config, s.agents);
  if (!s.config.start_nodes.empty()) info.scenario_settings.emplace_back("start_nodes", start_nodes_digest(s.config.start_nodes));
  if (!s.config.zones.empty()) info.scenario_settings.emplace_back("traffic_zones", zones_digest(s.config.zones));
  if (grid_motion(spec)) {  // the name LoRR runs have always stored, so they keep pooling
    info.scenario_settings.emplace_back("motion", "grid-unit-time");
  }
  if (spec.orders_per_seed) info.tasks_generator = generator_description(*spec.orders_per_seed);
  info.params = describe_run(spec, s);
  info.batch_id = spec.batch_id;
  return p;
}

TrainingOutcome train_learner(const RunScenario& scenario, const RunSpec& spec, LearningPolicy& learner,
                              ResultStore* store, const TrainingHooks& hooks) {
  TrainingOutcome outcome;
  const LearnerTraining& t = spec.training;
  if (store != nullptr) {
    TrainingRunInfo info;
    info.policy = spec.policy;
    info.seed = spec.seed;
    info.episodes = t.episodes;
    info.epsilon = t.options.epsilon;
    info.layout = spec.layout;
    info.tasks_file = tasks_source(spec);
    info.actions = std::string(to_string(t.options.actions));
    info.reward_kind = std::string(to_string(t.options.reward));
    outcome.training_run = store->begin_training_run(info);
  }
  TrainingConfig config;
  config.episodes = t.episodes;
  config.seed = spec.seed;
  config.max_sim_time_s = scenario.config.max_sim_time_s;
  config.dispatcher = scenario.dispatcher;
  config.evaluate_every = t.evaluate_every;
  config.patience = t.patience;
  config.evaluation_seed = spec.seed;  // early stopping selects on the run's own scenario
  config.curriculum = t.curriculum;
  const auto on_episode = [&](const EpisodeStats& stats) {
    // Written before anything else sees the episode, so Ctrl-C right after keeps it.
    if (store != nullptr) store->write_training_episode(outcome.training_run, to_training_row(stats));
    if (hooks.on_episode) hooks.on_episode(stats);
  };
  const auto on_evaluation = [&](const EvaluationStats& e) {
    if (hooks.on_evaluation) hooks.on_evaluation(e);
    if (store != nullptr) store->write_training_evaluation(outcome.training_run, to_evaluation_row(e));
  };
  TrainingResult result = train_with_evaluations(scenario.layout, scenario.tasks, scenario.config, learner, config,
                                                 on_episode, on_evaluation, hooks.should_stop);
  outcome.episodes = std::move(result.episodes);
  outcome.evaluations = std::move(result.evaluations);
  outcome.best_evaluation = result.best_evaluation;
  outcome.interrupted = !result.stopped_early && outcome.episodes.size() < t.episodes;
  if (store != nullptr && outcome.best_evaluation) {
    store->set_training_best(outcome.training_run, outcome.evaluations[*outcome.best_evaluation].after_episodes);
  }
  return outcome;
}

TrainingOutcome run_training(PreparedRun& prepared, ResultStore* store, const TrainingHooks& hooks) {
  if (prepared.learner == nullptr || prepared.spec.training.episodes == 0 || !prepared.spec.model.empty()) return {};
  TrainingOutcome outcome = train_learner(*prepared.scenario, prepared.spec, *prepared.learner, store, hooks);
  if (store != nullptr) {
    store->finish_training_run(outcome.training_run, outcome.interrupted ? "interrupted" : "completed", "");
    prepared.info.params.emplace_back("training_run", fmt::format("{}", outcome.training_run));
  }
  if (outcome.best_evaluation) {
    prepared.info.params.emplace_back(
        "best_after_episodes", fmt::format("{}", outcome.evaluations[*outcome.best_evaluation].after_episodes));
  }
  prepared.learner->set_training(false);  // the evaluation run is greedy
  return outcome;
}

ExecutedRun execute(PreparedRun& prepared, ResultStore* store, const std::vector<SimulationObserver*>& observers) {
  const RunScenario& s = *prepared.scenario;
  Simulation sim(s.layout, s.tasks, s.config, *prepared.policy, nullptr, make_dispatcher(s.dispatcher));
  TraceRecorder trace;
  if (prepared.spec.store_trace) sim.add_observer(trace);
  // The checker reads the events as they come, so a checked run records no trace.
  std::optional<TraceChecker> checker;
  if (prepared.spec.check) sim.add_observer(checker.emplace(s.layout, s.config.zones));
  for (SimulationObserver* observer : observers) sim.add_observer(*observer);
  ExecutedRun run;
  run.result = sim.run();
  run.bound = compare_with_lower_bound(s.layout, s.tasks, run.result, s.config.motion, EnergyModel(s.config.energy));
  if (checker) {
    run.violations = checker->finish();
    run.checked_events = checker->events_seen();
  }
  run.events = std::move(trace.events);
  if (store != nullptr) {
    RunInfo info = prepared.info;
    if (run.bound.basis == BoundBasis::work_done) info.work_done_lower_bound_j = run.bound.bound_j;
    info.params.emplace_back("checked", prepared.spec.check ? fmt::format("{} violations", run.violations.size())
                                                            : std::string("no"));
    run.run_id = store->write_run(info, run.result, s.layout, s.tasks, prepared.spec.store_trace ? &run.events : nullptr);
  }
  return run;
}

bool finished(const ExecutedRun& run) {
  const bool done = run.result.status == RunStatus::completed || run.result.status == RunStatus::shift_end;
  return done && run.violations.empty();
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

TrainingEvaluationRow to_evaluation_row(const EvaluationStats& e) {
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
  return row;
}

}  // namespace agvsim
