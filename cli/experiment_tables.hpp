// The tables `agvsim experiment` prints: a row per policy variant (the
// policies it runs, eps-maddpg once per exploration rate of the paper) with
// means and Student-t 95% confidence intervals over the seeds, and the
// paper's paired differences on equal seeds.
#pragma once

#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/policies/registry.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace agvsim::cli {

// A policy as experiment runs it: a learner at one exploration rate, or a planner.
struct PolicyVariant {
  std::string label;   // row of the table, e.g. "eps-maddpg(0.05)"
  std::string policy;  // registry name
  bool learner = false;
  double epsilon = LearnerOptions{}.epsilon;
};

// The runs of one variant, a row of the table.
struct PolicyRows {
  std::string label;
  std::vector<std::uint64_t> seeds;  // of the runs below, in order
  std::vector<double> energy_kj, energy_per_task_kj, makespan_s, conflicts, tasks, ratio;
  std::vector<bool> all_done;  // every task of the run unloaded
  std::size_t completed_runs = 0;
  std::size_t gridlocked_runs = 0;  // not finished: the fleet stood still and was not freed
  std::size_t violations = 0;

  // One run of the row's policy on `seed`: `task_count` tasks were given.
  void add(std::uint64_t seed, const RunResult& r, std::size_t task_count, const LowerBoundComparison& bound,
           std::size_t checker_violations);
};

// The table over the variants' rows; task_count: the tasks each run was
// given (nullopt: each seed its own shift).
void print_table(const std::vector<PolicyRows>& rows, std::optional<std::size_t> task_count);

// A - B on equal seeds, for the runs where both completed every task (a
// run cut short spends less energy for less work: not comparable), for the
// paper's pairs; rows[i] holds the runs of variants[i].
void print_paired(const std::vector<PolicyVariant>& variants, const std::vector<PolicyRows>& rows);

}  // namespace agvsim::cli
