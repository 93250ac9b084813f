// `agvsim experiment`: the paper's comparison (its Section 5) on one
// scenario: every learner is trained and then evaluated greedily, every
// classical policy is run, for each seed; every evaluation goes to `runs`,
// every training episode to `training_episodes`, and a table gives per policy
// the mean and a Student-t 95% confidence interval over the seeds.
#include "command.hpp"
#include "interrupt_flag.hpp"
#include "learner_training.hpp"

#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/reports/summary_stats.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace agvsim::cli {
namespace {

// Per episode and evaluation: about 3x the slowest classical makespan on the
// paper scenario (dstar-lite, 416 s), so a learner that wanders is cut off
// early; MADDPG episodes that run to the limit dominate the cost.
inline constexpr double kExperimentMaxSimTimeS = 1200.0;

ScenarioArguments experiment_scenario() {
  ScenarioArguments s;
  s.max_sim_time_s = kExperimentMaxSimTimeS;
  return s;
}

struct ExperimentArguments {
  ScenarioArguments scenario = experiment_scenario();
  std::size_t seeds = 5;
  // Small enough that the defaults finish in minutes on 2 cores (README).
  std::size_t episodes = 10;
  // A tabular episode costs less than a MADDPG one, so Q-learning gets a budget of its own.
  std::size_t qlearning_episodes = 60;
  LearnerArguments learner = [] {
    LearnerArguments a;
    a.evaluate_every = 2;  // greedy evaluations keep the best parameters (early stopping)
    return a;
  }();
  std::string db;
  std::vector<std::string> policies;  // empty: all
};

struct PolicyVariant {
  std::string label;   // row of the table, e.g. "eps-maddpg(0.05)"
  std::string policy;  // registry name
  bool learner = false;
  LearnerOptions options;
};

std::size_t episodes_for(const ExperimentArguments& args, const PolicyVariant& v) {
  return v.policy == "qlearning" ? args.qlearning_episodes : args.episodes;
}

std::vector<PolicyVariant> all_variants() {
  std::vector<PolicyVariant> v{{"qlearning", "qlearning", true, {}}, {"maddpg", "maddpg", true, {}}};
  for (const double epsilon : {0.01, 0.05, 0.1}) {
    LearnerOptions options;
    options.epsilon = epsilon;
    v.push_back({fmt::format("eps-maddpg({})", epsilon), "eps-maddpg", true, options});
  }
  for (const char* name : {"shortest", "dstar-lite", "reserve"}) v.push_back({name, name, false, {}});
  return v;
}

// What one evaluation run gives the table.
struct Evaluation {
  RunResult result;
  LowerBoundComparison bound;  // a run cut short against the work it did, never below 1
  std::size_t violations = 0;  // found by the independent trace checker
  std::vector<TraceEvent> events;
};

Evaluation evaluate_once(const Scenario& scenario, RoutingPolicy& policy, std::uint64_t seed) {
  SimulationConfig config = scenario.simulation;
  config.seed = seed;
  Simulation sim(scenario.layout, scenario.tasks, config, policy, nullptr, make_dispatcher(scenario.dispatcher));
  TraceRecorder trace;
  sim.add_observer(trace);
  Evaluation e;
  e.result = sim.run();
  e.bound = compare_with_lower_bound(scenario.layout, scenario.tasks, e.result, config.motion,
                                     EnergyModel(config.energy));
  const auto violations = validate(scenario.layout, trace.events);
  for (const auto& v : violations) fmt::print(stderr, "collision ({} seed {}): {}\n", policy.name(), seed, v.what);
  e.violations = violations.size();
  e.events = std::move(trace.events);
  return e;
}

// Progress on stderr (stdout keeps the table): one updated line on a
// terminal, a line per finished step otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(std::size_t total_steps)
      : total_(total_steps), started_(std::chrono::steady_clock::now()), terminal_(::isatty(2) == 1) {}

