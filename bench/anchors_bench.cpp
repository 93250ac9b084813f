// The C++ side of the benchmark anchors (bench/run_anchors.sh): whole shifts
// printed as one JSON line each, in the same shape as bench/anchors/simpy_shift.py
// prints them, so the script can divide one by the other.
//
//   anchors_bench paper [--policy shortest|dstar-lite] [--orders-out FILE]
//       the paper warehouse (data/paper), its orders.csv (980 orders), 30 AGVs,
//       fifo-nearest, 8 h: the model simpy_shift.py rebuilds in SimPy.
//       --orders-out writes one CSV row per order (who served it, when, how
//       far), the same columns simpy_shift.py --orders-out writes, so the two
//       models can be compared order by order (compare_orders.py).
//   anchors_bench paper --policy P --profile-runs N
//       the paper shift N times, nothing counted or printed: what to put
//       under perf record (the move-counting run's observer would add the
//       engine's trace events to the profile).
//   anchors_bench grid --agvs N
//       the scaling series: grid_warehouse_for_fleet(N), a flat Poisson stream
//       of 35 orders per AGV (as shift_bench's BM_GridShift), dstar-lite,
//       fifo-nearest, 8 h; run under /usr/bin/time -v for the peak memory.
//
// A plain main, not Google Benchmark's: a shift is one deterministic run and
// the script wants exactly one JSON line per run. The work done is printed
// beside the time (node moves, metres driven, orders done) so that the
// script compares only runs that did the same work. The moves (paper only)
// are counted by an observer in a second, untimed run of the same shift: an
// observer in the timed run would make the engine build every trace event.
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
#include <fstream>
#include <string>
#include <string_view>
#include <optional>
#include <stdexcept>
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
  std::string orders_out;  // per-order CSV, empty: none
  // The paper shift counts its moves for the anchor's comparison; the
  // scaling series does not (the second run would double its minutes).
  bool count_moves = false;
};

// Completed moves: arrivals at a node (a move the shift's end cuts off is not one).
class MoveCounter final : public agvsim::SimulationObserver {
 public:
  void on_trace(const agvsim::TraceEvent& e) override {
    if (e.kind == agvsim::TraceKind::arrive) ++moves;
  }
  std::uint64_t moves = 0;
};

double distance_driven_m(const agvsim::RunResult& result) {
  double total_m = 0.0;
  for (const agvsim::AgvRecord& agv : result.agvs) total_m += agv.distance_m;
  return total_m;
}

void write_orders_csv(const std::string& path, const agvsim::Layout& layout,
                      const std::vector<agvsim::Task>& orders, const agvsim::RunResult& result) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "order,agv,release_s,start_s,pickup_s,complete_s,distance_m,load,unload\n";
  const auto time_or_empty = [](const std::optional<double>& t) {
    return t ? std::to_string(*t) : std::string();
  };
  for (const agvsim::TaskRecord& t : result.tasks) {
    out << orders[t.task].id << ',' << (t.agv ? std::to_string(*t.agv + 1) : std::string()) << ','
        << std::to_string(t.release_s) << ',' << time_or_empty(t.start_s) << ',' << time_or_empty(t.pickup_s)
        << ',' << time_or_empty(t.complete_s) << ',' << std::to_string(t.distance_m) << ','
        << (t.load_node != agvsim::kNoNode ? layout.node(t.load_node).id : std::string()) << ','
        << (t.unload_node != agvsim::kNoNode ? layout.node(t.unload_node).id : std::string()) << '\n';
  }
}

agvsim::SimulationConfig config_for(const ShiftCase& shift) {
  agvsim::SimulationConfig config;
  config.agv_count = shift.agvs;
  config.shift_s = kShiftHours * kSecondsPerHour;
  config.seed = kSeed;
  config.max_wall_time_s = 4 * kSecondsPerHour;  // the 1,000-AGV grid takes minutes, not hours
  // As shift_bench and `agvsim simulate --orders`: a gridlock decides again after 5 s.
  config.unresolvable_deadlock_retry_s = 5.0;
  config.stock.enabled = shift.rack_stock;
  // The bounds are a report on the run, not part of simulating it (the
  // SimPy model computes none): the costly turn-aware one is left out.
  config.tight_lower_bound = false;
  return config;
}

