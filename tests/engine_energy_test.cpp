// Energy of a hand-computed route under both presets, and the lower bound.
#include "support/scenario_builder.hpp"

#include "agvsim/policies/shortest_policy.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

// Park P south of a; the AGV faces north at P. Route: P->a (1.5 m), load,
// turn right 90 degrees, a->b (3 m, loaded), unload, b->a in reverse (3 m, no
// turn), turn right 90 degrees, a->P (1.5 m).
ScenarioBuilder l_route() {
  ScenarioBuilder s;
  s.park("P", 0, -1.5).node("a", 0, 0).node("b", 3, 0);
  s.edge("P", "a").edge("a", "b");
  s.task("a", "b");
  return s;
}

TEST(EngineEnergy, PaperPresetChargesMotionAndThreeTenthsAtRest) {
  ScenarioBuilder s = l_route();
  ShortestPolicy policy(s.layout);
  SimulationConfig config;  // paper preset: 100 W moving, 30 W stationary
  const auto out = testing::run_scenario(s, policy, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  const double drive_s = 1.5 + 3 + 3 + 1.5;
  const double turn_s = 2 * (std::numbers::pi / 2);
  const double service_s = 10 + 10;
  const double expected_j = 100.0 * (drive_s + turn_s) + 30.0 * service_s;
  EXPECT_NEAR(out.result.total_energy_j, expected_j, 1e-9);
  EXPECT_NEAR(out.result.agvs[0].distance_m, 9.0, 1e-12);
  // Phases: to load = P->a; loaded = load + turn + a->b + unload; returning = b->a, turn, a->P.
  const auto& phase = out.result.agvs[0].energy_by_phase_j;
  EXPECT_NEAR(phase[static_cast<int>(TaskPhase::to_load)], 100.0 * 1.5 + 30.0 * 10, 1e-9);
  EXPECT_NEAR(phase[static_cast<int>(TaskPhase::loaded)],
              100.0 * (std::numbers::pi / 2 + 3) + 30.0 * 10, 1e-9);
  EXPECT_NEAR(phase[static_cast<int>(TaskPhase::returning)],
              100.0 * (3 + std::numbers::pi / 2 + 1.5), 1e-9);
  // With no one in the way the run costs its lower bound plus the turns.
  EXPECT_NEAR(out.result.energy_lower_bound_j, expected_j - 100.0 * turn_s, 1e-9);
}

TEST(EngineEnergy, PhysicalPresetFollowsRollingScrubAndAuxiliaryDraw) {
  ScenarioBuilder s = l_route();
  ShortestPolicy policy(s.layout);
  SimulationConfig config;
  config.energy.preset = EnergyPreset::physical;
  const auto out = testing::run_scenario(s, policy, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  const double g = 9.81, crr = 0.015, eta = 0.8, aux_w = 25.0, mu = 0.1, track = 0.5;
  const double empty_kg = 70.0, loaded_kg = 170.0, quarter = std::numbers::pi / 2;
  const double rolling_j = (empty_kg * g * crr * (1.5 + 3 + 1.5) + loaded_kg * g * crr * 3) / eta;
  // First turn loaded (after loading at a), second empty (after unloading).
  const double scrub_j = (loaded_kg + empty_kg) * g * mu * track * quarter / eta;
  const double time_s = (1.5 + 3 + 3 + 1.5) + 2 * quarter + 20.0;
  EXPECT_NEAR(out.result.total_energy_j, rolling_j + scrub_j + aux_w * time_s, 1e-9);
}

}  // namespace
}  // namespace agvsim

namespace agvsim {
namespace {

TEST(EngineScenario, RefusesATaskThatNoRouteCanServe) {
  testing::ScenarioBuilder s;
  s.park("P", 0, -1.5).node("a", 0, 0).node("b", 3, 0).node("island", 9, 9);
  s.edge("P", "a").edge("a", "b");
  s.task("a", "island");
  ShortestPolicy policy(s.layout);
  try {
    Simulation sim(s.layout, s.tasks, SimulationConfig{}, policy);
    FAIL() << "a task to an unreachable node must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("task '1'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("island"), std::string::npos) << e.what();
  }
}

TEST(EngineScenario, RefusesAParkSpotAnAgvCannotReturnTo) {
  testing::ScenarioBuilder s;
  s.park("P", 0, -1.5).node("a", 0, 0).node("b", 3, 0);
  s.edge("P", "a", 1, AisleDirection::forward).edge("a", "b");
  s.task("a", "b");
  ShortestPolicy policy(s.layout);
  EXPECT_THROW(Simulation(s.layout, s.tasks, SimulationConfig{}, policy), std::invalid_argument);
}

}  // namespace
}  // namespace agvsim
