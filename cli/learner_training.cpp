#include "learner_training.hpp"

#include "number_checks.hpp"

#include "agvsim/policies/eco_policy.hpp"
#include "agvsim/policies/registry.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace agvsim::cli {

RunSpec default_run_spec() {
  RunSpec spec;
  spec.layout = std::string(AGVSIM_DEFAULT_DATA_DIR) + "/paper";
  spec.tasks = std::string(AGVSIM_DEFAULT_DATA_DIR) + "/paper/tasks.csv";
  return spec;
}

namespace {

// "RATE,HOURS" (orders per hour, shift hours), both positive.
CLI::Validator orders_per_seed_validator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double rate = 0.0, hours = 0.0;
        char comma = 0;
        std::istringstream in(text);
        if ((in >> rate >> comma >> hours) && comma == ',' && (in >> std::ws).eof() && std::isfinite(rate) &&
            std::isfinite(hours) && rate > 0.0 && hours > 0.0) {
          return {};
        }
        return fmt::format("'{}' is not RATE,HOURS (orders per hour and shift hours, both positive, e.g. 125,8)",
                           text);
      },
      "RATE,HOURS", "orders per seed");
}

}  // namespace

void add_scenario_options(CLI::App& command, RunSpec& spec) {
  command.add_option("--layout", spec.layout, "Layout: a folder of CSV files, a MovingAI .map, a VDA LIF .lif.json or an openTCS .xml "
                     "(docs/formats.md)")->capture_default_str();
  auto* tasks = command.add_option("--tasks", spec.tasks, "tasks.csv (or a MovingAI .scen)")->capture_default_str();
  auto* orders = command.add_option("--orders", spec.orders,
                                    "A shift's orders (tasks.csv format with release_s, due_s, priority; see "
                                    "`agvsim orders generate`), or a LoRR problem .json");
  orders->excludes(tasks);
  command
      .add_option_function<std::string>(
          "--orders-per-seed",
          [&spec](const std::string& text) {
            OrdersPerSeed o;
            char comma = 0;
            std::istringstream(text) >> o.rate_per_hour >> comma >> o.hours;
            spec.orders_per_seed = o;
          },
          "A shift generated from each run's seed (as `agvsim orders generate --rate RATE --hours HOURS "
          "--seed SEED`), so seeds vary the orders: RATE,HOURS")
      ->check(orders_per_seed_validator())
      ->excludes(tasks)
      ->excludes(orders);
  add_shift_options(command, spec.shift);
  command.add_option("--energy", spec.energy, "Energy model")
      ->check(CLI::IsMember({"paper", "physical"}))
      ->capture_default_str();
  command
      .add_option("--motion", spec.motion,
                  "Motion preset: paper (the physical model: 1 m/s, 1 rad/s, 10 s to load and to unload) or grid "
                  "(unit-time grid moves: a cell and a 90-degree turn per second, errands done on arrival) "
                  "(default: grid for a LoRR problem, paper otherwise)")
      ->check(CLI::IsMember({"paper", "grid"}));
  command.add_option("--max-sim-time", spec.max_sim_time_s,
                     fmt::format("Simulated-time limit (per episode when training), s (default: {} s for a "
                                 "learner on tasks, {} s otherwise)",
                                 kLearnerMaxSimTimeS, SimulationConfig{}.max_sim_time_s))
      ->check(positive_number());
}

void add_planner_options(CLI::App& command, RunSpec& spec) {
  const EcoPolicyConfig eco;
  command
      .add_option("--time-weight", spec.planner.time_weight_j_per_s,
                  fmt::format("{} only: joules one second of lead time is worth, >= 0 (default {}: energy alone, "
                              "time breaks ties)",
                              planner_option_policies_text(), eco.time_weight_j_per_s))
      ->check(non_negative_number());
  command.add_option("--plan-budget", spec.planner.plan_budget_iterations,
                     fmt::format("{} only: large-neighbourhood-search rounds each time AGVs are planned together, "
                                 "a whole number >= 0 (a count, not seconds, so runs reproduce; default {})",
                                 planner_option_policies_text(), eco.plan_budget_iterations));
}

void settle_task_source(RunSpec& spec) {
  if (!spec.orders.empty() || spec.orders_per_seed) spec.tasks.clear();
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

void apply_learner_options(const LearnerArguments& args, LearnerTraining& training) {
  training.options.actions = *parse_learner_actions(args.actions);
  training.options.reward = *parse_reward_kind(args.reward);
  training.options.mask_actions = args.mask;
  training.options.use_prior = args.prior;
  if (!args.sharing) training.options.share_parameters = false;
  training.evaluate_every = args.evaluate_every;
  training.patience = args.patience;
  training.curriculum = parse_curriculum(args.curriculum);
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
