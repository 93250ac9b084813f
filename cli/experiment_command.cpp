// `agvsim experiment`: the paper's comparison (its Section 5) on one
// scenario: every learner is trained and then evaluated greedily, every
// classical policy is run, for each seed; every evaluation goes to `runs`,
// every training episode to `training_episodes`, and a table gives per policy
// the mean and a Student-t 95% confidence interval over the seeds
// (experiment_tables.hpp).
#include "command.hpp"
#include "experiment_tables.hpp"
#include "interrupt_flag.hpp"
#include "learner_training.hpp"
#include "number_checks.hpp"

#include "agvsim/policies/registry.hpp"
#include "agvsim/runner/run_pipeline.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace agvsim::cli {
namespace {

struct ExperimentArguments {
  RunSpec scenario = [] {
    RunSpec spec = default_run_spec();
    spec.max_sim_time_s = kLearnerMaxSimTimeS;  // every policy gets the learners' limit: one scenario
    return spec;
  }();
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

// The paper compares eps-greedy MADDPG at these exploration rates.
constexpr double kPaperEpsilons[] = {0.01, 0.05, 0.1};

std::size_t episodes_for(const ExperimentArguments& args, const PolicyVariant& v) {
  if (!v.learner) return 0;
  return v.policy == "qlearning" ? args.qlearning_episodes : args.episodes;
}

// Every policy of the registry, the learners first (the paper's order), and
// eps-maddpg once per exploration rate of the paper.
std::vector<PolicyVariant> all_variants() {
  std::vector<PolicyVariant> v;
  for (const bool learners : {true, false}) {
    for (const PolicyInfo& p : list_policies()) {
      if (p.learns != learners) continue;
      if (p.name == "eps-maddpg") {
        for (const double epsilon : kPaperEpsilons) {
          v.push_back({fmt::format("eps-maddpg({})", epsilon), std::string(p.name), true, epsilon});
        }
      } else {
        v.push_back({std::string(p.name), std::string(p.name), p.learns, LearnerOptions{}.epsilon});
      }
    }
  }
  return v;
}

// Progress on stderr (stdout keeps the table): one updated line on a
// terminal, a line per finished step otherwise. The ETA weighs the steps
// left by what a step of the same policy has cost so far (a MADDPG episode
// costs many Q-learning ones), and by the mean step before a policy has run.
class ProgressLine {
 public:
  // steps_per_variant[i]: steps of variant i per seed (episodes + the evaluation).
  ProgressLine(std::vector<std::size_t> steps_per_variant, std::size_t seeds)
      : steps_(std::move(steps_per_variant)), seeds_(seeds), spent_s_(steps_.size(), 0.0),
        done_(steps_.size(), 0), started_(std::chrono::steady_clock::now()), last_(started_),
        terminal_(::isatty(2) == 1) {}

  void step(std::size_t variant, const std::string& what, bool finished_a_phase) {
    const auto now = std::chrono::steady_clock::now();
    spent_s_[variant] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
    ++done_[variant];
    const double elapsed_s = std::chrono::duration<double>(now - started_).count();
    const double eta_s = remaining_s();
    const double share = elapsed_s + eta_s > 0.0 ? elapsed_s / (elapsed_s + eta_s) : 1.0;
    const std::string line = fmt::format("[{:>3.0f}%] {} | elapsed {} | ETA {}", 100.0 * share, what,
                                         format_duration(elapsed_s), format_duration(eta_s));
    if (terminal_) {
      fmt::print(stderr, "\r\033[K{}", line);
      if (eta_s <= 0.0) fmt::print(stderr, "\n");
    } else if (finished_a_phase) {
      fmt::print(stderr, "{}\n", line);
    }
    std::fflush(stderr);
  }
  void finish() {
    if (terminal_ && remaining_s() > 0.0) fmt::print(stderr, "\n");
  }

