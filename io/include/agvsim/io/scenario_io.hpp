// Conflict scenarios as data (docs/engine.md, "Conflict scenarios"): a folder
// that is a layout folder (nodes.csv, edges.csv, optional obstacles.csv and
// layout.csv) and also holds tasks.csv, expect.csv (what each routing policy
// must achieve on it), optionally settings.csv (simulate options) and a
// README.md whose first line describes it. `agvsim check-scenarios` runs them.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/records.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace agvsim {

// One row of expect.csv: policy,tasks_done,status[,max_conflicts][,max_deadlocks][,checker].
struct ScenarioExpectation {
  std::string policy;
  std::optional<std::size_t> tasks_done;     // at least this many; unset (`all`): every task
  RunStatus status = RunStatus::completed;   // exactly this status
  std::optional<std::size_t> max_conflicts;  // unset (empty field): no cap
  std::optional<std::size_t> max_deadlocks;
  bool checker_must_pass = true;             // `pass`; `any` ignores the trace checker
  std::size_t line = 0;                      // in expect.csv
};

// settings.csv (option,value): the simulate options a scenario may set, named
// as on the command line without the dashes (--battery-kwh -> battery_kwh).
// Unset options keep simulate's defaults, except max_sim_time (kDefault...).
struct ScenarioSettings {
  std::optional<std::size_t> agvs;
  std::optional<std::string> dispatch;
  std::optional<IdleRule> idle;
  std::optional<double> battery_kwh;
  std::optional<double> initial_soc;
  std::optional<double> low_soc;
  std::optional<double> target_soc;
  std::optional<double> charge_kw;
  std::optional<EnergyPreset> energy;
  std::optional<std::uint64_t> seed;
  std::optional<double> max_sim_time_s;  // option `max_sim_time`
};

// A scenario's simulated-time limit when settings.csv sets none: an hour is
// ample for a small fragment, and keeps a live-locked policy from running 8 h.
inline constexpr double kDefaultScenarioSimTimeS = 3600.0;

// The settings.csv option names, in the order docs/engine.md lists them.
std::vector<std::string> scenario_setting_names();

struct ConflictScenario {
  std::string name;         // the folder's name
  std::string folder;       // as given
  std::string description;  // README.md's first non-blank line ('#' stripped); "" without one
  Layout layout;
  std::vector<Task> tasks;
  ScenarioSettings settings;
  std::vector<ScenarioExpectation> expectations;  // in file order, one per policy
};

// Reads and checks a scenario folder; throws InputError with every problem
// found in its files (layout, tasks.csv, expect.csv, settings.csv), each as
// file:line. A policy not in `known_policies` is refused (empty: not checked).
ConflictScenario load_conflict_scenario(const std::string& folder,
                                        std::span<const std::string> known_policies = {});

// The scenario folders under `dir`, sorted by name: its subfolders that hold
// an expect.csv, or `dir` itself when it holds one. Throws InputError when
// `dir` is not a folder or holds no scenario.
std::vector<std::string> find_conflict_scenarios(const std::string& dir);

}  // namespace agvsim
