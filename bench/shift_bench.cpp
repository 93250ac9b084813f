// Whole 8-hour shifts: the paper's warehouse with 30 AGVs, and the scaling
// series on generated warehouses sized for 10 .. 300 AGVs. Orders arrive
// as a flat Poisson stream, 35 per AGV over the shift (the paper map's
// 30 AGVs get 1,050), so the work per AGV stays the same as the fleet grows.
// One run per benchmark: a shift takes seconds to minutes, and runs are
// deterministic, so repetitions would only measure the machine's noise.
#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/order_stream.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr double kSecondsPerHour = 3600.0;

struct ShiftBenchConfig {
  double shift_h = 8.0;
  double orders_per_agv = 35.0;   // over the shift; the paper map's 30 AGVs get 1,050
  std::uint64_t seed = 1;
  double max_wall_time_s = 3600.0;  // generous: a run that hits it is reported as an error
  // Reactive policies (dstar-lite) sometimes wedge two AGVs in a narrow aisle
  // where neither can back off (docs/engine.md, Deadlocks); without a retry
  // the shift would end there, within its first hour. With it the cycle
  // decides again after this long, as `agvsim simulate --orders` does by
  // default (--deadlock-retry 5); counted as "gridlocks".
  std::optional<double> unresolvable_deadlock_retry_s = 5.0;
};

std::vector<agvsim::Task> shift_orders(const agvsim::Layout& layout, std::size_t agvs,
                                       const ShiftBenchConfig& bench) {
  agvsim::OrderStreamConfig orders;
  orders.hours = bench.shift_h;
  orders.rate_per_hour = bench.orders_per_agv * static_cast<double>(agvs) / bench.shift_h;
  orders.seed = bench.seed;
  return agvsim::generate_orders(layout, orders);
}

// Runs the shift once per iteration; counters are per run.
void run_shift(benchmark::State& state, const agvsim::Layout& layout, std::size_t agvs,
               const std::string& policy_name, const std::string& dispatcher_name) {
  const ShiftBenchConfig bench;
  const auto orders = shift_orders(layout, agvs, bench);
  agvsim::SimulationConfig config;
  config.agv_count = agvs;
  config.shift_s = bench.shift_h * kSecondsPerHour;
  config.seed = bench.seed;
  config.max_wall_time_s = bench.max_wall_time_s;
  config.unresolvable_deadlock_retry_s = bench.unresolvable_deadlock_retry_s;

  agvsim::RunResult result;
  double wall_s = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    auto policy = agvsim::make_policy(policy_name, layout, bench.seed);
    agvsim::Simulation sim(layout, orders, config, *policy, nullptr,
                           agvsim::make_dispatcher(dispatcher_name));
    result = sim.run();
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(result.total_energy_j);
  }
  if (result.status != agvsim::RunStatus::completed && result.status != agvsim::RunStatus::shift_end) {
    // The counters are lost with the error, so the message says how far it got.
    const std::string why = "shift ended with status " + std::string(agvsim::to_string(result.status)) +
                            " at " + std::to_string(result.end_s / kSecondsPerHour) + " h, " +
                            std::to_string(result.tasks_completed) + " of " +
                            std::to_string(orders.size()) + " orders done";
    state.SkipWithError(why.c_str());
  }
  const auto runs = static_cast<double>(state.iterations());
  state.counters["agvs"] = static_cast<double>(agvs);
  state.counters["nodes"] = static_cast<double>(layout.node_count());
  state.counters["orders"] = static_cast<double>(orders.size());
  state.counters["orders_done"] = static_cast<double>(result.tasks_completed);
  state.counters["orders_refused"] = static_cast<double>(result.orders_refused);
  state.counters["events"] = static_cast<double>(result.events);
  state.counters["wall_s"] = wall_s / runs;
  state.counters["events_per_s"] = static_cast<double>(result.events) * runs / wall_s;
  state.counters["conflicts"] = static_cast<double>(result.conflict_count());
  state.counters["deadlocks"] = static_cast<double>(result.deadlocks.size());
  state.counters["gridlocks"] = static_cast<double>(
      std::count_if(result.deadlocks.begin(), result.deadlocks.end(),
                    [](const agvsim::DeadlockRecord& d) { return !d.mover.has_value(); }));
  state.counters["sim_end_h"] = result.end_s / kSecondsPerHour;
}

void BM_PaperShift(benchmark::State& state, const char* dispatcher_name) {
  const agvsim::Layout layout = agvsim::load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  run_shift(state, layout, 30, "dstar-lite", dispatcher_name);
}
BENCHMARK_CAPTURE(BM_PaperShift, dstar_lite_fifo_nearest, "fifo-nearest")
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_PaperShift, dstar_lite_energy, "energy")
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

// The scaling series: argument = fleet size, warehouse from grid_warehouse_for_fleet.
void BM_GridShift(benchmark::State& state) {
  const auto agvs = static_cast<std::size_t>(state.range(0));
  const agvsim::Layout layout = agvsim::make_grid_warehouse(agvsim::grid_warehouse_for_fleet(agvs));
  run_shift(state, layout, agvs, "dstar-lite", "fifo-nearest");
}
BENCHMARK(BM_GridShift)->Arg(10)->Arg(30)->Arg(100)->Arg(300)
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
