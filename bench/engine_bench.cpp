// Engine speed: the event queue alone, and whole runs of the paper scenario.
#include "agvsim/core/event_queue.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <benchmark/benchmark.h>

#include <random>
#include <string>

namespace {

// Hold model: a queue of N pending events; each step pops one and schedules
// one a random time later, the classic measure of a future-event list.
void BM_EventQueueHold(benchmark::State& state) {
  const auto pending = static_cast<std::size_t>(state.range(0));
  agvsim::EventQueue<std::uint32_t> q;
  std::mt19937_64 rng(42);
  std::exponential_distribution<double> gap(1.0);
  for (std::size_t i = 0; i < pending; ++i) q.schedule(gap(rng), 0, static_cast<std::uint32_t>(i));
  for (auto _ : state) {
    const auto e = q.pop();
    q.schedule(e.time_s + gap(rng), 0, e.payload);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EventQueueHold)->Arg(64)->Arg(1024)->Arg(65536);

void BM_PaperScenario(benchmark::State& state, const char* policy_name) {
  const std::string data = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
  const agvsim::Layout layout = agvsim::load_layout(data);
  const auto tasks = agvsim::load_tasks(data + "/tasks.csv", layout);
  std::uint64_t events = 0;
  for (auto _ : state) {
    auto policy = agvsim::make_policy(policy_name, layout, 1);
    agvsim::Simulation sim(layout, tasks, {}, *policy);
    const auto result = sim.run();
    if (result.status != agvsim::RunStatus::completed) state.SkipWithError("run did not complete");
    events += result.events;
    benchmark::DoNotOptimize(result.total_energy_j);
  }
  state.counters["events_per_s"] =
      benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_PaperScenario, shortest, "shortest")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperScenario, dstar_lite, "dstar-lite")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PaperScenario, reserve, "reserve")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