  void step(const std::string& what, bool finished_a_phase) {
    ++done_;
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    const double eta_s = elapsed_s / static_cast<double>(done_) * static_cast<double>(total_ - done_);
    const std::string line =
        fmt::format("[{:>3.0f}%] {} | elapsed {} | ETA {}", 100.0 * static_cast<double>(done_) /
                                                                 static_cast<double>(total_),
                    what, format_duration(elapsed_s), format_duration(eta_s));
    if (terminal_) {
      fmt::print(stderr, "\r\033[K{}", line);
      if (done_ == total_) fmt::print(stderr, "\n");
    } else if (finished_a_phase) {
      fmt::print(stderr, "{}\n", line);
    }
    std::fflush(stderr);
  }
  void finish() {
    if (terminal_ && done_ != total_) fmt::print(stderr, "\n");
  }

 private:
  std::size_t total_;
  std::size_t done_ = 0;
  std::chrono::steady_clock::time_point started_;
  bool terminal_;
};

struct PolicyRows {
  std::string label;
  std::vector<std::uint64_t> seeds;  // of the runs below, in order
  std::vector<double> energy_kj, energy_per_task_kj, makespan_s, conflicts, tasks, ratio;
  std::size_t completed_runs = 0;
  std::size_t gridlocked_runs = 0;  // not finished: the fleet stood still and was not freed
  std::size_t violations = 0;

  void add(std::uint64_t seed, const RunResult& r, const LowerBoundComparison& bound,
           std::size_t checker_violations) {
    seeds.push_back(seed);
    energy_kj.push_back(r.total_energy_j / 1e3);
    // A run without a finished task has no energy per task; it shows in `tasks`.
    if (r.tasks_completed > 0) {
      energy_per_task_kj.push_back(r.total_energy_j / 1e3 / static_cast<double>(r.tasks_completed));
    }
    makespan_s.push_back(r.makespan_s);
    conflicts.push_back(static_cast<double>(r.conflict_count()));
    tasks.push_back(static_cast<double>(r.tasks_completed));
    if (bound.ratio) ratio.push_back(*bound.ratio);  // runs not comparable stay out of E/LB
    if (r.status == RunStatus::completed) ++completed_runs;
    if (r.status == RunStatus::gridlock) ++gridlocked_runs;
    violations += checker_violations;
  }
};

bool all_equal(const std::vector<double>& values) {
  return std::adjacent_find(values.begin(), values.end(), std::not_equal_to<>()) == values.end();
}

std::string cell(const std::vector<double>& values, int decimals) {
  const SampleSummary s = summarize(values);
  if (s.n == 0) return "-";
  if (s.n < 2) return fmt::format("{:.{}f}", s.mean, decimals);
  // An interval over seeds that changed nothing would claim a precision the runs do not have.
  if (all_equal(values)) return fmt::format("{:.{}f} (every seed)", s.mean, decimals);
  return fmt::format("{:.{}f} +- {:.{}f}", s.mean, decimals, s.ci95_half_width, decimals);
}

