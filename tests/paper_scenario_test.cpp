// The paper's scenario (30 AGVs, Table 1) with every classical policy:
// all tasks done, no collision in the trace, and runs that reproduce.
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <gtest/gtest.h>

#include <string>

namespace agvsim {
namespace {

struct PaperScenario {
  Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  std::vector<Task> tasks = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/tasks.csv", layout);
};

struct Outcome {
  RunResult result;
  std::vector<TraceEvent> trace;
};

Outcome run_paper(const PaperScenario& p, const std::string& policy_name, std::uint64_t seed = 1) {
  auto policy = make_policy(policy_name, p.layout, seed);
  SimulationConfig config;
  config.seed = seed;
  Simulation sim(p.layout, p.tasks, config, *policy);
  TraceRecorder trace;
  sim.add_observer(trace);
  return {sim.run(), std::move(trace.events)};
}

class PaperScenarioWithPolicy : public ::testing::TestWithParam<std::string> {};

TEST_P(PaperScenarioWithPolicy, CompletesAllThirtyTasksWithoutCollision) {
  const PaperScenario p;
  const auto out = run_paper(p, GetParam());
  EXPECT_EQ(out.result.status, RunStatus::completed);
  EXPECT_EQ(out.result.tasks_completed, 30u);
  EXPECT_GE(out.result.total_energy_j, out.result.energy_lower_bound_j);
  const auto violations = validate(p.layout, out.trace);
  EXPECT_TRUE(violations.empty()) << violations.front().what;
}

INSTANTIATE_TEST_SUITE_P(Classical, PaperScenarioWithPolicy,
                         ::testing::Values("shortest", "dstar-lite", "reserve"),
                         [](const auto& param_info) {
                           std::string n = param_info.param;
                           for (char& c : n) if (c == '-') c = '_';
                           return n;
                         });

TEST(PaperScenario, SameSeedGivesIdenticalRuns) {
  const PaperScenario p;
  const auto a = run_paper(p, "dstar-lite", 7);
  const auto b = run_paper(p, "dstar-lite", 7);
  EXPECT_EQ(a.result.total_energy_j, b.result.total_energy_j);
  EXPECT_EQ(a.result.makespan_s, b.result.makespan_s);
  EXPECT_EQ(a.result.conflicts.size(), b.result.conflicts.size());
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) {
    EXPECT_EQ(a.trace[i].time_s, b.trace[i].time_s);
    EXPECT_EQ(a.trace[i].agv, b.trace[i].agv);
    EXPECT_EQ(a.trace[i].kind, b.trace[i].kind);
    EXPECT_EQ(a.trace[i].node, b.trace[i].node);
  }
}

}  // namespace
}  // namespace agvsim
