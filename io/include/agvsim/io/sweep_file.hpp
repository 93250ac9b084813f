// A sweep file: one CSV row per job of `agvsim sweep` (docs/sweeps.md). The
// reader checks the file's form only; whether a layout exists or a policy
// name is known is found when the job runs, so one bad job fails alone.
#pragma once

#include "agvsim/io/csv.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {

// The `params` column's key=value overrides; unset: the command's default.
// A shift generated from each job's seed (orders_per_seed=RATE:HOURS).
struct SweepOrdersPerSeed {
  double rate_per_hour = 0.0;
  double hours = 0.0;
};

struct SweepParams {
  std::optional<std::size_t> agvs;
  std::optional<double> hours;
  std::optional<std::string> energy;  // "paper" | "physical"
  std::optional<std::string> motion;  // "paper" | "grid"; unset: as the run's --motion default
  std::optional<double> max_sim_time_s;  // key max_sim_time
  std::optional<double> battery_kwh;
  std::optional<double> mtbf_h;
  std::optional<double> epsilon;
  std::optional<SweepOrdersPerSeed> orders_per_seed;
  // eco's planner options (--time-weight, --plan-budget); a row of another
  // policy that gives them is refused when it runs.
  std::optional<double> time_weight_j_per_s;  // key time_weight, J per s of lead time, >= 0
  std::optional<std::size_t> plan_budget_iterations;  // key plan_budget, a whole number >= 0
};

struct SweepJob {
  std::size_t line = 0;  // 1-based line of the row in the sweep file
  std::string id;        // job column, unique in the file
  std::string layout;    // resolved against the sweep file's folder
  std::string tasks;     // exactly one of tasks and orders is set
  std::string orders;
  std::string policy;
  std::string dispatcher;  // empty: fixed for tasks, fifo-nearest for orders
  std::uint64_t seed = 0;
  std::optional<std::size_t> episodes;  // learners: training episodes before the greedy evaluation
  SweepParams params;
};

// Throws InputError with every problem as file:line: what.
std::vector<SweepJob> parse_sweep(std::string_view text, const std::string& file_name,
                                  const CsvLimits& limits = {});
std::vector<SweepJob> read_sweep_file(const std::string& path, const CsvLimits& limits = {});

}  // namespace agvsim