void print_table(const std::vector<PolicyRows>& rows, std::size_t task_count) {
  const std::vector<std::string> header{"policy",     "runs",      "completed", "energy kJ", "kJ/task",
                                        "makespan s", "conflicts", "tasks",     "E/LB",      "checker"};
  std::vector<std::vector<std::string>> table{header};
  for (const PolicyRows& r : rows) {
    if (r.energy_kj.empty()) continue;
    table.push_back({r.label, fmt::format("{}", r.energy_kj.size()),
                     fmt::format("{}/{}{}", r.completed_runs, r.energy_kj.size(),
                                 r.gridlocked_runs > 0 ? fmt::format(" ({} gridlock)", r.gridlocked_runs) : ""),
                     cell(r.energy_kj, 1),
                     cell(r.energy_per_task_kj, 2), cell(r.makespan_s, 1), cell(r.conflicts, 1),
                     cell(r.tasks, 1), cell(r.ratio, 3), fmt::format("{}", r.violations)});
  }
  std::vector<std::size_t> widths(header.size(), 0);
  for (const auto& line : table) {
    for (std::size_t c = 0; c < line.size(); ++c) widths[c] = std::max(widths[c], line[c].size());
  }
  fmt::print("\nmean +- 95% confidence half-width (Student t) over seeds; tasks out of {}; "
             "E/LB = energy / lower bound (of the work done for a run cut short; runs not comparable left "
             "out); checker = collisions the trace checker found\n",
             task_count);
  for (std::size_t i = 0; i < table.size(); ++i) {
    std::string text;
    for (std::size_t c = 0; c < table[i].size(); ++c) {
      text += c == 0 ? fmt::format("{:<{}}", table[i][c], widths[c])
                     : fmt::format("  {:>{}}", table[i][c], widths[c]);
    }
    fmt::print("{}\n", text);
    if (i == 0) fmt::print("{}\n", std::string(text.size(), '-'));
  }
}

// A - B on equal seeds, for the runs where both completed every task (a
// run cut short spends less energy for less work: not comparable).
void print_paired(const std::vector<PolicyRows>& rows, std::size_t task_count) {
  const auto find = [&rows](const std::string& label) -> const PolicyRows* {
    for (const PolicyRows& r : rows) {
      if (r.label == label) return &r;
    }
    return nullptr;
  };
  std::vector<std::pair<std::string, std::string>> pairs{{"qlearning", "maddpg"}};
  for (const char* eps : {"eps-maddpg(0.01)", "eps-maddpg(0.05)", "eps-maddpg(0.1)"}) pairs.emplace_back("maddpg", eps);
  for (const char* learner : {"qlearning", "maddpg", "eps-maddpg(0.01)", "eps-maddpg(0.05)", "eps-maddpg(0.1)"}) {
    pairs.emplace_back(learner, "shortest");
    pairs.emplace_back(learner, "reserve");
  }
  std::vector<std::string> lines;
  for (const auto& [a_label, b_label] : pairs) {
    const PolicyRows* a = find(a_label);
    const PolicyRows* b = find(b_label);
    if (a == nullptr || b == nullptr) continue;
    std::vector<double> diff;
    for (std::size_t i = 0; i < a->seeds.size(); ++i) {
      for (std::size_t j = 0; j < b->seeds.size(); ++j) {
        const bool both_done = a->tasks[i] == static_cast<double>(task_count) && b->tasks[j] == static_cast<double>(task_count);
        if (a->seeds[i] == b->seeds[j] && both_done) diff.push_back(a->energy_kj[i] - b->energy_kj[j]);
      }
    }
    if (diff.empty()) continue;
    std::vector<double> sorted = diff;
    std::sort(sorted.begin(), sorted.end());
    const auto distinct = static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    lines.push_back(fmt::format("{:<18} - {:<18} {:>2} seeds  {:>24} kJ  ({} distinct)", a_label, b_label, diff.size(),
                                cell(diff, 1), distinct));
  }
  if (lines.empty()) return;
  fmt::print("\npaired energy differences on equal seeds (runs where both finished every task; mean +- 95% CI)\n");
  for (const std::string& line : lines) fmt::print("{}\n", line);
}

bool names_variant(const std::string& name, const PolicyVariant& v) { return name == v.policy || name == v.label; }

