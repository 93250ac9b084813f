// Running one conflict scenario (agvsim/io/scenario_io.hpp) with one policy
// and checking its expect.csv row: the piece `agvsim check-scenarios` is
// built on, one table row per call.
#pragma once

#include "agvsim/io/scenario_io.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace agvsim::cli {

struct ScenarioCheckOptions {
  double max_wall_time_s = 30.0;  // per run; a run past it ends wall_time_limit (and fails)
  // The checker replays at most this many trace events; a run with more
  // (one that spins in place) is left unchecked.
  std::size_t max_trace_events = 2'000'000;
};

// One scenario x policy: what the run did and which expectations it missed.
struct ScenarioCheck {
  std::string scenario;
  std::string policy;
  std::size_t tasks_done = 0;
  std::size_t tasks_total = 0;
  std::string status;  // the run's RunStatus, or "not run" when it could not start
  std::size_t conflicts = 0;
  std::size_t deadlocks = 0;
  bool checked = false;             // the trace checker ran
  std::size_t collisions = 0;       // violations the trace checker found
  std::vector<std::string> failures;  // one per missed expectation; empty: PASS
  std::string ending;     // how a run that went wrong ended: its last deadlock, gridlock or flat battery
  std::string reproduce;  // the `agvsim simulate` command line of the same run

  bool passed() const { return failures.empty(); }
  std::string reason() const;  // the failures joined by "; "
};

// Runs the scenario with the row's policy (the learners untrained and greedy,
// as `agvsim simulate` without --model) under the scenario's settings, checks
// the trace, and compares with the row. Never throws for a run that cannot
// start: that is a failure of the row ("cannot start: ...").
ScenarioCheck check_scenario(const ConflictScenario& scenario, const ScenarioExpectation& expected,
                             const ScenarioCheckOptions& options = {});

// The `agvsim simulate` options that set up the same run as the scenario
// (layout, tasks, policy, settings), for the user to reproduce a failure.
std::string simulate_command_for(const ConflictScenario& scenario, const std::string& policy);

}  // namespace agvsim::cli
