// What makes two runs comparable: the same scenario. A scenario is the
// layout, the tasks or orders, the fleet size and every setting that is not
// the policy: the energy preset, motion, shift (battery, breakdowns, stock,
// shift length, idle rule) and the engine's bay rules. The dispatcher is not
// part of it: reports keep it as a factor of its own. Reports group and pair
// runs by the fingerprint of all that (runs.scenario_key, docs/sql.md), never
// by a label, so runs on two warehouses are never pooled.
#pragma once

#include "agvsim/core/simulation.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace agvsim {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

// The scenario settings of a configuration, key=value, the same for every
// command that runs one (simulate, sweep, experiment, train); stored in
// run_params. agv_count is the fleet actually run (fleet_size). Run limits
// (max_sim_time_s, the wall-clock limit) and sampling are not settings of the
// scenario: a learner's evaluation capped at 1200 s and a planner's run on
// the same tasks compare, and a run cut short says so by its status.
KeyValues describe_scenario_settings(const SimulationConfig& config, std::size_t fleet_size);

// A 16-hex-digit fingerprint of the layout (nodes, aisles: ids, kinds,
// positions, lengths, directions, lanes, speed limits), the tasks (ids,
// types, endpoint candidates, release, due, priority, payload, AGV), the
// energy preset and the settings. FNV-1a over a canonical text, so it is the
// same on every machine and build (std::hash promises neither). Tasks drawn
// per seed (tasks_generator: the generator's settings, seed left out) are
// fingerprinted by the generator, so the seeds of one shift are one scenario.
std::string scenario_fingerprint(const Layout& layout, const std::vector<Task>& tasks,
                                 std::string_view energy_preset, const KeyValues& settings,
                                 std::string_view tasks_generator = {});

// A readable default name: the layout's and the task file's base names,
// e.g. "paper/tasks" or "g300/orders900".
std::string default_scenario_name(std::string_view layout_path, std::string_view tasks_path);

}  // namespace agvsim
