// The engine running shifts: dispatching, parking, batteries, chargers, rack
// stock, breakdowns, and the bookkeeping users read (states, lead-time split).
#include "support/scenario_builder.hpp"

#include "agvsim/core/order_stream.hpp"
#include "agvsim/core/shift_kpis.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numeric>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

// A one-way ring (a node holds one AGV, so AGVs pass each other only by
// circulating): w0 .. w6 eastward at y = 0, n6 .. n0 westward at y = 10, 10 m
// apart. Pockets off the ring: park spots P1..P3 below w0..w2, a door below
// w3, a charger below w5, a repair node below w6, rack slots above n4..n6 and
// one more park spot P4 above n3.
ScenarioBuilder ring() {
  ScenarioBuilder s;
  const auto fwd = AisleDirection::forward;
  for (int i = 0; i <= 6; ++i) {
    s.node("w" + std::to_string(i), 10.0 * i, 0.0).node("n" + std::to_string(i), 10.0 * i, 10.0);
  }
  for (int i = 0; i < 6; ++i) {
    s.edge("w" + std::to_string(i), "w" + std::to_string(i + 1), 1, fwd);
    s.edge("n" + std::to_string(i + 1), "n" + std::to_string(i), 1, fwd);
  }
  s.edge("w6", "n6", 1, fwd).edge("n0", "w0", 1, fwd);
  for (int i = 0; i <= 2; ++i) {
    s.park("P" + std::to_string(i + 1), 10.0 * i, -5.0).edge("P" + std::to_string(i + 1), "w" + std::to_string(i));
  }
  s.park("P4", 30.0, 15.0).edge("P4", "n3");
  s.node("D1", 30.0, -5.0, NodeKind::door).edge("D1", "w3");
  for (int i = 4; i <= 6; ++i) {
    s.node("R" + std::to_string(i), 10.0 * i, 15.0, NodeKind::rack).edge("R" + std::to_string(i), "n" + std::to_string(i));
  }
  s.node("C1", 50.0, -5.0, NodeKind::charger).edge("C1", "w5");
  s.node("X1", 60.0, -5.0, NodeKind::repair).edge("X1", "w6");
  return s;
}

Task order(const ScenarioBuilder& s, const std::string& load, const std::string& unload, double release_s,
           TaskType type = TaskType::delivered) {
  Task t;
  t.id = load + "-" + unload + "@" + std::to_string(release_s);
  t.type = type;
  t.load_name = load;
  t.unload_name = unload;
  t.load_nodes = {s.at(load)};
  t.unload_nodes = {s.at(unload)};
  t.release_s = release_s;
  return t;
}

struct ShiftRun {
  RunResult result;
  std::vector<TraceEvent> trace;
};

ShiftRun run_shift(const ScenarioBuilder& s, const std::vector<Task>& orders, SimulationConfig config,
                   const std::string& dispatcher = "fifo-nearest") {
  ShortestPolicy policy(s.layout);
  Simulation sim(s.layout, orders, config, policy, nullptr, make_dispatcher(dispatcher));
  TraceRecorder trace;
  sim.add_observer(trace);
  ShiftRun out{sim.run(), std::move(trace.events)};
  if (std::getenv("AGVSIM_DUMP_TRACE")) {
    for (const auto& e : out.trace) {
      std::printf("%9.2f %-13s agv %zu node %s to %s v %.3f\n", e.time_s, std::string(to_string(e.kind)).c_str(),
                  e.agv + 1, e.node == kNoNode ? "-" : s.layout.node(e.node).id.c_str(),
                  e.to_node == kNoNode ? "-" : s.layout.node(e.to_node).id.c_str(), e.value);
    }
  }
  const auto violations = validate(s.layout, out.trace);
  EXPECT_TRUE(violations.empty()) << violations.front().what;
  return out;
}

SimulationConfig shift_config(std::size_t agvs) {
  SimulationConfig c;
  c.agv_count = agvs;
  c.stock.enabled = false;
  return c;
}

double sum(const std::array<double, kAgvStateCount>& a) { return std::accumulate(a.begin(), a.end(), 0.0); }

