// Planning time of `eco` (policies/include/agvsim/policies/eco_policy.hpp)
// per AGV task on the paper scenario (30 AGVs, Table 1), beside `reserve`.
//
// Each iteration runs the whole scenario with the policy wrapped in a timer
// that books the wall time of every decision to the AGV deciding (each AGV
// of the paper has one task, so an AGV's total is its task's planning time;
// the AGV whose decision plans the group at t = 0, with the large
// neighbourhood search, carries that whole round). Counters: the median and
// the 99th percentile over the AGV tasks, and the total per run, in ms.
//
//   build/dev/bench/eco_bench --benchmark_counters_tabular=true
#include "agvsim/core/simulation.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace agvsim {
namespace {

// Forwards to a policy and books the wall time of each decision to its AGV.
class TimedPolicy final : public RoutingPolicy {
 public:
  explicit TimedPolicy(std::unique_ptr<RoutingPolicy> inner) : inner_(std::move(inner)) {}
  std::string_view name() const override { return inner_->name(); }
  void start_run(const WorldView& world) override {
    spent_s_.assign(world.agv_count(), 0.0);
    inner_->start_run(world);
  }
  Decision decide(const DecisionContext& ctx) override {
    const auto start = std::chrono::steady_clock::now();
    const Decision d = inner_->decide(ctx);
    spent_s_.at(ctx.agv) += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return d;
  }
  std::optional<NodeIndex> choose_endpoint(const EndpointChoice& choice) override {
    return inner_->choose_endpoint(choice);
  }
  void end_run(const WorldView& world) override { inner_->end_run(world); }
  const std::vector<double>& spent_s() const { return spent_s_; }

 private:
  std::unique_ptr<RoutingPolicy> inner_;
  std::vector<double> spent_s_;
};

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(k, values.size() - 1)];
}

void BM_PlanningPerAgvTask(benchmark::State& state, const char* policy_name) {
  const Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  const std::vector<Task> tasks = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/tasks.csv", layout);
  std::vector<double> per_task_s;
  double total_s = 0.0;
  std::size_t runs = 0;
  for (auto _ : state) {
    TimedPolicy policy(make_policy(policy_name, layout, 1));
    Simulation sim(layout, tasks, SimulationConfig{}, policy);
    const RunResult result = sim.run();
    benchmark::DoNotOptimize(result.total_energy_j);
    for (const double s : policy.spent_s()) {
      per_task_s.push_back(s);
      total_s += s;
    }
    ++runs;
  }
  state.counters["task_median_ms"] = 1e3 * quantile(per_task_s, 0.5);
  state.counters["task_p99_ms"] = 1e3 * quantile(per_task_s, 0.99);
  state.counters["run_planning_ms"] = runs == 0 ? 0.0 : 1e3 * total_s / static_cast<double>(runs);
}

BENCHMARK_CAPTURE(BM_PlanningPerAgvTask, eco, "eco")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanningPerAgvTask, reserve, "reserve")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace agvsim

BENCHMARK_MAIN();
