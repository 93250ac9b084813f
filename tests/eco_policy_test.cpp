// Specification of the `eco` policy inside the engine: collision-free runs
// that complete every task, never dearer than `reserve` for two AGVs, the
// door chosen by energy, the leg after a service taken up as reserved, and
// runs that depend on the seed alone.
#include "support/scenario_builder.hpp"

#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/eco_policy.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/reserve_policy.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;
using testing::run_scenario;

// As reserve_policy_test: a 3 x 3 grid of one-lane aisles, 3 m apart, with a
// park spot as a spur in the middle of each side.
ScenarioBuilder grid_with_parks() {
  ScenarioBuilder s;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) s.node("g" + std::to_string(x) + std::to_string(y), 3.0 * x, 3.0 * y);
  }
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      const std::string here = "g" + std::to_string(x) + std::to_string(y);
      if (x + 1 < 3) s.edge(here, "g" + std::to_string(x + 1) + std::to_string(y));
      if (y + 1 < 3) s.edge(here, "g" + std::to_string(x) + std::to_string(y + 1));
    }
  }
  s.park("P1", -3.0, 3.0).park("P2", 9.0, 3.0).park("P3", 3.0, -3.0).park("P4", 3.0, 9.0);
  s.edge("P1", "g01").edge("P2", "g21").edge("P3", "g10").edge("P4", "g12");
  return s;
}

TEST(EcoPolicy, TwoAgvsNeverSpendMoreThanReserve) {
  const std::vector<std::pair<std::pair<std::string, std::string>, std::pair<std::string, std::string>>> pairs = {
      {{"g21", "g20"}, {"g01", "g00"}}, {{"g21", "g02"}, {"g01", "g20"}}, {{"g11", "g22"}, {"g11", "g00"}},
      {{"g12", "g10"}, {"g10", "g12"}}, {{"g22", "g00"}, {"g02", "g20"}}, {{"g20", "g21"}, {"g00", "g01"}},
  };
  for (const auto& [first, second] : pairs) {
    ScenarioBuilder s = grid_with_parks();
    s.task(first.first, first.second).task(second.first, second.second);
    ReservePolicy reserve(s.layout);
    const auto by_reserve = run_scenario(s, reserve);
    EcoPolicy eco(s.layout);
    const auto by_eco = run_scenario(s, eco);
    ASSERT_EQ(by_reserve.result.status, RunStatus::completed);
    ASSERT_EQ(by_eco.result.status, RunStatus::completed);
    EXPECT_EQ(by_eco.result.tasks_completed, 2u);
    EXPECT_EQ(by_eco.result.conflict_count(), 0u);
    EXPECT_LE(by_eco.result.total_energy_j, by_reserve.result.total_energy_j + 1e-6)
        << first.first << "->" << first.second << ", " << second.first << "->" << second.second;
  }
}

TEST(EcoPolicy, OneAgvSpendsWhatItPlanned) {
  // Alone, nothing disturbs the plan: the leg to the load node costs in the
  // run exactly the energy its plan was given, plus standing while it loads.
  ScenarioBuilder s = grid_with_parks();
  s.task("g22", "g20");
  EcoPolicy eco(s.layout);
  SimulationConfig config;
  const NodeIndex p1 = s.at("P1");
  SafeIntervalPlanner planner(s.layout, config.motion);
  const ReservationTable empty(s.layout);
  PlanRequest request{0, p1, heading_rad_of(s.layout, p1, s.at("g01")), 0.0, s.at("g22")};
  request.energy = PlanEnergy{EnergyModel(config.energy), 0.0, 0.0};
  const auto plan = planner.plan(request, empty);
  ASSERT_TRUE(plan.has_value());
  const auto out = run_scenario(s, eco, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_NEAR(out.result.agvs[0].energy_by_phase_j[static_cast<std::size_t>(TaskPhase::to_load)],
              plan->cost_j + EnergyModel(config.energy).stationary_j(config.motion.load_duration_s), 1e-6);
  EXPECT_EQ(eco.stats().repairs, 0u);
  EXPECT_EQ(eco.stats().fallbacks, 0u);
}

TEST(EcoPolicy, LoadedLegIsReservedWithTheDriveHome) {
  ScenarioBuilder s = grid_with_parks();
  s.task("g22", "g20");
  EcoPolicy eco(s.layout);
  const auto out = run_scenario(s, eco);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  // The drive home after the unload was planned with the loaded leg and
  // followed as planned: no leg was planned for the return.
  EXPECT_EQ(eco.stats().chained, 1u);
  EXPECT_EQ(eco.stats().plans, 2u);  // to the load node, then loaded (with home)
}

ScenarioBuilder two_doors_behind_a_wall() {
  // The AGV parks at P (0, 0); door A (0, 4) is nearer in a straight line but
  // reached round a wall (12 m), door B (6, 0) lies 6 m along the way.
  ScenarioBuilder s;
  s.park("P", 0, 0).node("m", 3, 0).node("B", 6, 0, NodeKind::door).node("u", 6, 4).node("A", 0, 4, NodeKind::door);
  s.node("r", 9, 0);
  s.edge("P", "m", 2).edge("m", "B", 2).edge("B", "u", 2).edge("u", "A", 2).edge("B", "r", 2);
  Task t;
  t.id = "1";
  t.load_name = "Door";
  t.unload_name = "r";
  t.load_nodes = {s.at("A"), s.at("B")};
  t.unload_nodes = {s.at("r")};
  t.agv = 0;
  s.tasks.push_back(t);
  return s;
}

TEST(EcoPolicy, ChoosesTheDoorThatCostsLeastEnergy) {
  ScenarioBuilder baseline = two_doors_behind_a_wall();
  ReservePolicy reserve(baseline.layout);
  const auto by_engine = run_scenario(baseline, reserve);
  ASSERT_EQ(by_engine.result.status, RunStatus::completed);
  ASSERT_EQ(by_engine.result.tasks[0].load_node, baseline.at("A")) << "the engine picks the nearer in a line";

  ScenarioBuilder s = two_doors_behind_a_wall();
  EcoPolicy eco(s.layout);
  const auto out = run_scenario(s, eco);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks[0].load_node, s.at("B"));
  EXPECT_LT(out.result.total_energy_j, by_engine.result.total_energy_j);
}

