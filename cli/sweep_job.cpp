#include "sweep_job.hpp"

#include "agvsim/runner/run_pipeline.hpp"

#include <fmt/format.h>

namespace agvsim::cli {
namespace {

inline constexpr double kJoulesPerKwh = 3.6e6;
// A learner's training episodes when the row gives none.
inline constexpr std::size_t kDefaultEpisodes = 4;

}  // namespace

RunSpec run_spec_for(const SweepJob& job) {
  RunSpec spec;
  spec.layout = job.layout;
  spec.tasks = job.tasks;
  spec.orders = job.orders;
  if (job.params.orders_per_seed) spec.orders_per_seed = OrdersPerSeed{job.params.orders_per_seed->rate_per_hour,
                                                                       job.params.orders_per_seed->hours};
  spec.policy = job.policy;
  spec.seed = job.seed;
  spec.shift.dispatch = job.dispatcher;
  if (job.params.agvs) spec.shift.agvs = *job.params.agvs;
  if (job.params.hours) spec.shift.hours = *job.params.hours;
  if (job.params.mtbf_h) spec.shift.mtbf_h = *job.params.mtbf_h;
  if (job.params.battery_kwh) spec.shift.battery.capacity_j = *job.params.battery_kwh * kJoulesPerKwh;
  spec.energy = job.params.energy.value_or("paper");
  spec.motion = job.params.motion.value_or("");
  spec.max_sim_time_s = job.params.max_sim_time_s;
  if (job.params.epsilon) spec.training.options.epsilon = *job.params.epsilon;
  spec.planner.time_weight_j_per_s = job.params.time_weight_j_per_s;
  spec.planner.plan_budget_iterations = job.params.plan_budget_iterations;
  if (is_learning_policy(job.policy)) spec.training.episodes = job.episodes.value_or(kDefaultEpisodes);
  if (job.episodes && !is_learning_policy(job.policy)) spec.training.episodes = *job.episodes;  // refused by prepare
  spec.labels = {{"sweep_job", job.id}};
  return spec;
}

void run_sweep_job(const SweepJob& job, ResultStore& store) {
  PreparedRun prepared = prepare(run_spec_for(job));
  (void)run_training(prepared, &store);
  (void)execute(prepared, &store);
}

}  // namespace agvsim::cli
