// The command-line face of a shift: orders, dispatcher, fleet size, idle
// rule, batteries, rack stock and breakdowns, shared by `simulate` (and any
// command that runs shifts) so every one spells them the same way.
#pragma once

#include "agvsim/core/simulation.hpp"
#include "agvsim/core/trace.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace agvsim::cli {

struct ShiftOptions {
  std::string dispatch;        // empty: fixed for --tasks, fifo-nearest for --orders
  std::size_t agvs = 0;        // 0: one per task (--tasks) or kDefaultShiftFleet (--orders)
  double hours = 0.0;          // 0: the orders' last release, rounded up to the hour
  std::string idle = "home";
  std::string stock;           // stock.csv; empty: the layout folder's stock.csv if it has one
  bool no_stock = false;
  BatteryConfig battery;
  double mtbf_h = 0.0;
  double response_min = BreakdownConfig{}.response_s / 60.0;
  double repair_min = BreakdownConfig{}.repair_s / 60.0;
  double sample_interval_s = SimulationConfig{}.sample_interval_s;
  // A shift should not end at the first gridlock no AGV can back out of:
  // the cycle's AGVs decide again after this long (0: end the run there).
  double deadlock_retry_s = 5.0;
  std::size_t bay_admission_nodes = SimulationConfig{}.cul_de_sac_admission_max_nodes;
  std::size_t max_agvs_per_bay = SimulationConfig{}.max_agvs_per_bay;
};

inline constexpr std::size_t kDefaultShiftFleet = 30;  // the paper's fleet

void add_shift_options(CLI::App& command, ShiftOptions& options);

// Fills the shift part of `config` (throws InputError for a bad stock file);
// `orders` tells whether the tasks are a shift's orders.
void apply_shift_options(const ShiftOptions& options, bool orders, const std::string& layout_path,
                         const Layout& layout, const std::vector<Task>& tasks, SimulationConfig& config);

// The run's limits and sampling, for RunInfo::params; the scenario's own
// settings are RunInfo::scenario_settings (describe_scenario_settings).
std::vector<std::pair<std::string, std::string>> run_limit_params(const SimulationConfig& config);

// Prints the simulated clock, orders done and an estimate of the wall time
// left to stderr, at most once a second, so a long shift shows it is alive.
class ProgressPrinter final : public SimulationObserver {
 public:
  void on_progress(const RunProgress& p) override;
  void finish();  // ends the progress line, if one was printed

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
  bool printed_ = false;
};

}  // namespace agvsim::cli
