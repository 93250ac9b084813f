// A gridlock from the engine's progress watchdog to what users see: the run
// ends with status gridlock, its energy is held against the work it did (a
// ratio of at least 1), the store keeps the episode with its AGV and node,
// and the replay page carries it. AGV 1 drives its task; AGV 2's policy
// halts for ever, so its task never advances.
#include "support/scenario_builder.hpp"

#include "agvsim/core/lower_bound.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/policies/shortest_policy.hpp"
#include "agvsim/reports/replay_page.hpp"
#include "agvsim/reports/replay_run.hpp"

#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;
using testing::ScenarioBuilder;

// Shortest for AGV 1; AGV 2 halts whatever it is asked.
class SecondAgvHalts final : public RoutingPolicy {
 public:
  explicit SecondAgvHalts(const Layout& layout) : shortest_(layout) {}
  std::string_view name() const override { return "second-halts"; }
  void start_run(const WorldView& world) override { shortest_.start_run(world); }
  Decision decide(const DecisionContext& context) override {
    return context.agv == 1 ? Decision::act(Action::halt) : shortest_.decide(context);
  }

 private:
  ShortestPolicy shortest_;
};

// P1, P2 (parks) below a and c; a - b - c - d in a line, 3 m apart.
ScenarioBuilder two_tasks() {
  ScenarioBuilder s;
  s.park("P1", 0, -1.5).park("P2", 6, -1.5).node("a", 0, 0).node("b", 3, 0).node("c", 6, 0).node("d", 9, 0);
  s.edge("P1", "a").edge("P2", "c").edge("a", "b").edge("b", "c").edge("c", "d");
  s.task("a", "b").task("c", "d");
  return s;
}

struct GridlockedRun {
  ScenarioBuilder scenario = two_tasks();
  SimulationConfig config;
  RunResult result;
  std::vector<TraceEvent> trace;
};

GridlockedRun run_into_gridlock() {
  GridlockedRun run;
  run.config.watchdog_s = 120.0;
  run.config.max_sim_time_s = 2000.0;
  SecondAgvHalts policy(run.scenario.layout);
  auto out = testing::run_scenario(run.scenario, policy, run.config);
  run.result = std::move(out.result);
  run.trace = std::move(out.trace);
  return run;
}

TEST(GridlockEndToEnd, TheWatchdogEndsTheRunAndNamesTheStuckAgvWhereItStands) {
  const GridlockedRun run = run_into_gridlock();
  const RunResult& r = run.result;
  ASSERT_EQ(r.status, RunStatus::gridlock) << to_string(r.status);
  EXPECT_EQ(r.tasks_completed, 1u);
  ASSERT_FALSE(r.gridlocks.empty());
  const GridlockRecord& g = r.gridlocks.back();
  EXPECT_FALSE(g.freed_s.has_value());
  ASSERT_EQ(g.agvs, (std::vector<std::size_t>{1}));
  ASSERT_EQ(g.nodes.size(), 1u);
  EXPECT_EQ(run.scenario.layout.node(g.nodes[0]).id, "P2");
  EXPECT_GE(g.orders_affected, 1u);
}

TEST(GridlockEndToEnd, ItsEnergyIsHeldAgainstTheWorkItDidNeverBelowOne) {
  const GridlockedRun run = run_into_gridlock();
  const LowerBoundComparison c = compare_with_lower_bound(run.scenario.layout, run.scenario.tasks, run.result,
                                                          run.config.motion, EnergyModel(run.config.energy));
  EXPECT_EQ(c.basis, BoundBasis::work_done);
  EXPECT_LT(c.bound_j, run.result.energy_lower_bound_j);
  ASSERT_TRUE(c.ratio);
  EXPECT_GE(*c.ratio, 1.0);
}

TEST(GridlockEndToEnd, TheStoreAndTheReplayKeepTheEpisode) {
  const GridlockedRun run = run_into_gridlock();
  test::ScratchFolder scratch;
  ResultStore store(scratch.path("results.db"));
  RunInfo info;
  info.policy = "second-halts";
  info.scenario = "gridlock";
  info.energy_preset = "paper";
  const LowerBoundComparison c = compare_with_lower_bound(run.scenario.layout, run.scenario.tasks, run.result,
                                                          run.config.motion, EnergyModel(run.config.energy));
  info.work_done_lower_bound_j = c.bound_j;
  const auto id = store.write_run(info, run.result, run.scenario.layout, run.scenario.tasks, &run.trace);
  const std::vector<std::string> run_id{std::to_string(id)};
  EXPECT_EQ(store.query("SELECT status, gridlocks > 0, energy_ratio >= 1 FROM runs WHERE run_id = ?1", run_id),
            (Rows{{"gridlock", "1", "1"}}));
  EXPECT_EQ(store.query("SELECT agvs, freed_s IS NULL FROM gridlocks WHERE run_id = ?1 ORDER BY gridlock_index "
                        "DESC LIMIT 1",
                        run_id),
            (Rows{{"2", "1"}}));
  EXPECT_EQ(store.query("SELECT agv, node FROM gridlock_agvs WHERE run_id = ?1 AND gridlock_index = "
                        "(SELECT max(gridlock_index) FROM gridlocks WHERE run_id = ?1)",
                        run_id),
            (Rows{{"2", "P2"}}));

  const ReplayRun replay = read_replay_run(store, id);
  ASSERT_FALSE(replay.gridlocks.empty());
  EXPECT_EQ(replay.gridlocks.back().nodes, (std::vector<std::string>{"P2"}));
  const std::string json = replay_page_data_json(render_replay_page(replay, run.scenario.layout));
  EXPECT_NE(json.find("\"agvs\":[2],\"nodes\":[" + std::to_string(run.scenario.at("P2")) + "]"), std::string::npos)
      << json.substr(json.find("\"gridlocks\""));
}

}  // namespace
}  // namespace agvsim
