// The command-line face of a shift: orders, dispatcher, fleet size, idle
// rule, batteries, rack stock and breakdowns, shared by `simulate` (and any
// command that runs shifts) so every one spells them the same way.
#pragma once

#include "agvsim/core/simulation.hpp"
#include "agvsim/runner/run_spec.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>

namespace agvsim::cli {

void add_shift_options(CLI::App& command, ShiftSpec& options);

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