void run_and_print(const ShiftCase& shift) {
  const agvsim::SimulationConfig config = config_for(shift);
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  auto policy = agvsim::make_policy(shift.policy, *shift.layout, kSeed);
  agvsim::Simulation sim(*shift.layout, shift.orders, config, *policy, nullptr,
                         agvsim::make_dispatcher("fifo-nearest"));
  const agvsim::RunResult result = sim.run();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // CPU time too: the machine is shared, and wall time counts the waits for a core.
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;

  // The same shift again, untimed, with the move counter: runs reproduce bit
  // for bit, so its events and metres must be the timed run's.
  MoveCounter counter;
  if (shift.count_moves) {
    auto counting_policy = agvsim::make_policy(shift.policy, *shift.layout, kSeed);
    agvsim::Simulation counting(*shift.layout, shift.orders, config, *counting_policy, nullptr,
                                agvsim::make_dispatcher("fifo-nearest"));
    counting.add_observer(counter);
    const agvsim::RunResult again = counting.run();
    if (again.events != result.events || distance_driven_m(again) != distance_driven_m(result)) {
      throw std::runtime_error("the counting run differs from the timed run");
    }
  }
  if (!shift.orders_out.empty()) write_orders_csv(shift.orders_out, *shift.layout, shift.orders, result);
  const double distance_m = distance_driven_m(result);
  const auto moves = static_cast<double>(counter.moves);
  char counted[128] = "";
  if (shift.count_moves) {
    std::snprintf(counted, sizeof counted, "\"moves\": %llu, \"cpu_us_per_move\": %.3f, ",
                  static_cast<unsigned long long>(counter.moves), moves > 0 ? 1e6 * cpu_s / moves : 0.0);
  }

  const auto gridlocks = std::count_if(result.deadlocks.begin(), result.deadlocks.end(),
                                       [](const agvsim::DeadlockRecord& d) { return !d.mover.has_value(); });
  std::printf(
      "{\"side\": \"agvsim\", \"case\": \"%s\", \"policy\": \"%s\", \"agvs\": %zu, \"nodes\": %zu, "
      "\"orders\": %zu, \"orders_done\": %zu, \"events\": %llu, \"wall_s\": %.4f, \"cpu_s\": %.4f, "
      "\"events_per_s\": %.0f, \"events_per_cpu_s\": %.0f, %s\"distance_m\": %.1f, "
      "\"gridlocks\": %td, \"status\": \"%s\", \"sim_end_h\": %.3f}\n",
      shift.name.c_str(), shift.policy.c_str(), shift.agvs, shift.layout->node_count(),
      shift.orders.size(), result.tasks_completed, static_cast<unsigned long long>(result.events),
      wall_s, cpu_s, static_cast<double>(result.events) / wall_s,
      static_cast<double>(result.events) / cpu_s, counted, distance_m, gridlocks,
      std::string(agvsim::to_string(result.status)).c_str(), result.end_s / kSecondsPerHour);
  std::fflush(stdout);
}

void run_untimed(const ShiftCase& shift) {
  auto policy = agvsim::make_policy(shift.policy, *shift.layout, kSeed);
  agvsim::Simulation sim(*shift.layout, shift.orders, config_for(shift), *policy, nullptr,
                         agvsim::make_dispatcher("fifo-nearest"));
  if (sim.run().tasks_completed == 0) throw std::runtime_error("the shift completed no order");
}

int usage() {
  std::fprintf(stderr,
               "usage: anchors_bench paper [--policy shortest|dstar-lite] [--orders-out FILE | --profile-runs N]\n"
               "       anchors_bench grid --agvs N\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) return usage();
  const std::string_view mode = argv[1];
  std::string policy = "dstar-lite";
  std::size_t agvs = 0;
  std::string orders_out;
  std::size_t profile_runs = 0;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string_view flag = argv[i];
    if (flag == "--policy") {
      policy = argv[i + 1];
    } else if (flag == "--orders-out") {
      orders_out = argv[i + 1];
    } else if (flag == "--profile-runs") {
      profile_runs = static_cast<std::size_t>(std::strtoull(argv[i + 1], nullptr, 10));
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
                    .rack_stock = false,
                    .orders_out = orders_out,
                    .count_moves = true};
    if (profile_runs > 0) {
      for (std::size_t run = 0; run < profile_runs; ++run) run_untimed(shift);
      return 0;
    }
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
                    .rack_stock = true,
                    .orders_out = {},
                    .count_moves = false};
    run_and_print(shift);
    return 0;
  }
  return usage();
} catch (const std::exception& e) {
  std::fprintf(stderr, "anchors_bench: %s\n", e.what());
  return 1;
}
