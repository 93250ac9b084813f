// The `energy` dispatcher scores with the full energy model (core/
// dispatch.hpp, DispatchCosts): a near AGV whose way to the pickup zigzags
// costs more joules than a slightly farther one on a straight aisle, so
// `energy` sends the farther one while fifo-nearest sends the nearer.
#include "agvsim/policies/registry.hpp"
#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <string>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

// Pickup L, drop-off U. PA reaches L in 12 m with five right-angle turns
// (a staircase), PB in 13 m with none (a straight aisle, leaving its spur
// facing L): at 100 W and 1 rad/s five quarter turns cost about 785 J, a
// metre 100 J.
ScenarioBuilder staircase_and_straight() {
  ScenarioBuilder s;
  s.park("PA", 4, 6).node("s1", 4, 4).node("s2", 6, 4).node("s3", 6, 2).node("s4", 8, 2).node("J", 8, 0);
  s.park("PB", -3, 0).node("L", 10, 0, NodeKind::rack).node("U", 12, 0, NodeKind::door);
  s.edge("PA", "s1").edge("s1", "s2").edge("s2", "s3").edge("s3", "s4").edge("s4", "J");
  s.edge("PB", "J").edge("J", "L").edge("L", "U");
  s.task("L", "U");
  s.tasks[0].agv.reset();
  return s;
}

// The park spot of the AGV that served the one order.
std::string served_from(const std::string& dispatcher) {
  const ScenarioBuilder s = staircase_and_straight();
  SimulationConfig config;
  config.agv_count = 2;
  auto policy = make_policy("shortest", s.layout, 1);
  Simulation sim(s.layout, s.tasks, config, *policy, nullptr, make_dispatcher(dispatcher));
  const RunResult r = sim.run();
  EXPECT_EQ(r.status, RunStatus::completed) << dispatcher;
  if (r.tasks.empty() || !r.tasks[0].agv) return "none";
  return s.layout.node(r.agvs.at(*r.tasks[0].agv).home_node).id;
}

TEST(EnergyDispatch, SendsTheFartherAgvWhenTheNearerOnesTurnsCostMoreJoules) {
  EXPECT_EQ(served_from("energy"), "PB");
}

TEST(EnergyDispatch, FifoNearestSendsTheNearerAgvWhateverItsTurns) {
  EXPECT_EQ(served_from("fifo-nearest"), "PA");
}

}  // namespace
}  // namespace agvsim