TEST(ShiftEngine, BatteryDrainsExactlyTheEnergyTheModelCharges) {
  const auto s = ring();
  SimulationConfig c = shift_config(1);
  c.battery.low_soc = 0.0;  // never charges
  c.battery.capacity_j = 1e6;
  const auto run = run_shift(s, {order(s, "D1", "R6", 0.0)}, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  const double drained_j = (1.0 - run.result.agvs[0].final_soc) * c.battery.capacity_j;
  EXPECT_GT(run.result.total_energy_j, 0.0);
  EXPECT_NEAR(drained_j, run.result.total_energy_j, 1e-6);
}

TEST(ShiftEngine, AgvBelowThresholdChargesAndComesBack) {
  const auto s = ring();
  SimulationConfig c = shift_config(1);
  c.battery.capacity_j = 200'000.0;  // one trip (~12 kJ) takes it below 20 %
  c.battery.initial_soc = 0.2;
  const auto run = run_shift(s, {order(s, "D1", "R6", 0.0)}, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  ASSERT_EQ(run.result.charges.size(), 1U);
  const ChargeRecord& charge = run.result.charges[0];
  EXPECT_EQ(charge.charger, s.at("C1"));
  ASSERT_TRUE(charge.start_s && charge.end_s);
  EXPECT_LT(charge.soc_start, c.battery.low_soc);
  EXPECT_NEAR(charge.soc_end, c.battery.target_soc, 1e-12);
  EXPECT_NEAR(*charge.end_s - *charge.start_s,
              charge_duration_s(c.battery, charge.soc_start, c.battery.target_soc), 1e-9);
  // After the order, not before it; and home again at the end.
  EXPECT_GT(charge.requested_s, *run.result.tasks[0].complete_s - 1e-9);
  EXPECT_EQ(run.trace.back().kind, TraceKind::park);
  EXPECT_EQ(run.trace.back().node, s.at("P1"));
  EXPECT_GT(run.result.agvs[0].state_s[static_cast<std::size_t>(AgvState::charging)], 0.0);
}

TEST(ShiftEngine, SecondAgvQueuesForTheOnlyCharger) {
  const auto s = ring();
  SimulationConfig c = shift_config(2);
  c.battery.capacity_j = 200'000.0;  // below 30 % after any trip, plenty left to wait in the queue
  c.battery.initial_soc = 0.32;
  c.battery.low_soc = 0.3;
  c.sample_interval_s = 5.0;
  const auto run = run_shift(s, {order(s, "D1", "R6", 0.0), order(s, "D1", "R5", 0.0)}, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  ASSERT_EQ(run.result.charges.size(), 2U);
  auto charges = run.result.charges;
  std::sort(charges.begin(), charges.end(),
            [](const ChargeRecord& a, const ChargeRecord& b) { return *a.start_s < *b.start_s; });
  EXPECT_GE(*charges[1].start_s, *charges[0].end_s);
  EXPECT_GT(*charges[1].start_s, charges[1].requested_s);  // it waited
  const bool queued = std::any_of(run.result.samples.begin(), run.result.samples.end(),
                                  [](const FleetSample& f) { return f.charger_queue == 1; });
  EXPECT_TRUE(queued);
}

TEST(ShiftEngine, FlatBatteryStopsTheAgvAndIsRecorded) {
  const auto s = ring();
  SimulationConfig c = shift_config(1);
  c.battery.capacity_j = 2'000.0;  // 20 s of driving
  c.battery.low_soc = 0.0;
  const auto run = run_shift(s, {order(s, "D1", "R6", 0.0)}, c);
  // Out of events with its order undone behind a flat battery: a gridlock
  // (the run stopped making progress), never a silent stall.
  EXPECT_EQ(run.result.status, RunStatus::gridlock);
  ASSERT_EQ(run.result.flat_batteries.size(), 1U);
  EXPECT_EQ(run.result.flat_batteries[0].order, std::optional<std::size_t>(0));
  EXPECT_EQ(run.result.tasks_completed, 0U);
  EXPECT_DOUBLE_EQ(run.result.agvs[0].final_soc, 0.0);
  EXPECT_GE(run.result.agvs[0].state_s[static_cast<std::size_t>(AgvState::flat)], 0.0);
}

TEST(ShiftEngine, OrdersTheStockCannotServeAreRefusedWithTheReason) {
  const auto s = ring();
  SimulationConfig c = shift_config(1);
  c.stock.enabled = true;
  c.stock.default_capacity = 2;
  c.stock.default_fill = 1;
  c.stock.slots[s.at("R4")] = SlotStock{1, 0};  // empty
  c.stock.slots[s.at("R5")] = SlotStock{1, 1};  // full
  const std::vector<Task> orders{
      order(s, "R4", "D1", 0.0, TaskType::transported),   // pick from empty: refused
      order(s, "D1", "R5", 1.0, TaskType::delivered),     // drop to full: refused
      order(s, "R6", "R4", 2.0, TaskType::relocated),     // moves R6's unit to R4
      order(s, "R6", "D1", 3.0, TaskType::transported)};  // R6 promised away already: refused
  const auto run = run_shift(s, orders, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  EXPECT_EQ(run.result.orders_refused, 3U);
  EXPECT_NE(run.result.tasks[0].refused.value_or("").find("empty rack slot R4"), std::string::npos);
  EXPECT_NE(run.result.tasks[1].refused.value_or("").find("full rack slot R5"), std::string::npos);
  EXPECT_FALSE(run.result.tasks[2].refused);
  EXPECT_TRUE(run.result.tasks[2].complete_s);
  EXPECT_NE(run.result.tasks[3].refused.value_or("").find("empty rack slot R6"), std::string::npos);
  const auto last_fill = [&](const std::string& id) {
    int fill = -1;
    for (const auto& r : run.result.rack_fill) {
      if (r.node == s.at(id)) fill = r.fill;
    }
    return fill;
  };
  EXPECT_EQ(last_fill("R4"), 1);
  EXPECT_EQ(last_fill("R6"), 0);
}

TEST(ShiftEngine, EveryAgvSecondFallsInExactlyOneState) {
  const auto s = ring();
  SimulationConfig c = shift_config(3);
  std::vector<Task> orders;
  for (int k = 0; k < 9; ++k) orders.push_back(order(s, "D1", "R" + std::to_string(4 + k % 3), 20.0 * k));
  const auto run = run_shift(s, orders, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  for (const AgvRecord& a : run.result.agvs) EXPECT_NEAR(sum(a.state_s), run.result.end_s, 1e-6);
}

TEST(ShiftEngine, LeadTimeSplitAddsUpToTheLeadTime) {
  const auto s = ring();
  SimulationConfig c = shift_config(2);
  std::vector<Task> orders;
  for (int k = 0; k < 8; ++k) orders.push_back(order(s, "D1", "R" + std::to_string(4 + k % 3), 5.0 * k));
  const auto run = run_shift(s, orders, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  bool some_waited_for_dispatch = false;
  for (const TaskRecord& t : run.result.tasks) {
    ASSERT_TRUE(t.complete_s);
    const double parts = t.dispatch_wait_s + t.travel_empty_s + t.travel_loaded_s + t.wait_s + t.service_s + t.other_s;
    EXPECT_NEAR(parts, *t.complete_s - t.release_s, 1e-6);
    EXPECT_NEAR(t.service_s, 20.0, 1e-9);  // 10 s loading + 10 s unloading
    some_waited_for_dispatch |= t.dispatch_wait_s > 0.0;
  }
  EXPECT_TRUE(some_waited_for_dispatch);  // 8 orders, 2 AGVs
}

TEST(ShiftEngine, NearestIdleAgvTakesTheOrder) {
  const auto s = ring();
  SimulationConfig c = shift_config(3);
  c.idle = IdleRule::stay;
  // P3 (AGV 3) is nearest to the door.
  const auto run = run_shift(s, {order(s, "D1", "R4", 0.0)}, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  EXPECT_EQ(run.result.tasks[0].agv, std::optional<std::size_t>(2));
}

TEST(ShiftEngine, NearestParkRuleParksAtTheClosestFreeSpot) {
  const auto s = ring();
  SimulationConfig c = shift_config(1);
  c.idle = IdleRule::nearest_park;
  c.agv_count = 1;
  const auto run = run_shift(s, {order(s, "D1", "R4", 0.0)}, c);
  ASSERT_EQ(run.result.status, RunStatus::completed);
  EXPECT_EQ(run.trace.back().kind, TraceKind::park);
  EXPECT_EQ(run.trace.back().node, s.at("P4"));  // 15 m from R4 on the ring; its own P1 is 55 m
}

TEST(ShiftEngine, BrokenAgvIsRepairedAtTheRepairNodeAndFinishesItsOrder) {
  const auto s = ring();
  SimulationConfig c = shift_config(1);
  c.breakdowns.mtbf_s = 150.0;
  c.breakdowns.response_s = 30.0;
  c.breakdowns.repair_s = 60.0;
  c.max_sim_time_s = 20'000.0;
  const auto run = run_shift(s, {order(s, "D1", "R6", 0.0)}, c);
  ASSERT_FALSE(run.result.breakdowns.empty());
  const BreakdownRecord& b = run.result.breakdowns[0];
  EXPECT_EQ(b.repair_node, s.at("X1"));
  ASSERT_TRUE(b.repaired_s);
  EXPECT_GE(*b.repaired_s - b.time_s, 90.0);
  EXPECT_TRUE(run.result.tasks[0].complete_s);
  EXPECT_GT(run.result.tasks[0].other_s, 90.0 - 1e-9);
  // Broken time is broken_s (the technician and the repair, at least), not halt_s.
  const AgvRecord& agv = run.result.agvs[0];
  EXPECT_GE(agv.broken_s, 90.0 - 1e-9);
  EXPECT_NEAR(agv.broken_s, agv.state_s[static_cast<std::size_t>(AgvState::broken)], 1e-6);
  EXPECT_NEAR(agv.halt_s, agv.state_s[static_cast<std::size_t>(AgvState::halted)], 1e-6);
}

TEST(ShiftEngine, ShiftEndsAtItsClockWithOrdersOpen) {
  const auto s = ring();
  SimulationConfig c = shift_config(1);
  c.shift_s = 100.0;
  std::vector<Task> orders;
  for (int k = 0; k < 10; ++k) orders.push_back(order(s, "D1", "R6", 5.0 * k));
  const auto run = run_shift(s, orders, c);
  EXPECT_EQ(run.result.status, RunStatus::shift_end);
  EXPECT_DOUBLE_EQ(run.result.end_s, 100.0);
  EXPECT_LT(run.result.tasks_completed, 10U);
  for (const AgvRecord& a : run.result.agvs) {
    EXPECT_NEAR(sum(a.state_s), 100.0, 1e-6);
    // A move under way at the shift's end counts up to it, in moving_s as in the states.
    EXPECT_NEAR(a.moving_s, a.state_s[static_cast<std::size_t>(AgvState::moving)] +
                                a.state_s[static_cast<std::size_t>(AgvState::loaded)], 1e-6);
  }
}

TEST(ShiftEngine, FixedDispatchKeepsTheFileAssignment) {
  const auto s = ring();
  SimulationConfig c = shift_config(3);
  auto a = order(s, "D1", "R4", 0.0);
  a.agv = 0;  // the farthest AGV, on purpose
  const auto run = run_shift(s, {a}, c, "fixed");
  ASSERT_EQ(run.result.status, RunStatus::completed);
  EXPECT_EQ(run.result.tasks[0].agv, std::optional<std::size_t>(0));
}

RunResult paper_shift(const Layout& layout, std::uint64_t seed, const std::string& dispatcher) {
  OrderStreamConfig stream;
  stream.hours = 1.0;
  stream.rate_per_hour = 120.0;
  stream.seed = seed;
  const auto orders = generate_orders(layout, stream);
  SimulationConfig c;
  c.agv_count = 10;
  c.seed = seed;
  c.shift_s = 3600.0;
  c.idle = IdleRule::nearest_park;
  c.unresolvable_deadlock_retry_s = 5.0;
  c.battery.capacity_j = 2e5;  // small, so chargers are used within the hour
  c.breakdowns.mtbf_s = 3600.0;
  c.breakdowns.repair_s = 300.0;
  auto policy = make_policy("dstar-lite", layout, seed);
  Simulation sim(layout, orders, c, *policy, nullptr, make_dispatcher(dispatcher));
  TraceRecorder trace;
  sim.add_observer(trace);
  RunResult r = sim.run();
  const auto violations = validate(layout, trace.events);
  EXPECT_TRUE(violations.empty()) << violations.front().what;
  return r;
}

void expect_same(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.events, b.events);
  EXPECT_EQ(a.tasks_completed, b.tasks_completed);
  EXPECT_EQ(a.total_energy_j, b.total_energy_j);
  ASSERT_EQ(a.tasks.size(), b.tasks.size());
  for (std::size_t t = 0; t < a.tasks.size(); ++t) {
    EXPECT_EQ(a.tasks[t].agv, b.tasks[t].agv);
    EXPECT_EQ(a.tasks[t].complete_s, b.tasks[t].complete_s);
  }
  EXPECT_EQ(a.charges.size(), b.charges.size());
  EXPECT_EQ(a.breakdowns.size(), b.breakdowns.size());
}

TEST(ShiftEngine, PaperShiftIsDeterministicFromItsSeed) {
  const Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  for (const std::string d : {"fifo-nearest", "energy"}) {
    const RunResult a = paper_shift(layout, 7, d);
    const RunResult b = paper_shift(layout, 7, d);
    expect_same(a, b);
    EXPECT_EQ(a.status, RunStatus::shift_end) << d;
    EXPECT_GT(a.tasks_completed, 60U) << d;
    EXPECT_FALSE(a.charges.empty()) << d;
    EXPECT_FALSE(a.breakdowns.empty()) << d;
    for (const AgvRecord& r : a.agvs) EXPECT_NEAR(sum(r.state_s), a.end_s, 1e-6);
    const RunResult other = paper_shift(layout, 8, d);
    EXPECT_NE(other.total_energy_j, a.total_energy_j) << d;
  }
}

}  // namespace
}  // namespace agvsim

namespace agvsim {
namespace {

// Dispatches before the first AGV has finished loading at the door.
std::size_t dispatched_before_first_load(const std::vector<TraceEvent>& trace) {
  const auto first_load = std::find_if(trace.begin(), trace.end(),
                                       [](const TraceEvent& e) { return e.kind == TraceKind::load_end; });
  return static_cast<std::size_t>(std::count_if(trace.begin(), first_load,
                                                 [](const TraceEvent& e) { return e.kind == TraceKind::dispatch; }));
}

TEST(ShiftEngine, OrdersForAFullBayWaitInTheQueueNotInTheAisles) {
  const auto s = ring();
  const std::vector<Task> orders{order(s, "D1", "R4", 0.0, TaskType::transported),
                                 order(s, "D1", "R5", 0.0, TaskType::transported),
                                 order(s, "D1", "R6", 0.0, TaskType::transported),
                                 order(s, "D1", "R4", 0.0, TaskType::transported)};
  SimulationConfig c = shift_config(4);
  c.max_agvs_per_bay = 2;
  const auto capped = run_shift(s, orders, c);
  ASSERT_EQ(capped.result.status, RunStatus::completed);
  EXPECT_EQ(capped.result.tasks_completed, 4u);
  EXPECT_EQ(dispatched_before_first_load(capped.trace), 2u) << "two AGVs bound for D1 at a time";
  EXPECT_GT(capped.result.tasks[2].dispatch_wait_s, 0.0) << "the third order waited for the bay";

  c.max_agvs_per_bay = 0;
  const auto unlimited = run_shift(s, orders, c);
  ASSERT_EQ(unlimited.result.status, RunStatus::completed);
  EXPECT_EQ(dispatched_before_first_load(unlimited.trace), 4u);
}

}  // namespace
}  // namespace agvsim