 private:
  double remaining_s() const {
    double spent_s = 0.0;
    std::size_t done = 0;
    for (std::size_t v = 0; v < steps_.size(); ++v) {
      spent_s += spent_s_[v];
      done += done_[v];
    }
    const double mean_step_s = done > 0 ? spent_s / static_cast<double>(done) : 0.0;
    double left_s = 0.0;
    for (std::size_t v = 0; v < steps_.size(); ++v) {
      const std::size_t planned = steps_[v] * seeds_;
      const std::size_t left = planned > done_[v] ? planned - done_[v] : 0;
      const double per_step_s = done_[v] > 0 ? spent_s_[v] / static_cast<double>(done_[v]) : mean_step_s;
      left_s += per_step_s * static_cast<double>(left);
    }
    return left_s;
  }

  std::vector<std::size_t> steps_;
  std::size_t seeds_;
  std::vector<double> spent_s_;
  std::vector<std::size_t> done_;
  std::chrono::steady_clock::time_point started_;
  std::chrono::steady_clock::time_point last_;
  bool terminal_;
};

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

// Planner options that no chosen policy reads would change nothing: refused,
// naming the option and the policies that read it.
void check_planner_options_have_a_reader(const PlannerOptions& options, const std::vector<PolicyVariant>& variants) {
  const auto reader = std::find_if(variants.begin(), variants.end(),
                                   [](const PolicyVariant& v) { return reads_planner_options(v.policy); });
  if (reader != variants.end()) return check_planner_options(reader->policy, options);
  if (!variants.empty()) check_planner_options(variants.front().policy, options);
}

struct ExperimentContext {
  const ExperimentArguments& args;
  ResultStore* store;  // null without --db
  std::optional<std::int64_t> batch;
  const InterruptFlag& interrupt;
  ProgressLine& progress;
};

RunSpec spec_for(const ExperimentContext& c, const PolicyVariant& v, std::uint64_t seed) {
  RunSpec spec = c.args.scenario;
  spec.policy = v.policy;
  spec.seed = seed;
  spec.batch_id = c.batch;
  spec.labels = {{"role", "evaluation"}};
  // The first seed's trace is stored too, so that the report can draw each
  // policy's routes (the paper's Figure 6); later seeds would only add rows.
  spec.store_trace = seed == 1;
  // --time-weight and --plan-budget are eco's: the other policies run as ever.
  if (!reads_planner_options(v.policy)) spec.planner = {};
  if (v.learner) {
    apply_learner_options(c.args.learner, spec.training);
    spec.training.options.epsilon = v.epsilon;
    spec.training.episodes = episodes_for(c.args, v);
  }
  return spec;
}

// One variant and seed: train and evaluate a learner, or run a classical
// policy; stores the evaluation. Nothing when Ctrl-C stopped the training.
std::optional<ExecutedRun> run_variant(const ExperimentContext& c, std::size_t index, const PolicyVariant& v,
                                       std::uint64_t seed, std::size_t& task_count) {
  const ExperimentArguments& args = c.args;
  PreparedRun prepared = prepare(spec_for(c, v, seed));
  task_count = prepared.scenario->tasks.size();
  if (v.learner) {
    const std::size_t episodes = prepared.spec.training.episodes;
    TrainingHooks hooks;
    hooks.on_episode = [&](const EpisodeStats& s) {
      c.progress.step(index,
                      fmt::format("seed {}/{} {} episode {}/{}", seed, args.seeds, v.label, s.episode + 1, episodes),
                      s.episode + 1 == episodes);
    };
    hooks.should_stop = [&c] { return c.interrupt.raised(); };
    if (run_training(prepared, c.store, hooks).interrupted) return std::nullopt;
  }
  ExecutedRun run = execute(prepared, c.store);
  for (const auto& violation : run.violations) {
    fmt::print(stderr, "collision ({} seed {}): {}\n", v.label, seed, violation.what);
  }
  c.progress.step(index, fmt::format("seed {}/{} {} evaluated: {}/{} tasks", seed, args.seeds, v.label,
                                     run.result.tasks_completed, task_count),
                  true);
  return run;
}

int run_experiment(ExperimentArguments args) {
  settle_task_source(args.scenario);
  std::vector<PolicyVariant> variants;
  try {
    RunSpec files = args.scenario;
    files.planner = {};  // checked against the chosen policies below
    const RunScenario scenario = load_run_scenario(files);  // bad files fail before any run
    variants = choose_variants(args.policies, scenario.layout);
    check_planner_options_have_a_reader(args.scenario.planner, variants);
    RunSpec probe = args.scenario;
    apply_learner_options(args.learner, probe.training);  // a bad curriculum fails now, not after a training
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "agvsim: {}\n", e.what());
    return kExitUsage;
  }
  if (variants.empty()) {
    fmt::print(stderr, "agvsim: no policy left to run\n");
    return kExitUsage;
  }
  std::unique_ptr<ResultStore> store;
  std::optional<std::int64_t> batch;
  if (!args.db.empty()) {
    store = std::make_unique<ResultStore>(args.db);
    BatchInfo info;
    info.kind = "experiment";
    info.name = args.scenario.scenario.empty()
                    ? default_scenario_name(args.scenario.layout, args.scenario.orders_per_seed
                                                                      ? std::string("orders-per-seed")
                                                                      : args.scenario.orders.empty()
                                                                            ? args.scenario.tasks
                                                                            : args.scenario.orders)
                    : args.scenario.scenario;
    info.planned_runs = variants.size() * args.seeds;
    batch = store->begin_batch(info);
  }

