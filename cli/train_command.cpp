// `agvsim train`: trains one learning policy on a layout and its tasks for a
// number of episodes, shows each episode on the terminal, writes one
// training_episodes row per episode and saves the model. Ctrl-C stops after
// the episode in flight; the rows written and the model learnt so far stay.
#include "command.hpp"
#include "interrupt_flag.hpp"
#include "learner_training.hpp"
#include "number_checks.hpp"

#include "agvsim/io/atomic_file.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/runner/model_files.hpp"
#include "agvsim/runner/run_pipeline.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <numeric>
#include <string>

namespace agvsim::cli {
namespace {

// Episodes the running mean of the progress line covers.
inline constexpr std::size_t kRewardWindow = 10;

struct TrainArguments {
  RunSpec spec = [] {
    RunSpec s = default_run_spec();
    s.policy = "qlearning";
    s.training.episodes = 100;
    return s;
  }();
  std::string save;
  std::string db;
  LearnerArguments learner;
};

int run_train(TrainArguments args) {
  settle_task_source(args.spec);
  if (!is_learning_policy(args.spec.policy)) {
    fmt::print(stderr, "agvsim: '{}' does not learn; train takes a learning policy ({})\n", args.spec.policy,
               learning_policy_names_text());
    return kExitUsage;
  }
  try {
    const double epsilon = args.spec.training.options.epsilon;
    apply_learner_options(args.learner, args.spec.training);
    args.spec.training.options.epsilon = epsilon;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "agvsim: {}\n", e.what());
    return kExitUsage;
  }
  const RunSpec& spec = args.spec;
  const RunScenario scenario = load_run_scenario(spec);
  // A bad --db path or --save folder fails before hours of training, not after.
  std::unique_ptr<ResultStore> store;
  if (!args.db.empty()) store = std::make_unique<ResultStore>(args.db);
  if (!args.save.empty()) {
    // Training prints its progress on standard output: a model there would be mixed into it.
    if (args.save == "-") throw InputError(args.save, 0, "cannot write the model to standard output: name a file");
    try {
      check_output_path(args.save);
    } catch (const OutputFileError& error) {
      throw InputError(args.save, 0, fmt::format("cannot write the model: {}", error.reason()));
    }
  }

  auto policy = make_learning_policy(spec.policy, scenario.layout, spec.seed, spec.training.options);
  const std::size_t episodes = spec.training.episodes;

  fmt::print("training {} | {} actions, {} reward | {} episodes | seed {} | {} AGVs, {} tasks{}\n", spec.policy,
             args.learner.actions, args.learner.reward, episodes, spec.seed, scenario.agents, scenario.tasks.size(),
             spec.policy == "eps-maddpg" ? fmt::format(" | epsilon {}", spec.training.options.epsilon) : "");
  const auto started = std::chrono::steady_clock::now();
  std::deque<double> recent_rewards;
  const auto progress = [&](const EpisodeStats& s) {
    recent_rewards.push_back(s.total_reward);
    if (recent_rewards.size() > kRewardWindow) recent_rewards.pop_front();
    const double mean_reward = std::accumulate(recent_rewards.begin(), recent_rewards.end(), 0.0) /
                               static_cast<double>(recent_rewards.size());
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double done = static_cast<double>(s.episode + 1);
    const double eta_s = elapsed_s / done * (static_cast<double>(episodes) - done);
    fmt::print("episode {:>5}/{} | reward {:>10.1f} (mean {:>10.1f}) | energy {:>8.1f} kJ | tasks {:>3}/{} | "
               "conflicts {:>4} | collisions {:>4} | eps {:.3f} | {:>6.2f} s | ETA {}{}\n",
               s.episode + 1, episodes, s.total_reward, mean_reward, s.total_energy_j / 1e3,
               s.tasks_completed, scenario.tasks.size(), s.conflicts, s.collisions, s.exploration_rate, s.wall_s,
               format_duration(eta_s),
               s.status == RunStatus::completed ? "" : fmt::format(" | {}", to_string(s.status)));
    std::fflush(stdout);
  };