struct PaperScenario {
  Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  std::vector<Task> tasks = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/tasks.csv", layout);
};

RunResult run_paper(const PaperScenario& p, std::uint64_t seed, std::vector<TraceEvent>* trace_out = nullptr) {
  auto policy = make_policy("eco", p.layout, seed);
  SimulationConfig config;
  config.seed = seed;
  Simulation sim(p.layout, p.tasks, config, *policy);
  TraceRecorder trace;
  sim.add_observer(trace);
  RunResult result = sim.run();
  if (trace_out) *trace_out = std::move(trace.events);
  return result;
}

TEST(EcoPolicy, PaperScenarioCompletesAllThirtyTasksWithoutCollision) {
  const PaperScenario p;
  std::vector<TraceEvent> trace;
  const RunResult result = run_paper(p, 1, &trace);
  EXPECT_EQ(result.status, RunStatus::completed);
  EXPECT_EQ(result.tasks_completed, 30u);
  EXPECT_GE(result.total_energy_j, result.energy_lower_bound_j);
  const auto violations = validate(p.layout, trace);
  EXPECT_TRUE(violations.empty()) << violations.front().what;
}

// The paper's 30 AGVs plan one by one at t = 0; later repairs free slots an
// AGV already standing for minutes would never see without asking again.
TEST(EcoPolicy, RecheckingLongPlannedWaitsTakesTheGapsOthersLeaveAndSpendsLess) {
  const PaperScenario p;
  const auto run_with = [&](double recheck_s, std::size_t& shortened) {
    EcoPolicyConfig config;
    config.seed = 1;
    config.wait_recheck_s = recheck_s;
    EcoPolicy eco(p.layout, config);
    SimulationConfig sim_config;
    sim_config.seed = 1;
    Simulation sim(p.layout, p.tasks, sim_config, eco);
    TraceRecorder trace;
    sim.add_observer(trace);
    RunResult result = sim.run();
    EXPECT_EQ(result.tasks_completed, 30u);
    const auto violations = validate(p.layout, trace.events);
    EXPECT_TRUE(violations.empty()) << violations.front().what;
    shortened = eco.stats().shortened_waits;
    return result;
  };
  std::size_t shortened_without = 0, shortened_with = 0;
  const RunResult without = run_with(0.0, shortened_without);
  const RunResult with = run_with(EcoPolicyConfig{}.wait_recheck_s, shortened_with);
  EXPECT_EQ(shortened_without, 0u);
  EXPECT_GT(shortened_with, 0u);
  EXPECT_LT(with.total_energy_j, without.total_energy_j);
  EXPECT_LT(with.makespan_s, without.makespan_s);
}

// A group of two or three AGVs has only a handful of distinct neighbourhoods:
// the search gives up after lns_stall_rounds rounds in a row kept nothing,
// instead of replanning the same few AGVs for the whole budget.
TEST(EcoPolicy, LargeNeighbourhoodSearchStopsAfterStallRoundsThatKeptNothing) {
  const PaperScenario p;
  const auto run_with = [&](std::size_t stall_rounds) {
    EcoPolicyConfig config;
    config.seed = 1;
    config.plan_budget_s = 0.0;  // rounds only, so the counts do not depend on the machine
    config.lns_stall_rounds = stall_rounds;
    EcoPolicy eco(p.layout, config);
    SimulationConfig sim_config;
    sim_config.seed = 1;
    Simulation sim(p.layout, p.tasks, sim_config, eco);
    const RunResult result = sim.run();
    EXPECT_EQ(result.tasks_completed, 30u);
    return eco.stats();
  };
  const EcoStats whole_budget = run_with(0);
  const std::size_t budget = EcoPolicyConfig{}.plan_budget_iterations;
  const std::size_t stall = EcoPolicyConfig{}.lns_stall_rounds;
  ASSERT_GT(whole_budget.lns_iterations, 0u);
  EXPECT_EQ(whole_budget.lns_iterations % budget, 0u);
  const EcoStats stopping = run_with(stall);
  EXPECT_LT(stopping.lns_iterations, whole_budget.lns_iterations);
  // Each kept round is preceded by fewer than `stall` rounds that kept nothing,
  // and each group ends with at most `stall` of them.
  EXPECT_LE(stopping.lns_iterations, stall * (stopping.lns_improvements + stopping.group_rounds));
}

TEST(EcoPolicy, SameSeedSameRun) {
  const PaperScenario p;
  const RunResult a = run_paper(p, 7);
  const RunResult b = run_paper(p, 7);
  EXPECT_EQ(a.total_energy_j, b.total_energy_j);
  EXPECT_EQ(a.end_s, b.end_s);
}

TEST(EcoPolicy, IsListedWithThePolicies) {
  const PolicyInfo* info = find_policy("eco");
  ASSERT_NE(info, nullptr);
  EXPECT_FALSE(info->learns);
  const PaperScenario p;
  EXPECT_EQ(make_policy("eco", p.layout, 1)->name(), "eco");
}

}  // namespace
}  // namespace agvsim
