// Hand-made shift runs for the comparison tests: a fixed list of four
// orders (so every run is of one scenario), of which a run completes as many
// as it has lead times, one AGV whose time in each state the test chooses,
// and optionally the batch the run belongs to. Every shift KPI of the views
// then follows from a few numbers the test can compute by hand.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "agvsim/io/result_store.hpp"
#include "support/report_store.hpp"

namespace agvsim::testing {

inline constexpr std::size_t kShiftHandOrders = 4;

struct ShiftHandRun {
  std::string policy = "A";
  std::uint64_t seed = 1;
  double energy_j = 1000.0;
  std::vector<double> lead_s{};            // order i (released at 0) completed at lead_s[i]
  std::optional<double> shift_s = 3600.0;  // none: a run without a shift
  std::string scenario = "shift";
  std::optional<std::int64_t> batch_id{};
  // The AGV's seconds per state; the rest of end_s it is parked.
  double moving_s = 0.0;
  double loaded_s = 0.0;
  double servicing_s = 0.0;
  double blocked_s = 0.0;
  double end_s = 3600.0;
};

inline std::vector<Task> shift_hand_orders() {
  std::vector<Task> orders;
  for (std::size_t i = 0; i < kShiftHandOrders; ++i) {
    Task t;
    t.id = "O" + std::to_string(i + 1);
    t.load_name = "R1";
    t.unload_name = "D1";
    t.load_nodes = {0};
    t.unload_nodes = {1};
    t.release_s = 0.0;
    orders.push_back(t);
  }
  return orders;
}

inline std::int64_t write_shift_hand_run(ResultStore& store, const ShiftHandRun& run) {
  RunInfo info;
  info.policy = run.policy;
  info.seed = run.seed;
  info.layout = "hand";
  info.tasks_file = "orders.csv";
  info.energy_preset = "paper";
  info.scenario = run.scenario;
  info.scenario_settings = {{"hand_scenario", run.scenario}};
  info.batch_id = run.batch_id;
  RunResult r;
  r.end_s = run.end_s;
  r.total_energy_j = run.energy_j;
  r.energy_lower_bound_j = 1.0;
  r.tasks_completed = run.lead_s.size();
  r.makespan_s = 0.0;
  r.dispatcher = "fifo-nearest";
  r.shift_s = run.shift_s;
  if (run.shift_s) r.status = RunStatus::shift_end;
  for (std::size_t i = 0; i < kShiftHandOrders; ++i) {
    TaskRecord t;
    t.task = i;
    t.load_node = 0;
    t.unload_node = 1;
    t.release_s = 0.0;
    if (i < run.lead_s.size()) {
      t.agv = 0;
      t.start_s = 0.0;
      t.pickup_s = run.lead_s[i] / 2.0;
      t.complete_s = run.lead_s[i];
      r.makespan_s = std::max(r.makespan_s, run.lead_s[i]);
    }
    r.tasks.push_back(t);
  }
  AgvRecord agv;
  agv.home_node = 0;
  agv.energy_j = run.energy_j;
  const auto at = [&agv](AgvState s) -> double& { return agv.state_s[static_cast<std::size_t>(s)]; };
  at(AgvState::moving) = run.moving_s;
  at(AgvState::loaded) = run.loaded_s;
  at(AgvState::servicing) = run.servicing_s;
  at(AgvState::blocked) = run.blocked_s;
  at(AgvState::parked) = run.end_s - run.moving_s - run.loaded_s - run.servicing_s - run.blocked_s;
  r.agvs = {agv};
  return store.write_run(info, r, two_node_layout(), shift_hand_orders());
}

}  // namespace agvsim::testing