// The variants --policies asks for that this build has (all when empty);
// std::invalid_argument for a name it does not know.
std::vector<PolicyVariant> choose_variants(const std::vector<std::string>& names, const Layout& layout) {
  const auto known = all_variants();
  for (const std::string& name : names) {
    if (std::none_of(known.begin(), known.end(), [&name](const PolicyVariant& v) { return names_variant(name, v); })) {
      std::string labels;
      for (const auto& v : known) labels += (labels.empty() ? "" : ", ") + v.label;
      throw std::invalid_argument(fmt::format("experiment does not know policy '{}' (known: {})", name, labels));
    }
  }
  std::vector<PolicyVariant> chosen;
  for (const PolicyVariant& v : known) {
    const bool wanted = names.empty() || std::any_of(names.begin(), names.end(), [&v](const std::string& name) {
                          return names_variant(name, v);
                        });
    if (!wanted) continue;
    if (v.learner && !learner_available(v.policy, layout)) {
      fmt::print("note: {} is not in this build's policy factory yet; skipped\n", v.label);
      continue;
    }
    chosen.push_back(v);
  }
  return chosen;
}

struct ExperimentContext {
  const ExperimentArguments& args;
  const Scenario& scenario;
  ResultStore* store;  // null without --db
  const InterruptFlag& interrupt;
  ProgressLine& progress;
};

// One variant and seed: train and evaluate a learner, or run a classical
// policy; stores the evaluation. Nothing when Ctrl-C stopped the training.
std::optional<Evaluation> run_variant(const ExperimentContext& c, const PolicyVariant& v, std::uint64_t seed) {
  const ExperimentArguments& args = c.args;
  RunInfo info;
  info.policy = v.policy;
  info.layout = args.scenario.layout;
  info.tasks_file = args.scenario.tasks_file();
  info.seed = seed;
  info.energy_preset = args.scenario.energy;
  info.scenario = default_scenario_name(args.scenario.layout, args.scenario.tasks_file());
  info.scenario_settings = describe_scenario_settings(c.scenario.simulation, c.scenario.agents);
  info.params = {{"role", "evaluation"}, {"seed", fmt::format("{}", seed)}};
  Evaluation evaluation;
  if (v.learner) {
    LearnerRun run;
    apply_learner_options(args.learner, run);
    run.options.epsilon = v.options.epsilon;
    run.policy = v.policy;
    run.seed = seed;
    run.evaluation_seed = seed;  // the evaluation below: early stopping selects on this scenario
    run.episodes = episodes_for(args, v);
    run.max_sim_time_s = args.scenario.max_sim_time_s;
    const std::size_t episodes = run.episodes;
    auto policy = make_learning_policy(v.policy, c.scenario.layout, seed, run.options);
    const auto on_episode = [&](const EpisodeStats& s) {
      c.progress.step(
          fmt::format("seed {}/{} {} episode {}/{}", seed, args.seeds, v.label, s.episode + 1, episodes),
          s.episode + 1 == episodes);
    };
    const TrainingOutcome outcome = train_learner(c.scenario, args.scenario.layout, args.scenario.tasks_file(),
                                                  *policy, run, c.store, &c.interrupt, on_episode);
    if (c.store != nullptr) {
      c.store->finish_training_run(outcome.training_run, outcome.interrupted ? "interrupted" : "completed", "");
    }
    if (outcome.interrupted) return std::nullopt;
    policy->set_training(false);
    evaluation = evaluate_once(c.scenario, *policy, seed);
    info.params.emplace_back("episodes", fmt::format("{}", episodes));
    info.params.emplace_back("epsilon", fmt::format("{}", v.options.epsilon));
    info.params.emplace_back("actions", args.learner.actions);
    info.params.emplace_back("reward", args.learner.reward);
    if (outcome.best_evaluation) {
      info.params.emplace_back("best_after_episodes",
                               fmt::format("{}", outcome.evaluations[*outcome.best_evaluation].after_episodes));
    }
    if (c.store != nullptr) info.params.emplace_back("training_run", fmt::format("{}", outcome.training_run));
  } else {
    auto policy = make_policy(v.policy, c.scenario.layout, seed);
    evaluation = evaluate_once(c.scenario, *policy, seed);
  }
  c.progress.step(fmt::format("seed {}/{} {} evaluated: {}/{} tasks", seed, args.seeds, v.label,
                              evaluation.result.tasks_completed, c.scenario.tasks.size()),
                  true);
  // The first seed's trace is stored too, so that the report can draw each
  // policy's routes (the paper's Figure 6); later seeds would only add rows.
  const bool traced = seed == 1;
  if (evaluation.bound.basis == BoundBasis::work_done) info.work_done_lower_bound_j = evaluation.bound.bound_j;
  if (c.store != nullptr) {
    c.store->write_run(info, evaluation.result, c.scenario.layout, c.scenario.tasks,
                       traced ? &evaluation.events : nullptr);
  }
  return evaluation;
}

