// Everything one run needs, as plain values: where its layout and tasks come
// from, the shift, the policy and its training, the seed and the limits.
// The command line (simulate, train, experiment) and a sweep row both become
// a RunSpec, so every way of running the same thing runs it the same way and
// stores the same rows (run_pipeline.hpp).
#pragma once

#include "agvsim/core/battery.hpp"
#include "agvsim/core/breakdowns.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/io/scenario_identity.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/training.hpp"
#include "agvsim/runner/planner_options.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {

// The shift's settings as a user gives them; shift_settings.hpp turns them
// into the SimulationConfig.
struct ShiftSpec {
  std::string dispatch;   // empty: fixed for tasks, fifo-nearest for orders
  std::size_t agvs = 0;   // 0: one per task (or per AGV the tasks name); kDefaultShiftFleet for orders
  double hours = 0.0;     // 0: the orders' last release, rounded up to the hour
  std::string idle = "home";
  std::string stock;      // stock.csv; empty: the layout folder's stock.csv if it has one
  bool no_stock = false;
  BatteryConfig battery;
  double mtbf_h = 0.0;
  double response_min = BreakdownConfig{}.response_s / 60.0;
  double repair_min = BreakdownConfig{}.repair_s / 60.0;
  double sample_interval_s = SimulationConfig{}.sample_interval_s;
  // A shift should not end at the first gridlock no AGV can back out of:
  // the cycle's AGVs decide again after this long (0: end the run there).
  double deadlock_retry_s = 5.0;
  std::size_t bay_admission_nodes = SimulationConfig{}.cul_de_sac_admission_max_nodes;
  std::size_t max_agvs_per_bay = SimulationConfig{}.max_agvs_per_bay;
};

inline constexpr std::size_t kDefaultShiftFleet = 30;  // the paper's fleet

// A shift generated from the run's seed (core/order_stream.hpp), so that
// seeds vary the orders and not only the random streams.
struct OrdersPerSeed {
  double rate_per_hour = 0.0;
  double hours = 0.0;
};

// How a learner is trained before its greedy evaluation run.
struct LearnerTraining {
  std::size_t episodes = 0;  // 0: not trained (greedy on its prior, or from `model`)
  LearnerOptions options;
  std::size_t evaluate_every = 0;  // greedy evaluations during training (TrainingConfig)
  std::size_t patience = 0;
  std::vector<TrainingConfig::Stage> curriculum;
};

// A learner's episode and evaluation limit when none is given: about 3x the
// slowest classical makespan on the paper scenario (dstar-lite, 416 s), so a
// learner that wanders is cut off early. Runs with a shift end with it instead.
inline constexpr double kLearnerMaxSimTimeS = 1200.0;

struct RunSpec {
  std::string layout;  // folder or MovingAI .map
  std::string tasks;   // tasks.csv or MovingAI .scen; exactly one of tasks, orders, orders_per_seed
  std::string orders;  // a shift's orders (tasks.csv with release_s ...)
  std::optional<OrdersPerSeed> orders_per_seed;
  ShiftSpec shift;
  std::string policy = "dstar-lite";
  std::uint64_t seed = 1;
  std::string energy = "paper";  // EnergyPreset name
  // Motion preset: "paper" (the physical model, MotionConfig's defaults) or
  // "grid" (grid_unit_time_motion: unit-time cell moves and 90-degree turns);
  // empty: grid for a LoRR problem, paper otherwise.
  std::string motion;
  std::string scenario;          // name in the store; empty: default_scenario_name
  std::string model;             // a learner's trained parameters, evaluated greedily
  LearnerTraining training;
  PlannerOptions planner;  // eco's --time-weight, --plan-budget (planner_options.hpp)
  std::optional<double> max_sim_time_s;  // unset: default_max_sim_time_s
  double max_wall_time_s = SimulationConfig{}.max_wall_time_s;
  bool check = true;         // run the trace checker on the run
  bool store_trace = false;  // write every event to the store's events table
  std::optional<std::int64_t> batch_id;
  KeyValues labels;  // run_params that name the run's place (e.g. sweep_job); not settings
};

// The limit a run gets when the spec gives none (kLearnerMaxSimTimeS for a
// learner on tasks, the engine's default otherwise).
double default_max_sim_time_s(const RunSpec& spec);

// Whether the spec is a shift (orders or orders per seed) rather than tasks.
bool is_shift(const RunSpec& spec);

// What a different seed changes in this run, e.g. "orders, breakdowns,
// training, exploration", or "nothing" when the run is deterministic given
// its inputs (every classical policy on fixed tasks): stored as run_params
// seed_changes, so an interval over such seeds is never mistaken for a result.
std::string seed_changes(const RunSpec& spec);

}  // namespace agvsim
