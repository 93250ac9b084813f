// Runs that stalled: their events ran out with work undone (see
// accounting_property_test.cpp, which asserts that no generated run does).
#include "agvsim/core/order_stream.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/policies/registry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace agvsim {
namespace {

struct SmallRun {
  GridWarehouseConfig layout;
  SimulationConfig config;
  std::size_t tasks = 6;
};

RunResult run(const SmallRun& s) {
  const Layout layout = make_grid_warehouse(s.layout);
  OrderStreamConfig orders;
  orders.seed = 3;
  orders.hours = 0.3;
  orders.rate_per_hour = 60.0;
  std::vector<Task> tasks = generate_orders(layout, orders);
  for (Task& t : tasks) t.release_s = 0.0;  // fixed tasks, as in the paper
  tasks.resize(std::min(tasks.size(), s.tasks));
  auto policy = make_policy("shortest", layout, 1);
  Simulation sim(layout, tasks, s.config, *policy, nullptr, make_dispatcher("fixed"));
  return sim.run();
}

SmallRun low_batteries(std::size_t agvs, int chargers) {
  SmallRun s;
  s.layout.block_rows = 1;
  s.layout.block_columns = 2;
  s.layout.slots_per_rack = 3;
  s.layout.park_count = static_cast<int>(agvs);
  s.layout.door_count = 1;
  s.layout.charger_count = chargers;
  s.layout.repair_count = 0;
  s.config.agv_count = agvs;
  s.config.battery.capacity_j = 2e5;
  s.config.battery.initial_soc = 0.18;  // below low_soc from the start
  s.config.battery.low_soc = 0.3;
  s.config.battery.target_soc = 0.9;
  s.config.battery.charge_power_w = 2000.0;
  return s;
}

// Fixed dispatch, every AGV below low_soc at t = 0: the engine stopped at
// once, since only the first sample (which sends them to charge) was left.
TEST(EngineStall, AgvsStartingBelowLowSocGoToChargeFirst) {
  const RunResult r = run(low_batteries(2, 2));
  EXPECT_EQ(r.status, RunStatus::completed);
  EXPECT_GT(r.end_s, 0.0);
  EXPECT_EQ(r.tasks_completed, r.tasks.size());
  EXPECT_GE(r.charges.size(), 2u);
}

// Three AGVs queue for one charger: it was offered to the queue while the
// AGV that charged there still stood on it, so it seemed taken; the queued
// AGVs were sent back to park and never offered it again.
TEST(EngineStall, QueuedAgvsGetTheChargerItsLastUserLeaves) {
  const RunResult r = run(low_batteries(3, 1));
  EXPECT_EQ(r.status, RunStatus::completed);
  EXPECT_EQ(r.tasks_completed, r.tasks.size());
  EXPECT_TRUE(r.flat_batteries.empty());
  std::size_t finished = 0;
  for (const ChargeRecord& c : r.charges) finished += c.end_s.has_value();
  EXPECT_GE(finished, 3u);
}

}  // namespace
}  // namespace agvsim