  std::vector<std::size_t> steps;
  for (const auto& v : variants) steps.push_back(episodes_for(args, v) + 1);
  ProgressLine progress(steps, args.seeds);
  std::vector<PolicyRows> rows;
  for (const auto& v : variants) {
    PolicyRows r;
    // eco(time_weight=100) as the report views name it: a run under other options is another row.
    r.label = v.learner ? v.label : policy_label(v.policy, args.scenario.planner);
    rows.push_back(std::move(r));
  }

  const InterruptFlag interrupt;
  const ExperimentContext context{args, store.get(), batch, interrupt, progress};
  std::size_t task_count = 0;
  for (std::uint64_t seed = 1; seed <= args.seeds && !interrupt.raised(); ++seed) {
    for (std::size_t i = 0; i < variants.size() && !interrupt.raised(); ++i) {
      if (const auto run = run_variant(context, i, variants[i], seed, task_count)) {
        rows[i].add(seed, run->result, task_count, run->bound, run->violations.size());
      }
    }
  }
  progress.finish();
  if (store) store->finish_batch(*batch, interrupt.raised() ? "interrupted" : "completed");
  if (interrupt.raised()) fmt::print("interrupted: the table covers the runs finished so far\n");
  print_table(rows, args.scenario.orders_per_seed ? std::nullopt : std::optional<std::size_t>(task_count));
  print_paired(variants, rows);
  if (store) fmt::print("stored every evaluation run and training episode in {} (batch {})\n", args.db, *batch);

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
  add_planner_options(*cmd, args->scenario);
  cmd->add_option("--scenario", args->scenario.scenario,
                  "Name of the scenario in the store (default: the layout's and the task file's names)");
  cmd->add_option("--seeds", args->seeds, "Seeds 1..N per policy")->check(positive_number())->capture_default_str();
  cmd->add_option("--episodes", args->episodes, "Training episodes per MADDPG learner and seed")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--qlearning-episodes", args->qlearning_episodes,
                  "Training episodes for Q-learning per seed (its episodes are cheap)")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--db", args->db, "SQLite file for runs and training episodes");
  cmd->add_option("--policies", args->policies,
                  fmt::format("Comma-separated subset of {} (eps-maddpg runs all three epsilons of the paper; "
                              "eps-maddpg(0.05) one of them)",
                              policy_names_text()))
      ->delimiter(',');
  cmd->footer("Exit codes: 0 done, 1 bad input or a collision, 2 usage, 130 stopped by Ctrl-C.");
  actions.push_back({cmd, [args] { return run_experiment(*args); }});
}

}  // namespace agvsim::cli