  const auto on_evaluation = [&](const EvaluationStats& e) {
    fmt::print("greedy after {:>5} episodes | tasks {:>3}/{} | energy {:>8.1f} kJ | conflicts {:>4} | {}{}\n",
               e.after_episodes, e.stats.tasks_completed, scenario.tasks.size(), e.stats.total_energy_j / 1e3,
               e.stats.conflicts, to_string(e.stats.status), e.best_so_far ? " | best so far" : "");
    std::fflush(stdout);
  };
  TrainingOutcome outcome;
  {
    const InterruptFlag interrupt;
    outcome = train_learner(scenario, spec, *policy, store.get(),
                            TrainingHooks{progress, on_evaluation, [&interrupt] { return interrupt.raised(); }});
  }
  if (outcome.interrupted) {
    fmt::print("interrupted after {} of {} episodes\n", outcome.episodes.size(), episodes);
  }
  if (outcome.best_evaluation) {
    const EvaluationStats& best = outcome.evaluations[*outcome.best_evaluation];
    fmt::print("kept the parameters of the greedy evaluation after {} episodes ({}/{} tasks, {:.1f} kJ)\n",
               best.after_episodes, best.stats.tasks_completed, scenario.tasks.size(),
               best.stats.total_energy_j / 1e3);
  }

  std::string model_file;
  if (!args.save.empty()) {
    if (outcome.episodes.empty()) {
      fmt::print("no episode ran, so no model was saved\n");
    } else {
      try {
        save_model(args.save, spec.policy, scenario.layout, *policy);
      } catch (...) {
        // The run exits 1; its row must not say "running" for ever. The
        // save's own error is the one the user needs, so a second failure
        // while marking the row is dropped.
        if (store) {
          try {
            store->finish_training_run(outcome.training_run, "failed", "");
          } catch (const std::exception&) {
          }
        }
        throw;
      }
      model_file = args.save;
      fmt::print("saved model to {} ({})\n", args.save,
                 policy->portable() ? std::string("any layout and fleet size")
                                    : fmt::format("{} AGVs of this layout", policy->agent_count()));
    }
  }
  if (store) {
    store->finish_training_run(outcome.training_run, outcome.interrupted ? "interrupted" : "completed",
                               model_file);
    fmt::print("stored training run {} ({} episodes) in {}\n", outcome.training_run, outcome.episodes.size(),
               args.db);
  }
  return outcome.interrupted ? kExitInterrupted : kExitOk;
}

}  // namespace

void add_train_command(CLI::App& app, CommandActions& actions) {
  auto args = std::make_shared<TrainArguments>();
  CLI::App* cmd = app.add_subcommand("train", "Train a learning routing policy over episodes");
  add_scenario_options(*cmd, args->spec);
  cmd->add_option("--policy", args->spec.policy, fmt::format("Learning policy: {}", learning_policy_names_text()))
      ->capture_default_str();
  cmd->add_option("--epsilon", args->spec.training.options.epsilon, "eps-maddpg: probability of a random action")
      ->check(number_in(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--episodes", args->spec.training.episodes, "Training episodes")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("--seed", args->spec.seed, "Seed of the learner and of the episodes (episode e uses seed + e)")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{INT64_MAX}))
      ->capture_default_str();
  cmd->add_option("--save", args->save, "Model file to write at the end (also after Ctrl-C)");
  cmd->add_option("--db", args->db, "SQLite file for training_runs and training_episodes");
  add_learner_options(*cmd, args->learner);
  cmd->footer("Exit codes: 0 done, 1 bad input, 2 usage, 130 stopped by Ctrl-C (rows and model kept).");
  actions.push_back({cmd, [args] { return run_train(*args); }});
}

}  // namespace agvsim::cli
