// Hand-made results stores for the report tests: runs whose few numbers the
// tests choose (policy, seed, energy, tasks completed), so every mean, sd and
// confidence interval of the views can be computed by hand.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "agvsim/io/result_store.hpp"

namespace agvsim::testing {

// R1 (rack) - D1 (door), one aisle.
inline Layout two_node_layout() {
  Layout layout;
  const NodeIndex r1 = layout.add_node({"R1", NodeKind::rack, {0.0, 0.0}, {}});
  const NodeIndex d1 = layout.add_node({"D1", NodeKind::door, {4.0, 0.0}, {}});
  layout.add_aisle({r1, d1, 2.0});
  return layout;
}

struct HandRun {
  std::string policy;
  std::uint64_t seed = 1;
  double energy_j = 0.0;
  std::size_t tasks_completed = 0;
  double lower_bound_j = 1.0;
  std::string scenario = "paper";
  double makespan_s = 100.0;
  std::size_t vertex_conflicts = 0;
  std::size_t deadlocks = 0;
  std::optional<double> shift_s;  // set: a shift run
  std::vector<std::pair<std::string, std::string>> params;
};

// The run of `policy` on `seed`, with `adjust` setting any further field.
template <typename Adjust>
HandRun hand_run(std::string policy, std::uint64_t seed, double energy_j, std::size_t tasks_completed, Adjust adjust) {
  HandRun run;
  run.policy = std::move(policy);
  run.seed = seed;
  run.energy_j = energy_j;
  run.tasks_completed = tasks_completed;
  adjust(run);
  return run;
}

inline HandRun hand_run(std::string policy, std::uint64_t seed, double energy_j, std::size_t tasks_completed) {
  return hand_run(std::move(policy), seed, energy_j, tasks_completed, [](HandRun&) {});
}

// One task, T1 from R1 to D1, released at 5 s; completed at makespan_s
// when the run completed a task.
inline std::vector<Task> one_task() {
  Task t;
  t.id = "T1";
  t.load_name = "R1";
  t.unload_name = "D1";
  t.load_nodes = {0};
  t.unload_nodes = {1};
  t.release_s = 5.0;
  return {t};
}

inline std::int64_t write_hand_run(ResultStore& store, const HandRun& run) {
  RunInfo info;
  info.policy = run.policy;
  info.seed = run.seed;
  info.layout = "hand";
  info.tasks_file = "hand.csv";
  info.energy_preset = "paper";
  info.scenario = run.scenario;
  // Hand runs share one layout and task: the label stands for whatever else
  // makes their scenarios differ, so runs of two labels are two scenarios.
  info.scenario_settings = {{"hand_scenario", run.scenario}};
  info.params = run.params;
  RunResult r;
  r.makespan_s = run.makespan_s;
  r.end_s = run.makespan_s + 10.0;
  r.total_energy_j = run.energy_j;
  r.energy_lower_bound_j = run.lower_bound_j;
  r.tasks_completed = run.tasks_completed;
  r.conflicts_by_kind = {run.vertex_conflicts, 0, 0};
  r.dispatcher = "fixed";
  r.shift_s = run.shift_s;
  for (std::size_t i = 0; i < run.deadlocks; ++i)
    r.deadlocks.push_back({1.0, {0}, 0, std::nullopt, std::nullopt, "none"});
  TaskRecord t;
  t.task = 0;
  t.agv = 0;
  t.load_node = 0;
  t.unload_node = 1;
  t.release_s = 5.0;
  t.energy_j = run.energy_j;
  t.distance_m = 4.0;
  if (run.tasks_completed > 0) {
    t.start_s = 6.0;
    t.pickup_s = 20.0;
    t.complete_s = run.makespan_s;
  }
  r.tasks = {t};
  return store.write_run(info, r, two_node_layout(), one_task());
}

// A training run of `rewards.size()` episodes; episode e has reward rewards[e].
inline std::int64_t write_hand_training(ResultStore& store, const std::string& policy, std::uint64_t seed,
                                        const std::vector<double>& rewards) {
  TrainingRunInfo info;
  info.policy = policy;
  info.seed = seed;
  info.episodes = rewards.size();
  info.epsilon = 0.1;
  info.layout = "hand";
  info.tasks_file = "hand.csv";
  const std::int64_t id = store.begin_training_run(info);
  for (std::size_t e = 0; e < rewards.size(); ++e) {
    TrainingEpisodeRow row;
    row.episode = e;
    row.reward = rewards[e];
    row.energy_j = 1000.0 * static_cast<double>(e + 1);
    row.tasks_completed = e;
    row.epsilon = 0.1;
    row.status = "completed";
    store.write_training_episode(id, row);
  }
  store.finish_training_run(id, "completed", "");
  return id;
}

}  // namespace agvsim::testing
