// Planning time of `eco` (policies/include/agvsim/policies/eco_policy.hpp)
// per AGV task, beside `reserve`, on two scenarios of one task per AGV, all
// released at 0: the paper's (30 AGVs, Table 1) and a generated warehouse
// sized for 300 AGVs (grid_warehouse_for_fleet(300), what `agvsim layout
// generate --agvs 300` writes) with the first 300 orders of the order
// stream, released at once, the paper's wave scaled up tenfold.
//
// Each iteration runs the whole scenario with the policy wrapped in a timer
// that books the wall time of every decision to the AGV deciding (each AGV
// has one task, so an AGV's total is its task's planning time; the AGV
// whose decision plans the group at t = 0, with the large neighbourhood
// search, carries that whole round). Counters: the median and the 99th
// percentile over the AGV tasks, the total per run, in ms, and how many of
// the tasks the run completed.
//
//   build/rel/bench/eco_bench --benchmark_counters_tabular=true
#include "agvsim/core/order_stream.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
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

struct EcoBenchConfig {
  std::size_t generated_fleet = 300;  // the large case, bench/shift_bench's largest
  std::uint64_t order_seed = 1;
  // Hours of the order stream drawn for the generated wave: at its default
  // rate (125 orders per hour) 4 h hold 500 orders, more than the fleet needs.
  double order_hours = 4.0;
};

// The paper's layout and its 30 tasks.
struct BenchScenario {
  Layout layout;
  std::vector<Task> tasks;
};

BenchScenario paper_scenario() {
  Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  std::vector<Task> tasks = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/tasks.csv", layout);
  return {std::move(layout), std::move(tasks)};
}

// The generated warehouse and one order per AGV, all released at 0 with no
// due time: a single wave like the paper's, so that every AGV plans once.
BenchScenario generated_scenario(const EcoBenchConfig& bench) {
  Layout layout = make_grid_warehouse(grid_warehouse_for_fleet(bench.generated_fleet));
  OrderStreamConfig stream;
  stream.hours = bench.order_hours;
  stream.seed = bench.order_seed;
  std::vector<Task> tasks = generate_orders(layout, stream);
  tasks.resize(std::min(tasks.size(), bench.generated_fleet));
  for (Task& t : tasks) {
    t.release_s = 0.0;
    t.due_s.reset();
  }
  return {std::move(layout), std::move(tasks)};
}

void run_planning(benchmark::State& state, const BenchScenario& scenario, const char* policy_name) {
  std::vector<double> per_task_s;
  double total_s = 0.0;
  std::size_t runs = 0;
  std::size_t completed = 0;
  for (auto _ : state) {
    TimedPolicy policy(make_policy(policy_name, scenario.layout, 1));
    SimulationConfig config;
    config.tight_lower_bound = false;  // a walk search per leg, outside the planning timed here
    Simulation sim(scenario.layout, scenario.tasks, config, policy);
    const RunResult result = sim.run();
    benchmark::DoNotOptimize(result.total_energy_j);
    completed = result.tasks_completed;
    for (const double s : policy.spent_s()) {
      per_task_s.push_back(s);
      total_s += s;
    }
    ++runs;
  }
  state.counters["agvs"] = static_cast<double>(scenario.tasks.size());
  state.counters["nodes"] = static_cast<double>(scenario.layout.node_count());
  state.counters["tasks_done"] = static_cast<double>(completed);
  state.counters["task_median_ms"] = 1e3 * quantile(per_task_s, 0.5);
  state.counters["task_p99_ms"] = 1e3 * quantile(per_task_s, 0.99);
  state.counters["run_planning_ms"] = runs == 0 ? 0.0 : 1e3 * total_s / static_cast<double>(runs);
}

void BM_PlanningPerAgvTask(benchmark::State& state, const char* policy_name) {
  run_planning(state, paper_scenario(), policy_name);
}

void BM_PlanningPerAgvTaskGenerated(benchmark::State& state, const char* policy_name) {
  run_planning(state, generated_scenario(EcoBenchConfig{}), policy_name);
}

BENCHMARK_CAPTURE(BM_PlanningPerAgvTask, eco, "eco")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanningPerAgvTask, reserve, "reserve")->Unit(benchmark::kMillisecond);
// A run of 300 AGVs takes seconds: a few runs give the per-task quantiles
// over 300 tasks each, and repetitions would only measure the machine's noise.
BENCHMARK_CAPTURE(BM_PlanningPerAgvTaskGenerated, eco, "eco")
    ->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanningPerAgvTaskGenerated, reserve, "reserve")
    ->Iterations(3)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace agvsim

BENCHMARK_MAIN();
