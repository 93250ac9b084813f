// A hand-made one-hour shift of two AGVs and four orders, with every kind
// of shift record, for the results store tests. Its KPIs are worked out in
// the tests that read them.
#pragma once

#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/io/result_store.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace agvsim::test {

// P1, P2 (parks), A (waypoint), R1 (rack), D1 (door), C1 (charger), W1 (repair).
constexpr NodeIndex kP1 = 0, kP2 = 1, kA = 2, kR1 = 3, kD1 = 4, kC1 = 5, kW1 = 6;

inline Layout shift_layout() {
  Layout layout;
  layout.add_node({"P1", NodeKind::park, {0.0, 0.0}, {}});
  layout.add_node({"P2", NodeKind::park, {0.0, 2.0}, {}});
  layout.add_node({"A", NodeKind::waypoint, {2.0, 0.0}, {}});
  layout.add_node({"R1", NodeKind::rack, {4.0, 0.0}, {}});
  layout.add_node({"D1", NodeKind::door, {4.0, 2.0}, {}});
  layout.add_node({"C1", NodeKind::charger, {2.0, 2.0}, {}});
  layout.add_node({"W1", NodeKind::repair, {2.0, -2.0}, {}});
  for (const NodeIndex n : {kP1, kP2, kR1, kD1, kC1, kW1}) layout.add_aisle({kA, n, 2.0});
  return layout;
}

inline Task order(std::string id, NodeIndex load, NodeIndex unload, double release_s, std::optional<double> due_s,
           int priority) {
  Task t;
  t.id = std::move(id);
  t.load_name = "R1";
  t.unload_name = "D1";
  t.load_nodes = {load};
  t.unload_nodes = {unload};
  t.release_s = release_s;
  t.due_s = due_s;
  t.priority = priority;
  return t;
}

// O1 on time, O2 late, O3 refused, O4 cut off when AGV 2's battery ran flat.
inline std::vector<Task> four_orders() {
  return {order("O1", kR1, kD1, 0.0, 100.0, 2), order("O2", kR1, kD1, 10.0, 50.0, 0),
          order("O3", kR1, kD1, 20.0, std::nullopt, 1), order("O4", kR1, kD1, 30.0, std::nullopt, 0)};
}

inline TaskRecord served(std::size_t task, std::size_t agv, double release_s, double start_s, double complete_s) {
  TaskRecord t;
  t.task = task;
  t.agv = agv;
  t.load_node = kR1;
  t.unload_node = kD1;
  t.release_s = release_s;
  t.start_s = start_s;
  t.pickup_s = start_s + 1.0;
  t.complete_s = complete_s;
  return t;
}

inline void set_state(AgvRecord& agv, AgvState state, double seconds) {
  agv.state_s[static_cast<std::size_t>(state)] = seconds;
}

// A one-hour shift of two AGVs; the expected KPIs are worked out where the
// tests read them.
inline RunResult one_hour_shift() {
  RunResult r;
  r.status = RunStatus::shift_end;
  r.makespan_s = 80.0;
  r.end_s = 3700.0;
  r.total_energy_j = 12'000.0;
  r.tasks_completed = 2;
  r.dispatcher = "fifo-nearest";
  r.shift_s = 3600.0;
  r.orders_refused = 1;

  TaskRecord o1 = served(0, 0, 0.0, 5.0, 80.0);  // lead 80 = 5 + 20 + 30 + 5 + 15 + 5
  o1.dispatch_wait_s = 5.0;
  o1.travel_empty_s = 20.0;
  o1.travel_loaded_s = 30.0;
  o1.door_wait_s = 5.0;
  o1.service_s = 15.0;
  o1.other_s = 5.0;
  TaskRecord o2 = served(1, 1, 10.0, 10.0, 70.0);  // lead 60, due at 50: late
  o2.travel_empty_s = 15.0;
  o2.travel_loaded_s = 25.0;
  o2.service_s = 15.0;
  o2.other_s = 5.0;
  TaskRecord o3;
  o3.task = 2;
  o3.release_s = 20.0;
  o3.refused = "rack R1 is empty";
  TaskRecord o4;
  o4.task = 3;
  o4.agv = 1;
  o4.load_node = kR1;
  o4.release_s = 30.0;
  o4.start_s = 1600.0;
  o4.dispatch_wait_s = 1570.0;
  r.tasks = {o1, o2, o3, o4};

  AgvRecord a1;
  a1.home_node = kP1;
  set_state(a1, AgvState::moving, 1000.0);
  set_state(a1, AgvState::loaded, 800.0);
  set_state(a1, AgvState::servicing, 300.0);
  set_state(a1, AgvState::charging, 1200.0);
  set_state(a1, AgvState::parked, 400.0);
  a1.final_soc = 0.8;
  a1.charges = 2;
  a1.breakdowns = 1;
  AgvRecord a2;
  a2.home_node = kP2;
  set_state(a2, AgvState::moving, 500.0);
  set_state(a2, AgvState::loaded, 600.0);
  set_state(a2, AgvState::broken, 600.0);
  set_state(a2, AgvState::flat, 2000.0);
  a2.final_soc = 0.0;
  a2.breakdowns = 1;
  r.agvs = {a1, a2};

  r.charges = {{0, kC1, 1000.0, 1030.0, 2230.0, 0.25, 0.95},
               {0, kC1, 3500.0, std::nullopt, std::nullopt, 0.3, 0.3}};  // still queued at the end
  r.breakdowns = {{1, 500.0, kA, kNoNode, 1100.0}, {0, 2500.0, kR1, kW1, 2600.0}};
  r.flat_batteries = {{1, 1700.0, kD1, std::size_t{3}}};
  r.samples = {{0.0, {1.0, 0.9}, 0, 0}, {1800.0, {0.3, 0.05}, 1, 1}, {3600.0, {0.8, 0.0}, 0, 0}};
  r.rack_fill = {{0.0, kR1, 1}, {40.0, kR1, 0}};
  return r;
}

inline RunInfo shift_info() {
  RunInfo info;
  info.policy = "dstar-lite";
  info.layout = "data/shift/layout";
  info.tasks_file = "data/shift/orders.csv";
  info.seed = 3;
  info.energy_preset = "physical";
  info.scenario = "shift";
  return info;
}

inline std::int64_t write_shift(ResultStore& store, const RunResult& result = one_hour_shift()) {
  return store.write_run(shift_info(), result, shift_layout(), four_orders());
}

}  // namespace agvsim::test