int run_experiment(const ExperimentArguments& args) {
  const Scenario scenario = load_scenario(args.scenario);
  std::vector<PolicyVariant> variants;
  try {
    variants = choose_variants(args.policies, scenario.layout);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "agvsim: {}\n", e.what());
    return kExitUsage;
  }
  if (variants.empty()) {
    fmt::print(stderr, "agvsim: no policy left to run\n");
    return kExitUsage;
  }
  try {
    (void)parse_curriculum(args.learner.curriculum);  // a bad one fails now, not after the first training
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "agvsim: {}\n", e.what());
    return kExitUsage;
  }
  std::unique_ptr<ResultStore> store;
  if (!args.db.empty()) store = std::make_unique<ResultStore>(args.db);

  std::size_t steps_per_seed = 0;
  for (const auto& v : variants) steps_per_seed += v.learner ? episodes_for(args, v) + 1 : 1;
  ProgressLine progress(steps_per_seed * args.seeds);
  std::vector<PolicyRows> rows;
  for (const auto& v : variants) rows.push_back({v.label, {}, {}, {}, {}, {}, {}, {}, 0, 0, 0});

  const InterruptFlag interrupt;
  const ExperimentContext context{args, scenario, store.get(), interrupt, progress};
  for (std::uint64_t seed = 1; seed <= args.seeds && !interrupt.raised(); ++seed) {
    for (std::size_t i = 0; i < variants.size() && !interrupt.raised(); ++i) {
      if (const auto evaluation = run_variant(context, variants[i], seed)) {
        rows[i].add(seed, evaluation->result, evaluation->bound, evaluation->violations);
      }
    }
  }
  progress.finish();
  if (interrupt.raised()) fmt::print("interrupted: the table covers the runs finished so far\n");
  print_table(rows, scenario.tasks.size());
  print_paired(rows, scenario.tasks.size());
  if (store) fmt::print("stored every evaluation run and training episode in {}\n", args.db);

  if (interrupt.raised()) return kExitInterrupted;
  const bool any_violation =
      std::any_of(rows.begin(), rows.end(), [](const PolicyRows& r) { return r.violations > 0; });
  return any_violation ? kExitInvalidInput : kExitOk;
}

}  // namespace

void add_experiment_command(CLI::App& app, CommandActions& actions) {
  auto args = std::make_shared<ExperimentArguments>();
  CLI::App* cmd = app.add_subcommand(
      "experiment", "Train and evaluate every learner and run every classical policy over several seeds");
  add_scenario_options(*cmd, args->scenario);
  add_learner_options(*cmd, args->learner);
  cmd->add_option("--seeds", args->seeds, "Seeds 1..N per policy")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "Training episodes per MADDPG learner and seed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--qlearning-episodes", args->qlearning_episodes,
                  "Training episodes for Q-learning per seed (its episodes are cheap)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--db", args->db, "SQLite file for runs and training episodes");
  cmd->add_option("--policies", args->policies,
                  "Comma-separated subset: qlearning, maddpg, eps-maddpg (all three epsilons) or "
                  "eps-maddpg(0.05), shortest, dstar-lite, reserve")
      ->delimiter(',');
  cmd->footer("Exit codes: 0 done, 1 bad input or a collision, 2 usage, 130 stopped by Ctrl-C.");
  actions.push_back({cmd, [args] { return run_experiment(*args); }});
}

}  // namespace agvsim::cli
