// The C++ side of the benchmark anchors (bench/run_anchors.sh): whole shifts
// printed as one JSON line each, in the same shape as bench/anchors/simpy_shift.py
// prints them, so the script can divide one by the other.
//
//   anchors_bench paper [--policy shortest|dstar-lite]
//       the paper warehouse (data/paper), its orders.csv (980 orders), 30 AGVs,
//       fifo-nearest, 8 h: the model simpy_shift.py rebuilds in SimPy.
//   anchors_bench grid --agvs N
//       the scaling series: grid_warehouse_for_fleet(N), a flat Poisson stream
//       of 35 orders per AGV (as shift_bench's BM_GridShift), dstar-lite,
//       fifo-nearest, 8 h; run under /usr/bin/time -v for the peak memory.
//
// A plain main, not Google Benchmark's: a shift is one deterministic run and
// the script wants exactly one JSON line per run.
#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/order_stream.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

namespace {

constexpr double kSecondsPerHour = 3600.0;
constexpr double kShiftHours = 8.0;
constexpr double kOrdersPerAgv = 35.0;  // as shift_bench: the work per AGV stays the same as n grows
constexpr std::size_t kPaperFleet = 30;
constexpr std::uint64_t kSeed = 1;

struct ShiftCase {
  std::string name;
  const agvsim::Layout* layout = nullptr;
  std::vector<agvsim::Task> orders;
  std::size_t agvs = 0;
  std::string policy;
  bool rack_stock = true;
};

void run_and_print(const ShiftCase& shift) {
  agvsim::SimulationConfig config;
  config.agv_count = shift.agvs;
  config.shift_s = kShiftHours * kSecondsPerHour;
  config.seed = kSeed;
  config.max_wall_time_s = 4 * kSecondsPerHour;  // the 1,000-AGV grid takes minutes, not hours
  // As shift_bench and `agvsim simulate --orders`: a gridlock decides again after 5 s.
  config.unresolvable_deadlock_retry_s = 5.0;
  config.stock.enabled = shift.rack_stock;

  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  auto policy = agvsim::make_policy(shift.policy, *shift.layout, kSeed);
  agvsim::Simulation sim(*shift.layout, shift.orders, config, *policy, nullptr,
                         agvsim::make_dispatcher("fifo-nearest"));
  const agvsim::RunResult result = sim.run();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // CPU time too: the machine is shared, and wall time counts the waits for a core.
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  const auto gridlocks = std::count_if(result.deadlocks.begin(), result.deadlocks.end(),
                                       [](const agvsim::DeadlockRecord& d) { return !d.mover.has_value(); });
  std::printf(
      "{\"side\": \"agvsim\", \"case\": \"%s\", \"policy\": \"%s\", \"agvs\": %zu, \"nodes\": %zu, "
      "\"orders\": %zu, \"orders_done\": %zu, \"events\": %llu, \"wall_s\": %.4f, \"cpu_s\": %.4f, "
      "\"events_per_s\": %.0f, \"events_per_cpu_s\": %.0f, \"gridlocks\": %td, \"status\": \"%s\", \"sim_end_h\": %.3f}\n",
      shift.name.c_str(), shift.policy.c_str(), shift.agvs, shift.layout->node_count(),
      shift.orders.size(), result.tasks_completed, static_cast<unsigned long long>(result.events),
      wall_s, cpu_s, static_cast<double>(result.events) / wall_s,
      static_cast<double>(result.events) / cpu_s, gridlocks,
      std::string(agvsim::to_string(result.status)).c_str(), result.end_s / kSecondsPerHour);
  std::fflush(stdout);
}

int usage() {
  std::fprintf(stderr,
               "usage: anchors_bench paper [--policy shortest|dstar-lite]\n"
               "       anchors_bench grid --agvs N\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) return usage();
  const std::string_view mode = argv[1];
  std::string policy = "dstar-lite";
  std::size_t agvs = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string_view flag = argv[i];
    if (flag == "--policy") {
      policy = argv[i + 1];
    } else if (flag == "--agvs") {
      agvs = static_cast<std::size_t>(std::strtoull(argv[i + 1], nullptr, 10));
    } else {
      return usage();
    }
  }
  if (mode == "paper") {
    const std::string folder = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";
    const agvsim::Layout layout = agvsim::load_layout(folder);
    ShiftCase shift{.name = "paper-orders-csv",
                    .layout = &layout,
                    .orders = agvsim::load_tasks(folder + "/orders.csv", layout),
                    .agvs = kPaperFleet,
                    .policy = policy,
                    // The SimPy model keeps no stock, so neither does its counterpart.
                    .rack_stock = false};
    run_and_print(shift);
    return 0;
  }
  if (mode == "grid") {
    if (agvs == 0) return usage();
    const agvsim::Layout layout = agvsim::make_grid_warehouse(agvsim::grid_warehouse_for_fleet(agvs));
    agvsim::OrderStreamConfig stream;
    stream.hours = kShiftHours;
    stream.rate_per_hour = kOrdersPerAgv * static_cast<double>(agvs) / kShiftHours;
    stream.seed = kSeed;
    ShiftCase shift{.name = "grid",
                    .layout = &layout,
                    .orders = agvsim::generate_orders(layout, stream),
                    .agvs = agvs,
                    .policy = policy,
                    .rack_stock = true};
    run_and_print(shift);
    return 0;
  }
  return usage();
} catch (const std::exception& e) {
  std::fprintf(stderr, "anchors_bench: %s\n", e.what());
  return 1;
}
