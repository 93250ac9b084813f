// From a ShiftSpec (what the user gave) to the shift part of a
// SimulationConfig, and the run limits as stored in run_params.
#pragma once

#include "agvsim/core/simulation.hpp"
#include "agvsim/io/scenario_identity.hpp"
#include "agvsim/runner/run_spec.hpp"

#include <string>
#include <vector>

namespace agvsim {

// Fills the shift part of `config` (throws InputError for a bad stock file);
// `orders` tells whether the tasks are a shift's orders.
void apply_shift_spec(const ShiftSpec& shift, bool orders, const std::string& layout_path, const Layout& layout,
                      const std::vector<Task>& tasks, SimulationConfig& config);

// The run's limits and sampling, for run_params; the scenario's own settings
// are describe_scenario_settings.
KeyValues run_limit_params(const SimulationConfig& config);

// A tasks.csv, or a MovingAI .scen whose first max_tasks lines (0: all) become tasks.
std::vector<Task> load_task_file(const std::string& path, const Layout& layout, std::size_t max_tasks);

}  // namespace agvsim
